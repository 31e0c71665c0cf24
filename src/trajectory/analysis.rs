//! Reading an [`Outcome`] off a trajectory, the same way for every iterating model.
//!
//! - Settled: the approach to either terminal state is geometric, so the height difference still
//!   to come is estimated from how fast its per-cycle change decays between the last sample and
//!   the one at 90 % of the run: remaining = |v| / k, with v the last rate and k the decay per
//!   cycle. The run is settled when that estimate is below [`SETTLE_HEIGHT_DIFFERENCE`], when
//!   the wear imbalance is below what the model can resolve (its relative rate resolution times
//!   the largest wear per cycle of the run), or when dH has stopped changing altogether.
//! - Regime of a settled run: steady wear when both blocks still wear alike in the last stroke
//!   (the smaller wear at least half the larger), zero wear when one block has stopped wearing.
//! - Time constant: the first cycle at which |dH - dH(0)| reaches (1 - 1/e) of its final value,
//!   interpolated linearly between samples and rounded up to a whole cycle.

use super::{Sample, Trajectory};
use crate::models::{Outcome, Regime};

/// A run counts as settled when less than this much dH is estimated still to come. It is ten times
/// below the tightest default comparison tolerance (1e-3), so settling error cannot decide a check.
pub const SETTLE_HEIGHT_DIFFERENCE: f64 = 1e-4;

/// Smaller-to-larger per-cycle wear ratio above which both blocks count as still wearing.
const STEADY_WEAR_RATIO: f64 = 0.5;

/// The outcome a trajectory shows. Panics on an empty trajectory (models always record cycle 0).
pub fn outcome(trajectory: &Trajectory) -> Outcome {
    let last = trajectory.last().expect("a trajectory holds at least its first sample");
    let settling = settling(trajectory);
    let (regime, time_constant_cycles, more_cycles_needed) = match settling {
        Settling::Settled => (regime_of(last), time_constant(trajectory), None),
        Settling::Unsettled { more_cycles } => (Regime::Undecided, None, more_cycles),
    };
    Outcome {
        regime,
        final_height_difference: Some(last.height_difference),
        final_load_fraction_a: Some(last.load_fraction_a),
        time_constant_cycles,
        cycles: Some(last.cycle),
        more_cycles_needed,
        statistics: None,
    }
}

/// (1 - 1/e) |dH(end) - dH(0)|: the change of the height difference at one time constant.
pub fn time_constant_threshold(trajectory: &Trajectory) -> Option<f64> {
    let (first, last) = (trajectory.first()?, trajectory.last()?);
    let change = (last.height_difference - first.height_difference).abs();
    (change > 0.0).then(|| (1.0 - (-1.0f64).exp()) * change)
}

enum Settling {
    Settled,
    Unsettled { more_cycles: Option<u64> },
}

fn settling(trajectory: &Trajectory) -> Settling {
    let samples = trajectory.samples();
    let last = samples[samples.len() - 1];
    let rate_last = last.height_difference_rate();
    let largest_wear = samples.iter().flat_map(|s| s.wear_per_cycle).map(f64::abs).fold(0.0, f64::max);
    if rate_last.abs() <= trajectory.relative_rate_resolution * largest_wear {
        return Settling::Settled;
    }
    let baseline = samples.iter().rev().find(|s| (s.cycle as f64) <= 0.9 * last.cycle as f64);
    let Some(earlier) = baseline else {
        return Settling::Unsettled { more_cycles: None };
    };
    // dH did not move at all over the last tenth of the run: the per-cycle change is below what
    // floating point can add to dH (the map's precision floor, about ulp(dH) / Xs from the
    // terminal value), so nothing more can happen.
    if earlier.height_difference == last.height_difference && earlier.cycle < last.cycle {
        return Settling::Settled;
    }
    let rate_earlier = earlier.height_difference_rate();
    let decaying = rate_earlier.signum() == rate_last.signum() && rate_last.abs() < rate_earlier.abs();
    if !decaying {
        return Settling::Unsettled { more_cycles: None };
    }
    let decay_per_cycle = (rate_earlier.abs() / rate_last.abs()).ln() / (last.cycle - earlier.cycle) as f64;
    let remaining = rate_last.abs() / decay_per_cycle;
    if remaining <= SETTLE_HEIGHT_DIFFERENCE {
        Settling::Settled
    } else {
        let more = (remaining / SETTLE_HEIGHT_DIFFERENCE).ln() / decay_per_cycle;
        Settling::Unsettled { more_cycles: Some(more.ceil() as u64) }
    }
}

fn regime_of(last: &Sample) -> Regime {
    let [a, b] = last.wear_per_cycle;
    let (small, large) = (a.min(b), a.max(b));
    if large > 0.0 && small >= STEADY_WEAR_RATIO * large {
        Regime::SteadyWear
    } else {
        Regime::ZeroWear
    }
}

fn time_constant(trajectory: &Trajectory) -> Option<f64> {
    let threshold = time_constant_threshold(trajectory)?;
    let samples = trajectory.samples();
    let start = samples[0].height_difference;
    let change = |s: &Sample| (s.height_difference - start).abs();
    let k = samples.iter().position(|s| change(s) >= threshold)?;
    let (before, after) = (&samples[k - 1], &samples[k]);
    let fraction = (threshold - change(before)) / (change(after) - change(before));
    Some((before.cycle as f64 + fraction * (after.cycle - before.cycle) as f64).ceil())
}
