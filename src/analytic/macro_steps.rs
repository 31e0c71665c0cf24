//! The map in steps of many cycles, for scenarios with `exact: false` (docs/errata.md, "Macro
//! steps").
//!
//! On one clamp piece the map y <- y + q(y) is, to fourth order in q, the time-1 flow of the
//! modified equation dy/dn = g(y), found by backward error analysis, and block a's wear
//! sum_k w(y_k) is the integral of h(y) along it:
//!
//!   g = q - q q'/2 + q q'^2/3 + q^2 q''/12,    h = w - w' q/2 + w' q' q/3 + w'' q^2/12.
//!
//! Steps of n cycles integrate both with classical RK4, checked by step doubling (one step of n
//! against two of n/2, error ~ difference/15, the doubled result extrapolated). A step is taken
//! only if its estimated error, with the fourth-order terms g leaves out, fits the budget: the
//! run's |dH| tolerance spread evenly over its cycles, with a safety factor. Where no step of at
//! least 64 cycles fits (Xs near 1, fast transients), near a piece bound (where
//! a clamp changes at one exact cycle) and for the last cycles before a sample, the exact map
//! runs instead.

use super::dimensionless::{DimensionlessMap, MapState, Piece, Quadratic};
use crate::outcome::{Check, MacroStepStatistics, ModelId, ToleranceSpec};

/// The largest |dH| error against the exact map that a run with `exact: false` aims at.
pub const TOLERANCE_HEIGHT_DIFFERENCE: f64 = 1e-6;

/// The budget is the tolerance over this many times the run's cycles: local error estimates
/// are estimates, and errors made while a run leaves an unstable state grow before they decay.
pub const SAFETY: f64 = 10.0;

/// `map.macro_step_error`: a run's summed error estimates against the tolerance they aim at.
pub fn error_check(statistics: &MacroStepStatistics) -> Check {
    Check::number(
        format!("{}.macro_step_error", ModelId::Map),
        0.0,
        statistics.estimated_error,
        ToleranceSpec::Absolute(TOLERANCE_HEIGHT_DIFFERENCE),
    )
}

/// Shorter steps are not worth their 12 evaluations of g: the exact map runs instead.
pub const FEWEST_CYCLES_PER_STEP: u64 = 64;

/// Exact cycles run where no macro step fits, before the next try.
pub const EXACT_STRETCH_CYCLES: u64 = 1024;

/// Advances a map run in macro steps.
#[derive(Debug, Clone)]
pub struct MacroStepper {
    error_per_cycle: f64,
    /// The next step to try, in cycles (grown and shrunk by the error estimates).
    next_step_cycles: f64,
    pub statistics: MacroStepStatistics,
}

impl MacroStepper {
    /// For a run of `cycles` cycles.
    pub fn new(cycles: u64) -> MacroStepper {
        MacroStepper {
            error_per_cycle: TOLERANCE_HEIGHT_DIFFERENCE / (SAFETY * cycles.max(1) as f64),
            next_step_cycles: FEWEST_CYCLES_PER_STEP as f64,
            statistics: MacroStepStatistics::default(),
        }
    }

    /// As [`DimensionlessMap::advance`]: runs up to `cycles` cycles and returns how many ran,
    /// returning early, moved to its new piece, where a clamp engages or releases.
    pub fn advance(&mut self, map: &DimensionlessMap, state: &mut MapState, cycles: u64) -> u64 {
        let mut done = 0;
        while done < cycles {
            if let Some(ran) = self.try_step(map, state, cycles - done) {
                done += ran;
                continue;
            }
            let stretch = (cycles - done).min(EXACT_STRETCH_CYCLES);
            let ran = map.advance(state, stretch);
            self.statistics.exact_cycles += ran;
            done += ran;
            if ran < stretch {
                break;
            }
        }
        done
    }

    /// One macro step of at most `cycles` cycles, if one fits the budget and stays clear of the
    /// piece bounds; the cycles it took.
    fn try_step(&mut self, map: &DimensionlessMap, state: &mut MapState, cycles: u64) -> Option<u64> {
        let piece = map.piece_of(state);
        let field = ModifiedField::of(piece);
        let y = state.height_difference();
        loop {
            let n = (self.next_step_cycles.floor() as u64).min(cycles);
            if n < FEWEST_CYCLES_PER_STEP {
                // Let the step grow back after the exact stretch, which ends any transient.
                self.next_step_cycles = self.next_step_cycles.max(2.0 * FEWEST_CYCLES_PER_STEP as f64);
                return None;
            }
            let h = n as f64;
            let whole = field.rk4([y, 0.0], h);
            let half = field.rk4([y, 0.0], 0.5 * h);
            let doubled = field.rk4(half, 0.5 * h);
            let integration_error = (doubled[0] - whole[0]).abs() / 15.0;
            let end = doubled[0] + (doubled[0] - whole[0]) / 15.0;
            let truncation_error = h * field.left_out_per_cycle(y).max(field.left_out_per_cycle(end));
            let error = integration_error + truncation_error;
            let budget = self.error_per_cycle * h;
            if error.is_finite() && error <= budget {
                if !field.clear_of_crossings(piece, end) {
                    // Shorter, to end before the bound's margin; the exact cycles take the rest.
                    self.next_step_cycles = 0.5 * h;
                    continue;
                }
                let wear_a = doubled[1] + (doubled[1] - whole[1]) / 15.0;
                state.jump(n, end - y, wear_a);
                self.statistics.macro_steps += 1;
                self.statistics.estimated_error += error;
                self.next_step_cycles = h * step_factor(error, budget).min(4.0);
                return Some(n);
            }
            self.next_step_cycles = h * step_factor(error, budget).clamp(0.1, 0.9);
        }
    }
}

/// Growth of the step for an estimated `error` against its `budget` (both per step, the error
/// of order h^5 in RK4, the budget of order h: ratio^(1/4)), with a margin of 0.9.
pub fn step_factor(error: f64, budget: f64) -> f64 {
    if error > 0.0 {
        0.9 * (budget / error).powf(0.25)
    } else {
        4.0
    }
}

/// p, p' and p'' at x.
fn derivatives(p: &Quadratic, x: f64) -> [f64; 3] {
    [p.eval(x), p.slope(x), 2.0 * p.c2]
}

/// g and h of the module docs on one piece.
struct ModifiedField {
    increment: Quadratic,
    wear_a: Quadratic,
}

impl ModifiedField {
    fn of(piece: &Piece) -> ModifiedField {
        ModifiedField { increment: piece.increment, wear_a: piece.wear_a }
    }

    /// (dy/dn, dH_a/dn) at y.
    fn rate(&self, y: f64) -> [f64; 2] {
        let [q, dq, ddq] = derivatives(&self.increment, y);
        let [w, dw, ddw] = derivatives(&self.wear_a, y);
        let g = q - 0.5 * q * dq + q * dq * dq / 3.0 + q * q * ddq / 12.0;
        let h = w - 0.5 * dw * q + dw * dq * q / 3.0 + ddw * q * q / 12.0;
        [g, h]
    }

    /// Size of the fourth-order terms of g that it leaves out (q q'^3/4 and terms in q^2 q' q'';
    /// q''' = 0 on a quadratic), each with coefficient 1: the error per cycle of following g
    /// instead of the map.
    fn left_out_per_cycle(&self, y: f64) -> f64 {
        let [q, dq, ddq] = derivatives(&self.increment, y);
        q.abs() * (dq.powi(3).abs() + (q * dq * ddq).abs())
    }

    /// Whether a step may end at y on `piece` with the exact map surely still on it. A bound
    /// where q is zero or points back in (the lift-off bound of a zero-wear run, approached for
    /// ever) cannot be crossed while F(y) = y + q(y) increases between y and it: F(y) < F(bound)
    /// <= bound. Near any other bound y must stay clear by a cycle's change and the tolerance
    /// (the exact map is within the tolerance of this flow), so that the exact cycles take the
    /// crossing.
    fn clear_of_crossings(&self, piece: &Piece, y: f64) -> bool {
        let margin = self.increment.eval(y).abs() + TOLERANCE_HEIGHT_DIFFERENCE;
        let needs_margin = |bound: f64, outward: f64| !self.holds_back(bound, outward, y);
        let lowest = if needs_margin(piece.y_lo, -1.0) { piece.y_lo + margin } else { piece.y_lo };
        let highest = if needs_margin(piece.y_hi, 1.0) { piece.y_hi - margin } else { piece.y_hi };
        y > lowest && y < highest
    }

    /// Whether the map cannot cross `bound` (`outward` = +1 for the upper bound, -1 for the
    /// lower) from y: the bound is infinite, or q there does not point out by more than its
    /// rounding and 1 + q' > 0 from y to it (q' is linear, so at both ends).
    fn holds_back(&self, bound: f64, outward: f64, y: f64) -> bool {
        if bound.is_infinite() {
            return true;
        }
        let q = self.increment;
        let rounding = 1e-14 * (q.c0.abs() + (q.c1 * bound).abs() + (q.c2 * bound * bound).abs());
        let increasing = 1.0 + q.slope(bound) > 0.0 && 1.0 + q.slope(y) > 0.0;
        outward * q.eval(bound) <= rounding && increasing
    }

    /// One classical RK4 step of `h` cycles from (y, H_a) = `start`.
    fn rk4(&self, start: [f64; 2], h: f64) -> [f64; 2] {
        let [y, worn] = start;
        let k1 = self.rate(y);
        let k2 = self.rate(y + 0.5 * h * k1[0]);
        let k3 = self.rate(y + 0.5 * h * k2[0]);
        let k4 = self.rate(y + h * k3[0]);
        let step = |i: usize| h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        [y + step(0), worn + step(1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::trajectory::SampleSchedule;

    /// How a macro-stepped run compares with the exact map at every sample cycle of the map
    /// model's schedule.
    struct Comparison {
        worst_height_difference: f64,
        worst_relative_height_a: f64,
        statistics: MacroStepStatistics,
    }

    fn against_exact(scenario: &Scenario) -> Comparison {
        let map = DimensionlessMap::new(&scenario.params());
        let (mut exact, mut stepped) = (map.start(), map.start());
        let cycles = scenario.cycles.count();
        let mut stepper = MacroStepper::new(cycles);
        let schedule = SampleSchedule::default();
        let (mut worst_height_difference, mut worst_relative_height_a) = (0.0f64, 0.0f64);
        while exact.cycle < cycles {
            let target = schedule.next_after(exact.cycle).min(cycles);
            map.run_to(&mut exact, target);
            while stepped.cycle < target {
                let left = target - stepped.cycle;
                stepper.advance(&map, &mut stepped, left);
            }
            let dh = (stepped.height_difference() - exact.height_difference()).abs();
            let [a, a_exact] = [stepped.heights()[0], exact.heights()[0]];
            worst_height_difference = worst_height_difference.max(dh);
            worst_relative_height_a =
                worst_relative_height_a.max((a - a_exact).abs() / a_exact.abs().max(1e-300));
        }
        let c =
            Comparison { worst_height_difference, worst_relative_height_a, statistics: stepper.statistics };
        eprintln!(
            "mu_b {} K {:e}, {} cycles: |dH| error {:.2e}, H_a relative error {:.2e}, {:?}",
            scenario.blocks[1].friction,
            scenario.rig.wear_rate_mm3_per_n_mm,
            cycles,
            c.worst_height_difference,
            c.worst_relative_height_a,
            c.statistics
        );
        c
    }

    fn table1_with(mu_b: f64, wear_rate: f64, cycles: u64) -> Scenario {
        let mut s = Scenario::table1();
        (s.blocks[1].friction, s.blocks[0].friction) = (mu_b, mu_b - 0.05);
        (s.rig.wear_rate_mm3_per_n_mm, s.cycles) = (wear_rate, cycles.into());
        s
    }

    /// dH within [`TOLERANCE_HEIGHT_DIFFERENCE`] of the exact map at every sample, and H_a
    /// within as much relatively, over both terminal states and the case near the criterion, Xs
    /// from 5e-6 to 5e-2 (where the stepper must fall back to exact cycles) and a rig with
    /// unequal blocks and an offset.
    #[test]
    fn macro_steps_stay_within_the_tolerance_of_the_exact_map() {
        let mut mixed = table1_with(0.95, 1e-5, 200_000);
        (mixed.blocks[1].normal_stiffness_n_per_mm, mixed.blocks[0].height_offset_mm) = (Some(150.0), 0.002);
        let cases = [
            table1_with(0.95, 1e-5, 100_000),
            table1_with(0.40, 1e-5, 200_000),
            table1_with(0.52, 1e-5, 200_000),
            table1_with(0.95, 1e-7, 10_000_000),
            table1_with(0.40, 1e-7, 10_000_000),
            table1_with(0.95, 1e-3, 2_000),
            mixed,
        ];
        for scenario in &cases {
            let c = against_exact(scenario);
            let case =
                format!("mu_b {} K {:e}", scenario.blocks[1].friction, scenario.rig.wear_rate_mm3_per_n_mm);
            assert!(c.worst_height_difference <= TOLERANCE_HEIGHT_DIFFERENCE, "{case}");
            assert!(c.worst_relative_height_a <= TOLERANCE_HEIGHT_DIFFERENCE, "{case}");
            assert!(c.statistics.estimated_error <= TOLERANCE_HEIGHT_DIFFERENCE, "{case}");
        }
    }

    /// The aim: 1000 times fewer steps than cycles where wear is slow (Fig. 4's lower
    /// wear rates), at the same tolerance.
    #[test]
    fn slow_wear_takes_a_thousand_times_fewer_steps() {
        for mu_b in [0.95, 0.40] {
            let scenario = table1_with(mu_b, 1e-8, 100_000_000);
            let c = against_exact(&scenario);
            assert!(c.worst_height_difference <= TOLERANCE_HEIGHT_DIFFERENCE);
            assert!(c.statistics.steps() * 1000 <= scenario.cycles.count(), "{} steps", c.statistics.steps());
        }
    }
}
