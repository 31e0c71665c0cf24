//! Reading an [`Outcome`] off a trajectory, the same way for every iterating model and every
//! block count (the paper's pair is the N = 2 case, with its own fields added).
//!
//! - Settled: how the rate of the height coordinate (dH for a pair, the spread for N blocks)
//!   decays over the run's last fifth is fitted ([`decay_fit`]): geometric (the rate falls by a
//!   fixed factor per cycle, a terminal state with a nonzero linear rate) or algebraic (the rate
//!   falls as a power of the cycle count, as on the criterion, where the linear rate vanishes and
//!   the distance left falls as 1/n). The fit estimates the change still to come; the run is
//!   settled when that can no longer decide a check: at most a tenth of the tightest tolerance
//!   of each check the outcome is compared in, the final values' and the time constant's
//!   ([`settle_target`]), or within the model's own dH error bound. Without a clean decay, a run
//!   is settled only when its rate is below what the model resolves or dH has not moved over the
//!   last tenth by more than the model's error bound.
//! - Regime of a settled run: steady wear when the carrying blocks still wear alike (the least at
//!   least half the most), zero wear when the wear has stopped. For an algebraic approach each
//!   block's wear is first carried to the end of the approach (extrapolated linearly in the
//!   distance still to go): on the criterion the wear of both blocks dies out with the distance.
//! - Time constant: only of a settled run that neither grows without bound nor stays within its
//!   error: the first cycle at which |dH - dH(0)| reaches (1 - 1/e) of its final value,
//!   interpolated linearly between samples and rounded up to a whole cycle, when that change is
//!   at least ten times the model's dH error bound over the run.
//! - Unbounded wear (the split fixed, the heights parting at a steady rate): no time constant
//!   (63.2 % of a linear growth is 0.632 of whatever the run's length was); the spread's growth
//!   per cycle instead.

use super::{Sample, Trajectory};
use crate::outcome::{Approach, BlockOutcome, Outcome, Regime, LIFT_OFF_LOAD_FRACTION};

/// The load split counts as fixed over the last tenth of an N-block run when no block's FN/FT
/// moved by more than this: ten times below the tightest load-fraction tolerance (1e-3).
pub const STATIONARY_LOAD_FRACTION: f64 = 1e-4;

/// A wear imbalance that shrank by less than this factor over the last tenth of the run is not
/// dying out: with a fixed split, the heights part for ever (unbounded wear).
const PERSISTENT_IMBALANCE_RATIO: f64 = 0.9;

/// One block carries the load when max(FN_a, FN_b)/FT reaches this: the run has run away.
pub const RUNAWAY_LOAD_FRACTION: f64 = 0.9;

/// Whether block a's load fraction means one block carries at least [`RUNAWAY_LOAD_FRACTION`].
pub fn has_run_away(load_fraction_a: f64) -> bool {
    (load_fraction_a - 0.5).abs() >= RUNAWAY_LOAD_FRACTION - 0.5
}

/// A run is settled for the checks of its final values (FN/FT and the height coordinate, both
/// absolute) when less than this much of the height coordinate is estimated still to come: a
/// tenth of the tightest default tolerance of those checks (1e-3, the closed forms';
/// `compare::tolerance`, where a test ties the two), so that what is still to come cannot decide
/// them. FN_a/FT moves by g = kappa/kN (1/2 for equal springs) of it.
pub const SETTLE_HEIGHT_DIFFERENCE: f64 = 1e-4;

/// ... and for its time constant when the change still to come can move the time constant by at
/// most this, relative: a tenth of the tightest default time-constant tolerance (5e-3, the closed
/// forms'). The time constant is the crossing of (1 - 1/e) of the change so far; a remainder R
/// still to come moves that threshold by (1 - 1/e) R, so the crossing by (1 - 1/e) R / v(tau),
/// v the rate of the height coordinate there, to first order and for any shape of approach
/// ([`settle_target`]). Geometrically (v(tau) = C / (e tau), C the whole change) that is
/// (e - 1) R / C relative; algebraically on the criterion (eps0 / (1 + G eps0 n)) e R / C. The
/// rule replaced one that asked R <= 1e-4 C of every run, which needed 9.2 time constants of a
/// geometric approach where 8.1 resolve the time constant to a tenth of its tolerance (issue 28).
pub const SETTLE_TIME_CONSTANT_ERROR: f64 = 5e-4;

/// Smaller-to-larger per-cycle wear ratio above which both blocks count as still wearing.
const STEADY_WEAR_RATIO: f64 = 0.5;

/// A block's wear carried to the end of an algebraic approach that is below this fraction of its
/// wear now has died out with the distance (zero wear); a steady state keeps all of it.
const DYING_WEAR_FRACTION: f64 = 0.1;

/// Fitted exponents q (the rate v with v^-q linear in n) at or above this mark an algebraic
/// approach: q = 0 is geometric, q = 1/2 the criterion's v ~ eps^2 (distance ~ 1/n); the mark sits
/// between them.
const ALGEBRAIC_EXPONENT: f64 = 0.25;

/// The outcome a trajectory shows. Panics on an empty trajectory (models always record cycle 0).
/// - Unbounded wear: not settled, yet over the last tenth of the run the split moved by at most
///   [`STATIONARY_LOAD_FRACTION`] and the imbalance shrank by less than
///   [`PERSISTENT_IMBALANCE_RATIO`] (a pair on the paper's platen cannot reach it).
/// - Steady wear, N blocks: every carrying block wears, the least at least half the most, and the
///   most more than the model resolves of the run's largest wear per cycle (below it a sticking
///   block's creep, not wear). Here a block carries when its FN/FT is above what the model
///   resolves: [`LIFT_OFF_LOAD_FRACTION`] or the trajectory's relative rate resolution, the
///   larger (the rig's loads are good to ~1e-3, its 2e-3 resolution). The pair: both blocks wear
///   alike.
/// - Zero wear otherwise (the carrying blocks stick, or the wear is dying out).
pub fn outcome(trajectory: &Trajectory) -> Outcome {
    let last = trajectory.last().expect("a trajectory holds at least its first sample");
    let pair = trajectory.block_names.is_none();
    let resolved = LIFT_OFF_LOAD_FRACTION.max(trajectory.relative_rate_resolution);
    let largest_wear = largest_wear_per_cycle(trajectory);
    let wear_floor = resolved * largest_wear;
    let regime_at = |wear: &[f64]| {
        if pair {
            pair_regime(wear)
        } else {
            array_regime(last, wear, resolved, wear_floor)
        }
    };
    let mut outcome = Outcome::new(Regime::Undecided);
    match settling(trajectory) {
        Settling::Settled { decay } => {
            let wear = match &decay {
                Some(fit) if fit.approach == Approach::Algebraic => fit.wear_at_end(trajectory),
                _ => last.blocks.iter().map(|b| b.wear_per_cycle).collect(),
            };
            outcome.regime = regime_at(&wear);
            outcome.approach = decay.map(|fit| fit.approach);
            outcome.time_constant_cycles = time_constant(trajectory);
        }
        Settling::Unsettled { .. } if !pair && has_fixed_split_and_persistent_imbalance(trajectory) => {
            outcome.regime = Regime::UnboundedWear;
            outcome.spread_growth_per_cycle = Some(last.height_difference_rate().abs());
        }
        Settling::Unsettled { more_cycles, approach } => {
            outcome.more_cycles_needed = more_cycles;
            outcome.approach = approach;
        }
    }
    let names: Vec<String> = match &trajectory.block_names {
        Some(names) => names.clone(),
        None => (0..last.blocks.len()).map(crate::scenario::default_block_name).collect(),
    };
    outcome.blocks = last
        .blocks
        .iter()
        .enumerate()
        .map(|(i, b)| BlockOutcome {
            name: names.get(i).cloned().unwrap_or_else(|| i.to_string()),
            final_load_fraction: Some(b.load_fraction),
            final_height: Some(b.height),
            final_wear_per_cycle: Some(b.wear_per_cycle),
            sticking: Some(
                b.load_fraction >= LIFT_OFF_LOAD_FRACTION && b.slip_fraction <= STICKING_SLIP_FRACTION,
            ),
            lift_off_cycle: lift_off_cycle(trajectory, i),
        })
        .collect();
    if pair {
        // The pair's split is FN_a/FT and the rest, as its recordings keep it (the rig's two
        // loads sum to FT within 1e-11 of it).
        outcome.blocks[1].final_load_fraction = Some(1.0 - last.load_fraction_a());
    }
    outcome.cycles = Some(last.cycle);
    outcome.carrying_blocks =
        Some(last.blocks.iter().filter(|b| b.load_fraction >= LIFT_OFF_LOAD_FRACTION).count());
    outcome.wearing_blocks =
        Some(last.blocks.iter().filter(|b| b.wear_per_cycle > LIFT_OFF_LOAD_FRACTION * largest_wear).count());
    if pair {
        outcome.final_height_difference = Some(last.height_difference);
        outcome.final_load_fraction_a = Some(last.load_fraction_a());
        outcome.runaway_cycles = runaway_cycles(trajectory);
    }
    outcome
}

/// A block whose slip is at most this fraction of the stroke sticks: the rig's held-block
/// self-check allows 1e-3 L of creep; the map's sticking blocks slip exactly 0.
pub const STICKING_SLIP_FRACTION: f64 = 1e-3;

/// The pair: steady wear when both blocks still wear alike.
fn pair_regime(wear: &[f64]) -> Regime {
    let (small, large) = (wear[0].min(wear[1]), wear[0].max(wear[1]));
    if large > 0.0 && small >= STEADY_WEAR_RATIO * large {
        Regime::SteadyWear
    } else {
        Regime::ZeroWear
    }
}

/// N blocks: steady wear when every block carrying in `last` wears (`wear`, per block) alike and
/// more than the floor.
fn array_regime(last: &Sample, wear: &[f64], resolved_load_fraction: f64, wear_floor: f64) -> Regime {
    let carrying = last.blocks.iter().zip(wear).filter(|(b, _)| b.load_fraction >= resolved_load_fraction);
    let (least, most) =
        carrying.map(|(_, &w)| w).fold((f64::INFINITY, 0.0f64), |(lo, hi), w| (lo.min(w), hi.max(w)));
    if most > wear_floor && least >= STEADY_WEAR_RATIO * most {
        Regime::SteadyWear
    } else {
        Regime::ZeroWear
    }
}
fn has_fixed_split_and_persistent_imbalance(trajectory: &Trajectory) -> bool {
    let samples = trajectory.samples();
    let last = &samples[samples.len() - 1];
    let Some(earlier) = samples.iter().rev().find(|s| (s.cycle as f64) <= 0.9 * last.cycle as f64) else {
        return false;
    };
    let split_moved = earlier
        .blocks
        .iter()
        .zip(&last.blocks)
        .map(|(a, b)| (a.load_fraction - b.load_fraction).abs())
        .fold(0.0, f64::max);
    let (now, before) = (last.height_difference_rate().abs(), earlier.height_difference_rate().abs());
    earlier.cycle < last.cycle
        && split_moved <= STATIONARY_LOAD_FRACTION
        && now >= PERSISTENT_IMBALANCE_RATIO * before
}

/// The cycle of the first sample of the run's last stretch in which block `i` carries less than
/// [`LIFT_OFF_LOAD_FRACTION`]; `None` when it carries more at the end.
fn lift_off_cycle(trajectory: &Trajectory, i: usize) -> Option<u64> {
    let samples = trajectory.samples();
    let carrying = |s: &Sample| s.blocks[i].load_fraction >= LIFT_OFF_LOAD_FRACTION;
    if carrying(samples.last()?) {
        return None;
    }
    let from = samples.iter().rposition(carrying).map_or(0, |k| k + 1);
    Some(samples[from].cycle)
}

/// A change of dH counts as resolved when it is this many times the model's dH error bound over
/// the run: an order of magnitude, so that the 63.2 % crossing is not moved by the error.
pub const RESOLVED_CHANGE_FACTOR: f64 = 10.0;

/// (1 - 1/e) |dH(end) - dH(0)|: the change of the height difference at one time constant; `None`
/// when the whole change is not resolved ([`resolved_change`]).
pub fn time_constant_threshold(trajectory: &Trajectory) -> Option<f64> {
    let change = height_difference_change(trajectory)?;
    (change > resolved_change(trajectory)).then(|| (1.0 - (-1.0f64).exp()) * change)
}

/// |dH(end) - dH(0)|.
pub fn height_difference_change(trajectory: &Trajectory) -> Option<f64> {
    Some((trajectory.last()?.height_difference - trajectory.first()?.height_difference).abs())
}

/// The smallest dH change the run resolves: [`RESOLVED_CHANGE_FACTOR`] times the model's dH
/// error bound over it.
pub fn resolved_change(trajectory: &Trajectory) -> f64 {
    RESOLVED_CHANGE_FACTOR * trajectory.height_difference_resolution
}

fn largest_height(sample: &Sample) -> f64 {
    sample.blocks.iter().map(|b| b.height.abs()).fold(0.0, f64::max)
}

fn largest_wear_per_cycle(trajectory: &Trajectory) -> f64 {
    trajectory.samples().iter().flat_map(|s| &s.blocks).map(|b| b.wear_per_cycle.abs()).fold(0.0, f64::max)
}

enum Settling {
    /// `decay`: the fit of the approach, where the rate decays cleanly.
    Settled {
        decay: Option<DecayFit>,
    },
    Unsettled {
        more_cycles: Option<u64>,
        approach: Option<Approach>,
    },
}

/// The change of the height coordinate still to come at which a run counts as settled: small
/// enough for every check the map's outcome is compared in. At most [`SETTLE_HEIGHT_DIFFERENCE`]
/// (the final values) and, where the run has a time constant, at most what moves it by
/// [`SETTLE_TIME_CONSTANT_ERROR`] relative: R <= E tau v(tau) / (1 - 1/e), with v(tau) the rate of
/// the height coordinate over the two samples about the crossing. Never below the model's own dH
/// error bound (below it, nothing more can be resolved).
pub fn settle_target(trajectory: &Trajectory) -> f64 {
    let time_constant = time_constant_crossing(trajectory).map_or(f64::INFINITY, |crossing| {
        SETTLE_TIME_CONSTANT_ERROR * crossing.cycle * crossing.rate / (1.0 - (-1.0f64).exp())
    });
    SETTLE_HEIGHT_DIFFERENCE.min(time_constant).max(trajectory.height_difference_resolution)
}

fn settling(trajectory: &Trajectory) -> Settling {
    let samples = trajectory.samples();
    let last = &samples[samples.len() - 1];
    let target = settle_target(trajectory);
    if let Some(fit) = decay_fit(trajectory) {
        return if fit.remaining <= target {
            Settling::Settled { decay: Some(fit) }
        } else {
            Settling::Unsettled { more_cycles: fit.cycles_until(target), approach: Some(fit.approach) }
        };
    }
    // No clean decay: the rate is noise at the model's floor, constant, or growing.
    let rate_last = last.height_difference_rate();
    if rate_last.abs() <= trajectory.relative_rate_resolution * largest_wear_per_cycle(trajectory) {
        return Settling::Settled { decay: None };
    }
    // dH did not move over the last tenth of the run by more than the model's error bound (for
    // the exact map, often not at all: the per-cycle change is below what floating point can add
    // to dH), so nothing more can be resolved.
    let earlier = samples.iter().rev().find(|s| (s.cycle as f64) <= 0.9 * last.cycle as f64);
    match earlier {
        Some(earlier)
            if earlier.cycle < last.cycle
                && (earlier.height_difference - last.height_difference).abs()
                    <= trajectory.height_difference_resolution =>
        {
            Settling::Settled { decay: None }
        }
        _ => Settling::Unsettled { more_cycles: None, approach: None },
    }
}

/// How the rate v of the height coordinate decays at the end of a run, fitted on three samples
/// (the last, the last at or before 90 % of its cycle, and the last at or before 90 % of that's):
/// v^-q linear in n, so the distance still to go eps ~ v^(1 - q) falls as a power of n (q > 0) or
/// geometrically (q -> 0, ln v linear in n). The criterion's v = G eps^2 gives q = 1/2.
#[derive(Debug, Clone, Copy)]
struct DecayFit {
    approach: Approach,
    /// q, in [0, MAX_EXPONENT].
    exponent: f64,
    /// d(v^-q)/dn over the last stretch (for q = 0, -d(ln v)/dn).
    slope: f64,
    /// The last sample's v^-q (for q = 0, unused).
    scaled_rate: f64,
    /// The estimated change of the height coordinate still to come.
    remaining: f64,
    /// The last stretch: its two samples' cycles and the distance covered between them.
    from_cycle: u64,
    to_cycle: u64,
    covered: f64,
}

/// The largest exponent fitted: v^-0.9, a distance falling as n^-(1/9), slower than any
/// approach the models show.
const MAX_EXPONENT: f64 = 0.9;

/// Rates within this many units of roundoff of the wear terms they are the difference of are
/// noise and not fitted ([`rate_noise_floor`]).
const FIT_NOISE_ULPS: f64 = 1000.0;

/// [`FIT_NOISE_ULPS`] units of roundoff of the wear terms whose difference is the rate at
/// `sample`, with the rounding of the height their loads are computed from.
/// - The pair: its split follows from the carried height difference y (Eq. 5; the map's samples
///   take it from y, the rigs measure their loads), which stays near [-1, 1] however long the
///   run, so the terms round at the size of this stroke's wear. On the criterion that wear dies
///   as 1/n and the rate as 1/n^2, and the floor follows it down: b.friction 0.50, dmu 0.01 is
///   resolved up to 1e16 cycles (issue 28). Before, the floor was the N-block one below, under
///   which the rate there fell long before the run had settled.
/// - N blocks share the load through their heights themselves, which grow with the run: the
///   largest height (at least 1) times the run's largest wear per cycle (steady_wear.ron's noise
///   after 2e5 cycles when the pair's split was read so, H ~ 56: 6e-14 of the wear per cycle).
fn rate_noise_floor(trajectory: &Trajectory, sample: &Sample) -> f64 {
    let (height, wear) = if trajectory.block_names.is_none() {
        let wear_now = sample.blocks.iter().map(|b| b.wear_per_cycle.abs()).fold(0.0, f64::max);
        (sample.height_difference.abs(), wear_now)
    } else {
        (largest_height(sample), largest_wear_per_cycle(trajectory))
    };
    FIT_NOISE_ULPS * f64::EPSILON * height.max(1.0) * wear
}

/// A fit counts only if the distance it says was covered over the last stretch is within this
/// fraction of the distance the height coordinate moved: noise that happens to fall three times
/// in a row is not a decay.
const FIT_COVERED_MISMATCH: f64 = 0.2;

/// Below this exponent the geometric forms are used (their limit, without the division by q).
const GEOMETRIC_EXPONENT: f64 = 1e-6;

fn decay_fit(trajectory: &Trajectory) -> Option<DecayFit> {
    let samples = trajectory.samples();
    let at_or_before = |cycle: f64| samples.iter().rev().find(|s| (s.cycle as f64) <= cycle);
    let s2 = samples.last()?;
    let s1 = at_or_before(0.9 * s2.cycle as f64)?;
    let s0 = at_or_before(0.9 * s1.cycle as f64)?;
    let (v0, v1, v2) =
        (s0.height_difference_rate(), s1.height_difference_rate(), s2.height_difference_rate());
    let same_sign = v0.signum() == v1.signum() && v1.signum() == v2.signum();
    // A rate this close to the rounding of the wear terms it is the difference of is noise.
    let floor = rate_noise_floor(trajectory, s2);
    if !(s0.cycle < s1.cycle
        && s1.cycle < s2.cycle
        && same_sign
        && v0.abs() > v1.abs()
        && v1.abs() > v2.abs()
        && v2.abs() > floor)
    {
        return None;
    }
    let (n0, n1, n2) = (s0.cycle as f64, s1.cycle as f64, s2.cycle as f64);
    let (l0, l1, l2) = (v0.abs().ln(), v1.abs().ln(), v2.abs().ln());
    // The slope of v^-q over a stretch, divided by q (so that q -> 0 gives -d ln v / dn).
    let slope = |q: f64, (la, na): (f64, f64), (lb, nb): (f64, f64)| {
        if q < GEOMETRIC_EXPONENT {
            (la - lb) / (nb - na)
        } else {
            ((-q * lb).exp() - (-q * la).exp()) / (q * (nb - na))
        }
    };
    // v^-q bends upwards for q above the true exponent, downwards below it.
    let bend = |q: f64| slope(q, (l1, n1), (l2, n2)) / slope(q, (l0, n0), (l1, n1)) - 1.0;
    let exponent = if bend(0.0) >= 0.0 {
        0.0
    } else if bend(MAX_EXPONENT) <= 0.0 {
        MAX_EXPONENT
    } else {
        let (mut lo, mut hi) = (0.0, MAX_EXPONENT);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if bend(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let q = exponent;
    let stretch_slope = slope(q, (l1, n1), (l2, n2));
    let v = v2.abs();
    // eps = int_n^inf v dn: v / k geometrically; q u v / (alpha (1 - q)) with u = v^-q and
    // alpha = du/dn = q * stretch_slope.
    let scaled_rate = (-q * l2).exp();
    let remaining = scaled_rate * v / (stretch_slope * (1.0 - q));
    // The fit must account for how far the height coordinate moved over the last stretch, and in
    // the rate's direction: eps ~ v^(1 - q), so it covered eps2 ((v1 / v2)^(1 - q) - 1).
    let moved = s2.height_difference - s1.height_difference;
    let covered = moved.abs();
    let predicted = remaining * ((v1 / v2).abs().powf(1.0 - q) - 1.0);
    if moved * v2.signum() <= 0.0 || (predicted / covered - 1.0).abs() > FIT_COVERED_MISMATCH {
        return None;
    }
    Some(DecayFit {
        approach: if q >= ALGEBRAIC_EXPONENT { Approach::Algebraic } else { Approach::Geometric },
        exponent: q,
        slope: stretch_slope,
        scaled_rate,
        remaining,
        from_cycle: s1.cycle,
        to_cycle: s2.cycle,
        covered,
    })
    .filter(|fit| fit.remaining.is_finite() && fit.remaining > 0.0)
}

impl DecayFit {
    /// Further cycles until the distance still to go is `target`: eps falls as u^-(1-q)/q, u
    /// growing linearly (geometrically, ln(eps / target) / k).
    /// `None` when the fit gives no finite count (a rate so slow that the quotient overflows):
    /// no estimate rather than u64::MAX cycles.
    fn cycles_until(&self, target: f64) -> Option<u64> {
        let ratio = self.remaining / target;
        let more = if self.exponent < GEOMETRIC_EXPONENT {
            ratio.ln() / self.slope
        } else {
            let q = self.exponent;
            (self.scaled_rate / (q * self.slope)) * (ratio.powf(q / (1.0 - q)) - 1.0)
        };
        (more.is_finite() && more < u64::MAX as f64).then(|| more.max(1.0).ceil() as u64)
    }

    /// Each block's wear per cycle carried to the end of the approach: linear in the distance
    /// still to go through the last stretch's two samples.
    fn wear_at_end(&self, trajectory: &Trajectory) -> Vec<f64> {
        let samples = trajectory.samples();
        let at = |cycle: u64| samples.iter().find(|s| s.cycle == cycle).expect("the fit's sample");
        let (before, last) = (at(self.from_cycle), at(self.to_cycle));
        let (far, near) = (self.remaining + self.covered, self.remaining);
        last.blocks
            .iter()
            .zip(&before.blocks)
            .map(|(now, then)| {
                let per_distance = (then.wear_per_cycle - now.wear_per_cycle) / (far - near);
                let at_end = now.wear_per_cycle - per_distance * near;
                // Dying with the distance (or overshooting zero): none left.
                if at_end <= DYING_WEAR_FRACTION * now.wear_per_cycle.abs() {
                    0.0
                } else {
                    at_end
                }
            })
            .collect()
    }
}

/// The first cycle with [`has_run_away`]: the first such sample's cycle when the sample before it
/// is the cycle before (the map resolves its crossing so), otherwise interpolated linearly in
/// |FN_a/FT - 1/2| between the two samples and rounded up.
fn runaway_cycles(trajectory: &Trajectory) -> Option<u64> {
    let samples = trajectory.samples();
    let k = samples.iter().position(|s| has_run_away(s.load_fraction_a()))?;
    if k == 0 {
        return Some(samples[0].cycle);
    }
    let (before, after) = (&samples[k - 1], &samples[k]);
    let excess = |s: &Sample| (s.load_fraction_a() - 0.5).abs();
    let fraction = ((RUNAWAY_LOAD_FRACTION - 0.5) - excess(before)) / (excess(after) - excess(before));
    let cycle = before.cycle as f64 + fraction.clamp(0.0, 1.0) * (after.cycle - before.cycle) as f64;
    Some((cycle.ceil() as u64).clamp(before.cycle + 1, after.cycle))
}

fn time_constant(trajectory: &Trajectory) -> Option<f64> {
    time_constant_crossing(trajectory).map(|crossing| crossing.cycle.ceil())
}

/// Where |dH - dH(0)| crosses (1 - 1/e) of its change so far.
struct Crossing {
    /// Interpolated linearly between the samples about it (not rounded).
    cycle: f64,
    /// |d dH / dn| between those samples.
    rate: f64,
}

fn time_constant_crossing(trajectory: &Trajectory) -> Option<Crossing> {
    let threshold = time_constant_threshold(trajectory)?;
    let samples = trajectory.samples();
    let start = samples[0].height_difference;
    let change = |s: &Sample| (s.height_difference - start).abs();
    let k = samples.iter().position(|s| change(s) >= threshold)?;
    let (before, after) = (&samples[k - 1], &samples[k]);
    let fraction = (threshold - change(before)) / (change(after) - change(before));
    let cycles = (after.cycle - before.cycle) as f64;
    Some(Crossing {
        cycle: before.cycle as f64 + fraction * cycles,
        rate: (change(after) - change(before)) / cycles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::{BlockSample, SampleSchedule};

    /// A sample with only the fields the analysis reads set.
    fn sample(cycle: u64, height_difference: f64, wear_per_cycle: [f64; 2]) -> Sample {
        let block = |wear_per_cycle| BlockSample {
            height: 0.0,
            load_fraction: 0.5,
            slip_fraction: 1.0,
            wear_per_cycle,
        };
        Sample { cycle, height_difference, blocks: wear_per_cycle.map(block).to_vec() }
    }

    /// dH(n) = 1 - exp(-k n) sampled every `every` cycles up to `cycles`; block a wears at the
    /// rate dH grows, block b at `wear_b` per cycle.
    fn approach(k: f64, cycles: u64, every: u64, wear_b: f64) -> Trajectory {
        let mut t = Trajectory::new(1e-10);
        for n in (0..=cycles).step_by(every as usize) {
            let rate = k * (-k * n as f64).exp();
            t.insert(sample(n, 1.0 - (-k * n as f64).exp(), [rate + wear_b, wear_b]));
        }
        t
    }

    #[test]
    fn a_geometric_approach_run_long_enough_is_settled_with_its_time_constant() {
        // Remaining dH after n cycles is exp(-k n): 1e-4 needs n = ln(1e4)/k = 9210 cycles.
        let o = outcome(&approach(1e-3, 20_000, 10, 0.0));
        assert_eq!(o.regime, Regime::ZeroWear);
        // 63.2 % of the change is reached at n = 1/k = 1000 (interpolated, rounded up).
        let tau = o.time_constant_cycles.unwrap();
        assert!((tau - 1000.0).abs() <= 2.0, "{tau}");
    }

    #[test]
    fn a_run_stopped_early_is_undecided_and_estimates_the_cycles_still_needed() {
        let o = outcome(&approach(1e-3, 5_000, 10, 0.0));
        assert_eq!(o.regime, Regime::Undecided);
        assert_eq!(o.time_constant_cycles, None);
        // About 9210 - 5000 more cycles to bring the remainder below 1e-4.
        let more = o.more_cycles_needed.unwrap() as f64;
        assert!((more - 4210.0).abs() < 50.0, "{more}");
    }

    /// The criterion's approach: the distance eps = 1 - dH falls as eps0 / (1 + G eps0 n) with
    /// eps0 = 1, G = 1e-4; each block's wear dies with the distance (block a wears
    /// G eps^2 + eps / 1000, block b eps / 1000), as on the pair's criterion.
    fn algebraic(cycles: u64) -> Trajectory {
        let g = 1e-4;
        let mut t = Trajectory::new(1e-10);
        let mut n = 0u64;
        while n <= cycles {
            let eps = 1.0 / (1.0 + g * n as f64);
            let b = 1e-3 * eps;
            t.insert(sample(n, 1.0 - eps, [g * eps * eps + b, b]));
            n = SampleSchedule::default().next_after(n);
        }
        t
    }

    #[test]
    fn an_algebraic_approach_is_recognised_and_settles_only_when_little_is_left() {
        // At 1e6 cycles eps = 1/101: a hundredth of the change is still to come.
        let o = outcome(&algebraic(1_000_000));
        assert_eq!((o.regime, o.approach), (Regime::Undecided, Some(Approach::Algebraic)));
        // eps must fall to 1e-4 (the change is ~1): 1 + G n = 1e4, n = 1e8, so ~9.9e7 more.
        let more = o.more_cycles_needed.unwrap() as f64;
        assert!((more / 9.9e7 - 1.0).abs() < 0.05, "{more}");
        // At 2e8 cycles eps = 5e-5: settled, and zero wear (the wear dies with the distance),
        // though both blocks still wear alike at the last sample.
        let o = outcome(&algebraic(200_000_000));
        assert_eq!((o.regime, o.approach), (Regime::ZeroWear, Some(Approach::Algebraic)));
        // 63.2 % of the change: eps = 1/e, n = (e - 1)/G = 17183.
        let tau = o.time_constant_cycles.unwrap();
        assert!((tau / 17183.0 - 1.0).abs() < 1e-3, "{tau}");
    }

    #[test]
    fn a_slow_algebraic_approach_is_fitted_however_far_its_wear_has_died() {
        // The criterion's law with G = 1e-9: at 2e13 cycles eps = 5e-5 and the rate G eps^2 =
        // 2.5e-18, far below the roundoff of the run's first wear (1e-3: 2.2e-16 at 1000 ulps) but
        // not of this stroke's (5e-8). Read against the first, the rate was noise, the run
        // settled without a fit and both blocks' equal wear read as steady wear.
        let g = 1e-9;
        let mut t = Trajectory::new(1e-10);
        let mut n = 0u64;
        while n <= 20_000_000_000_000 {
            let eps = 1.0 / (1.0 + g * n as f64);
            let b = 1e-3 * eps;
            t.insert(sample(n, 1.0 - eps, [g * eps * eps + b, b]));
            n = SampleSchedule::default().next_after(n);
        }
        let o = outcome(&t);
        assert_eq!((o.regime, o.approach), (Regime::ZeroWear, Some(Approach::Algebraic)));
    }

    #[test]
    fn a_small_change_is_settled_only_relative_to_itself() {
        // dH approaches 2.5e-11 with tau = 2000 cycles (Table 1's rig at FT = 1e-6 N): after 1000
        // cycles 61 % of it is still to come, whatever its absolute size.
        let scaled = |cycles| {
            let mut t = approach(5e-4, cycles, 10, 2.5e-4);
            let samples: Vec<Sample> = t.samples().to_vec();
            t = Trajectory::new(1e-10);
            for mut s in samples {
                s.height_difference *= 2.5e-11;
                s.blocks[0].wear_per_cycle = 2.5e-4 + (s.blocks[0].wear_per_cycle - 2.5e-4) * 2.5e-11;
                t.insert(s);
            }
            t
        };
        let o = outcome(&scaled(1000));
        assert_eq!((o.regime, o.time_constant_cycles), (Regime::Undecided, None));
        let o = outcome(&scaled(30_000));
        assert_eq!(o.regime, Regime::SteadyWear);
        let tau = o.time_constant_cycles.unwrap();
        assert!((tau - 2000.0).abs() <= 10.0, "{tau}");
    }

    #[test]
    fn unbounded_wear_has_no_time_constant_but_a_spread_growth_rate() {
        let mut t = Trajectory::new(1e-10);
        t.block_names = Some(vec!["a".into(), "b".into()]);
        for n in (0..=20_000u64).step_by(100) {
            t.insert(sample(n, 1.25e-5 * n as f64, [2.5e-5, 1.25e-5]));
        }
        let o = outcome(&t);
        assert_eq!((o.regime, o.time_constant_cycles), (Regime::UnboundedWear, None));
        assert_eq!(o.spread_growth_per_cycle, Some(1.25e-5));
    }

    #[test]
    fn steady_growth_is_never_settled() {
        let mut t = Trajectory::new(1e-10);
        for n in 0..=1000u64 {
            t.insert(sample(n, 1e-4 * n as f64, [2e-4, 1e-4]));
        }
        let o = outcome(&t);
        assert_eq!((o.regime, o.more_cycles_needed), (Regime::Undecided, None));
    }

    #[test]
    fn both_blocks_still_wearing_alike_is_steady_wear() {
        let o = outcome(&approach(1e-3, 20_000, 10, 1e-3));
        assert_eq!(o.regime, Regime::SteadyWear);
    }

    #[test]
    fn a_change_below_ten_times_the_models_dh_error_has_no_time_constant() {
        // Both wear 1e-3 per cycle; dH moves by 3e-9 against an error bound of 1e-9.
        let mut t = Trajectory::new(1e-10);
        t.height_difference_resolution = 1e-9;
        for (n, y) in [(0u64, 0.0), (50_000, 2e-9), (100_000, 3e-9)] {
            t.insert(sample(n, y, [1e-3, 1e-3]));
        }
        let o = outcome(&t);
        assert_eq!(o.regime, Regime::SteadyWear);
        assert_eq!(o.time_constant_cycles, None);
        // Ten times the error bound and more: resolved.
        t.height_difference_resolution = 2.9e-10;
        assert!(outcome(&t).time_constant_cycles.is_some());
    }

    #[test]
    fn a_run_whose_dh_stays_within_its_error_over_the_last_tenth_is_settled() {
        // A long steady run in macro steps: the imbalance left is rounding noise that does not
        // decay, but dH moves by less than the run's error bound; without that bound it would
        // never settle (it did not, before: issue 15).
        let mut t = Trajectory::new(1e-12);
        for (k, n) in [0u64, 10_000, 80_000_000, 100_000_000].into_iter().enumerate() {
            let noise = if k % 2 == 0 { 1e-13 } else { -1e-13 };
            t.insert(sample(n, if n == 0 { 0.0 } else { 0.17 + 1e-10 * k as f64 }, [1e-4 + noise, 1e-4]));
        }
        t.height_difference_resolution = 1e-9;
        assert_eq!(outcome(&t).regime, Regime::SteadyWear);
        t.height_difference_resolution = 0.0;
        assert_eq!(outcome(&t).regime, Regime::Undecided);
    }
}
