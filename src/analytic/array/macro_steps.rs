//! The N-block map in steps of many cycles (`exact: false`), on the rigid or tilting platen with
//! uncoupled slip: the pair's method (`analytic::macro_steps`) for a vector of heights.
//!
//! The map h <- h + q(h) is, to third order in q, the time-1 flow of the modified equation
//! dh/dn = g(h), g = q - J q / 2 (J = dq/dh, backward error analysis, as for the pair), with
//! J q and the left-out terms J J q / 3 + q''(q, q) / 12 taken from q one cycle's change either
//! side. Steps of n cycles integrate g with classical RK4, checked by step doubling (error ~
//! difference / 15, the doubled result extrapolated). A step is taken only if its estimated
//! error, with the left-out terms, fits the budget (the pair's |dH| tolerance spread evenly over
//! the run's cycles, with its safety factor) and every block keeps its contact and slip state
//! (in contact or lifted off, sticking, partly or fully slipping) over the step: q is smooth
//! only inside such a piece. Elsewhere the exact map runs. Steady wear (q the same for every
//! block, so J q = 0: the platen follows) and zero wear (q = 0) take long steps; a transient runs
//! exactly.

use super::{map::ArrayState, BlockArray};
// The pair's step bounds: a step is 36 evaluations of q here, 12 of g for the pair, either way
// not worth it below 64 cycles.
use crate::analytic::macro_steps::{
    step_factor, EXACT_STRETCH_CYCLES, FEWEST_CYCLES_PER_STEP, SAFETY, TOLERANCE_HEIGHT_DIFFERENCE,
};
use crate::outcome::MacroStepStatistics;

/// Below this fraction of FT a block counts as lifted off: the platen solves' rounding leaves
/// loads of ~1e-14 N on lifted blocks, which would otherwise flicker between pieces.
const ROUNDING_LOAD_FRACTION: f64 = 1e-12;

/// Each block's state in a stroke: lifted off, sticking, partly slipping or slipping the whole
/// stroke. Inside one such piece q is smooth.
#[derive(Debug, Clone, Copy, PartialEq)]
enum BlockPiece {
    Lifted,
    Sticking,
    Slipping,
    FullStroke,
}

/// Advances an N-block map run in macro steps.
#[derive(Debug, Clone)]
pub struct ArrayMacroStepper {
    /// The error budget per cycle, in mm of any block's height.
    error_per_cycle_mm: f64,
    next_step_cycles: f64,
    /// mm per unit of dimensionless height (H = h / scale).
    height_scale_mm: f64,
    pub statistics: MacroStepStatistics,
}

impl ArrayMacroStepper {
    /// For a run of `cycles` cycles of `array` (uncoupled slip).
    pub fn new(array: &BlockArray, cycles: u64) -> ArrayMacroStepper {
        let height_scale_mm = array.height_scale_mm();
        ArrayMacroStepper {
            error_per_cycle_mm: TOLERANCE_HEIGHT_DIFFERENCE * height_scale_mm
                / (SAFETY * cycles.max(1) as f64),
            next_step_cycles: FEWEST_CYCLES_PER_STEP as f64,
            height_scale_mm,
            statistics: MacroStepStatistics::default(),
        }
    }

    /// Runs `state` on to cycle `cycle`, in macro steps where they fit and exactly elsewhere.
    pub fn run_to(&mut self, array: &BlockArray, state: &mut ArrayState, cycle: u64) {
        while state.cycle < cycle {
            if self.try_step(array, state, cycle - state.cycle) {
                continue;
            }
            let until = cycle.min(state.cycle + EXACT_STRETCH_CYCLES);
            self.statistics.exact_cycles += until - state.cycle;
            array.run_to(state, until);
        }
    }

    /// One macro step of at most `cycles` cycles, if one fits; whether it was taken.
    fn try_step(&mut self, array: &BlockArray, state: &mut ArrayState, cycles: u64) -> bool {
        let start = &state.worn_mm;
        let piece = pieces(array, start);
        // The start's part of the truncation estimate does not change as the step is retried.
        let left_out_at_start = left_out_per_cycle_mm(array, start);
        loop {
            let n = (self.next_step_cycles.floor() as u64).min(cycles);
            if n < FEWEST_CYCLES_PER_STEP {
                self.next_step_cycles = self.next_step_cycles.max(2.0 * FEWEST_CYCLES_PER_STEP as f64);
                return false;
            }
            let h = n as f64;
            let whole = rk4(array, start, h);
            let half = rk4(array, start, 0.5 * h);
            let doubled = rk4(array, &half, 0.5 * h);
            let end: Vec<f64> = doubled.iter().zip(&whole).map(|(d, w)| d + (d - w) / 15.0).collect();
            let integration_error =
                doubled.iter().zip(&whole).map(|(d, w)| (d - w).abs() / 15.0).fold(0.0, f64::max);
            let truncation_error = h * left_out_at_start.max(left_out_per_cycle_mm(array, &end));
            // The spread is a difference of two heights: twice any one's error.
            let error_mm = 2.0 * (integration_error + truncation_error);
            let budget_mm = self.error_per_cycle_mm * h;
            let same_piece = [&half, &whole, &end].iter().all(|h| pieces(array, h) == piece);
            if error_mm.is_finite() && error_mm <= budget_mm && same_piece {
                state.worn_mm = end;
                state.cycle += n;
                self.statistics.macro_steps += 1;
                self.statistics.estimated_error += error_mm / self.height_scale_mm;
                self.next_step_cycles = h * step_factor(error_mm, budget_mm).min(4.0);
                return true;
            }
            self.next_step_cycles = h * step_factor(error_mm, budget_mm).clamp(0.1, 0.5);
        }
    }
}

/// q(h): each block's wear in one cycle from heights `worn_mm` [mm] (the coupling's load and
/// slip solves, [`BlockArray::stroke`]).
fn wear_mm(array: &BlockArray, worn_mm: &[f64]) -> Vec<f64> {
    array.stroke(worn_mm).wear_mm
}

/// Every block's piece at heights `worn_mm`.
fn pieces(array: &BlockArray, worn_mm: &[f64]) -> Vec<BlockPiece> {
    let stroke = array.stroke(worn_mm);
    stroke
        .load_n
        .iter()
        .zip(&stroke.slip_mm)
        .map(|(&load, &slip)| {
            if load <= ROUNDING_LOAD_FRACTION * array.total_load_n {
                BlockPiece::Lifted
            } else if slip <= 0.0 {
                BlockPiece::Sticking
            } else if slip >= array.stroke_mm {
                BlockPiece::FullStroke
            } else {
                BlockPiece::Slipping
            }
        })
        .collect()
}

/// `a + s b`.
fn offset(a: &[f64], s: f64, b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(a, b)| a + s * b).collect()
}

/// q, J q and q''(q, q) at `worn_mm`, from q one cycle's change either side.
fn increment_and_derivatives(array: &BlockArray, worn_mm: &[f64]) -> [Vec<f64>; 3] {
    let q = wear_mm(array, worn_mm);
    let (plus, minus) =
        (wear_mm(array, &offset(worn_mm, 1.0, &q)), wear_mm(array, &offset(worn_mm, -1.0, &q)));
    let jq = plus.iter().zip(&minus).map(|(p, m)| 0.5 * (p - m)).collect();
    let second = plus.iter().zip(&minus).zip(&q).map(|((p, m), q)| p - 2.0 * q + m).collect();
    [q, jq, second]
}

/// g = q - J q / 2.
fn modified_rate(array: &BlockArray, worn_mm: &[f64]) -> Vec<f64> {
    let [q, jq, _] = increment_and_derivatives(array, worn_mm);
    offset(&q, -0.5, &jq)
}

/// The largest of the terms g leaves out, J J q / 3 + q''(q, q) / 12, over the blocks: the error
/// per cycle of following g instead of the map [mm].
fn left_out_per_cycle_mm(array: &BlockArray, worn_mm: &[f64]) -> f64 {
    let [_, jq, second] = increment_and_derivatives(array, worn_mm);
    let (plus, minus) =
        (wear_mm(array, &offset(worn_mm, 1.0, &jq)), wear_mm(array, &offset(worn_mm, -1.0, &jq)));
    plus.iter()
        .zip(&minus)
        .zip(&second)
        .map(|((p, m), s)| (0.5 * (p - m)).abs() / 3.0 + s.abs() / 12.0)
        .fold(0.0, f64::max)
}

/// One classical RK4 step of `h` cycles of g from `worn_mm`.
fn rk4(array: &BlockArray, worn_mm: &[f64], h: f64) -> Vec<f64> {
    let k1 = modified_rate(array, worn_mm);
    let k2 = modified_rate(array, &offset(worn_mm, 0.5 * h, &k1));
    let k3 = modified_rate(array, &offset(worn_mm, 0.5 * h, &k2));
    let k4 = modified_rate(array, &offset(worn_mm, h, &k3));
    (0..worn_mm.len()).map(|i| worn_mm[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn scenario(file: &str) -> Scenario {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(file);
        crate::scenario::load(&path).unwrap().scenario
    }

    /// Macro steps against the exact map over a whole run, at every decade: the dimensionless
    /// spread within the tolerance they aim at, and the estimate honest (the summed estimates
    /// at least a tenth of the error made).
    #[test]
    fn macro_steps_stay_within_the_tolerance_of_the_exact_map_and_save_cycles() {
        let mut steady = scenario("array4.ron");
        for (b, mu) in steady.blocks.iter_mut().zip([0.30, 0.32, 0.34, 0.36]) {
            b.friction = mu;
        }
        let cases = [
            ("array4", scenario("array4.ron"), 3_000_000),
            ("array8_heavy", scenario("array8_heavy.ron"), 1_000_000),
            ("steady", steady, 3_000_000),
            ("tilting_pair", scenario("tilting_pair.ron"), 1_000_000),
            ("tilting_triple", scenario("tilting_triple.ron"), 1_000_000),
            ("tilting_triple_sticking", scenario("tilting_triple_sticking.ron"), 1_000_000),
        ];
        for (name, s, cycles) in cases {
            let array = BlockArray::from_scenario(&s);
            let mut stepper = ArrayMacroStepper::new(&array, cycles);
            let (mut exact, mut stepped) = (array.start(), array.start());
            let mut worst: f64 = 0.0;
            for decade in 1..=6 {
                let cycle = (cycles / 10u64.pow(6)) * 10u64.pow(decade);
                array.run_to(&mut exact, cycle);
                stepper.run_to(&array, &mut stepped, cycle);
                assert_eq!(stepped.cycle, cycle);
                let (e, m) = (array.dimensionless_heights(&exact), array.dimensionless_heights(&stepped));
                let spread = |h: &[f64]| {
                    h.iter().fold(f64::MIN, |a, &b| a.max(b)) - h.iter().fold(f64::MAX, |a, &b| a.min(b))
                };
                worst = worst.max((spread(&e) - spread(&m)).abs());
                for (i, (e, m)) in e.iter().zip(&m).enumerate() {
                    assert!(
                        (e - m).abs() <= TOLERANCE_HEIGHT_DIFFERENCE,
                        "{name}, cycle {cycle}, block {i}: {e} vs {m}"
                    );
                }
            }
            let s = stepper.statistics;
            assert!(worst <= TOLERANCE_HEIGHT_DIFFERENCE, "{name}: spread off by {worst:e}");
            assert!(s.estimated_error <= TOLERANCE_HEIGHT_DIFFERENCE, "{name}: {s:?}");
            assert!(s.steps() * 10 <= cycles, "{name}: {s:?} for {cycles} cycles");
        }
    }
}
