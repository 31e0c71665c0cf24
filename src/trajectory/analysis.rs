//! Reading an [`Outcome`] off a trajectory, the same way for every iterating model.
//!
//! - Settled: the approach to either terminal state is geometric, so the height difference still
//!   to come is estimated from how fast its per-cycle change decays between the last sample and
//!   the one at 90 % of the run: remaining = |v| / k, with v the last rate and k the decay per
//!   cycle. The run is settled when that estimate is below [`SETTLE_HEIGHT_DIFFERENCE`], when
//!   the wear imbalance is below what the model can resolve (its relative rate resolution times
//!   the largest wear per cycle of the run), or when dH has not moved over the last tenth of the
//!   run by more than the model's dH error bound.
//! - Regime of a settled run: steady wear when both blocks still wear alike in the last stroke
//!   (the smaller wear at least half the larger), zero wear when one block has stopped wearing.
//! - Time constant: the first cycle at which |dH - dH(0)| reaches (1 - 1/e) of its final value,
//!   interpolated linearly between samples and rounded up to a whole cycle. Only when that change
//!   is at least ten times the model's dH error bound over the run (below it, the "change" cannot
//!   be told from the model's own error).

use super::{Sample, Trajectory};
use crate::outcome::{BlockOutcome, Outcome, Regime, LIFT_OFF_LOAD_FRACTION};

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

/// A run counts as settled when less than this much dH is estimated still to come. It is ten times
/// below the tightest default comparison tolerance (1e-3), so settling error cannot decide a check.
pub const SETTLE_HEIGHT_DIFFERENCE: f64 = 1e-4;

/// Smaller-to-larger per-cycle wear ratio above which both blocks count as still wearing.
const STEADY_WEAR_RATIO: f64 = 0.5;

/// The outcome a trajectory shows: of the paper's pair, or of N blocks when the trajectory
/// names its blocks ([`array_outcome`]). Panics on an empty trajectory (models always record
/// cycle 0).
pub fn outcome(trajectory: &Trajectory) -> Outcome {
    if let Some(names) = &trajectory.block_names {
        return array_outcome(trajectory, names);
    }
    let last = trajectory.last().expect("a trajectory holds at least its first sample");
    let settling = settling(trajectory);
    let (regime, time_constant_cycles, more_cycles_needed) = match settling {
        Settling::Settled => (regime_of(last), time_constant(trajectory), None),
        Settling::Unsettled { more_cycles } => (Regime::Undecided, None, more_cycles),
    };
    Outcome {
        final_height_difference: Some(last.height_difference),
        final_load_fraction_a: Some(last.load_fraction_a()),
        time_constant_cycles,
        runaway_cycles: runaway_cycles(trajectory),
        cycles: Some(last.cycle),
        more_cycles_needed,
        ..Outcome::new(regime)
    }
}

/// The outcome of an N-block run (or of a pair under another coupling than the paper's):
/// the same settling rule on the height spread (max H - min H, [`super::spread`]), each block's
/// end state, and the unbounded-wear regime, which a pair on the paper's platen cannot reach.
/// - Unbounded wear: not settled by the rule above, yet over the last tenth of the run the split
///   moved by at most [`STATIONARY_LOAD_FRACTION`] and the imbalance shrank by less than
///   [`PERSISTENT_IMBALANCE_RATIO`].
/// - Steady wear: every carrying block wears, the least at least half the most, and the most
///   more than the model resolves of the run's largest wear per cycle (below it a sticking
///   block's creep, not wear). Here a block carries when its FN/FT is above what the model
///   resolves: [`LIFT_OFF_LOAD_FRACTION`] or the trajectory's relative rate resolution, the
///   larger (the rig's loads are good to ~1e-3, its 2e-3 resolution).
/// - Zero wear otherwise (the carrying blocks stick, or the wear is dying out).
/// - The time constant is read off the spread as off |dH| for a pair.
pub fn array_outcome(trajectory: &Trajectory, names: &[String]) -> Outcome {
    let last = trajectory.last().expect("a trajectory holds at least its first sample");
    // What the model resolves: it cannot tell a load or a wear below its resolution from none.
    let resolved = LIFT_OFF_LOAD_FRACTION.max(trajectory.relative_rate_resolution);
    let wear_floor = resolved * largest_wear_per_cycle(trajectory);
    let (regime, time_constant_cycles, more_cycles_needed) = match settling(trajectory) {
        Settling::Settled => (array_regime_of(last, resolved, wear_floor), time_constant(trajectory), None),
        Settling::Unsettled { .. } if has_fixed_split_and_persistent_imbalance(trajectory) => {
            (Regime::UnboundedWear, time_constant(trajectory), None)
        }
        Settling::Unsettled { more_cycles } => (Regime::Undecided, None, more_cycles),
    };
    let largest_wear = largest_wear_per_cycle(trajectory);
    let blocks: Vec<BlockOutcome> = last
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
    Outcome {
        time_constant_cycles,
        cycles: Some(last.cycle),
        more_cycles_needed,
        carrying_blocks: Some(
            last.blocks.iter().filter(|b| b.load_fraction >= LIFT_OFF_LOAD_FRACTION).count(),
        ),
        wearing_blocks: Some(
            last.blocks.iter().filter(|b| b.wear_per_cycle > LIFT_OFF_LOAD_FRACTION * largest_wear).count(),
        ),
        blocks,
        ..Outcome::new(regime)
    }
}

/// A block whose slip is at most this fraction of the stroke sticks: the rig's held-block
/// self-check allows 1e-3 L of creep; the map's sticking blocks slip exactly 0.
pub const STICKING_SLIP_FRACTION: f64 = 1e-3;

fn array_regime_of(last: &Sample, resolved_load_fraction: f64, wear_floor: f64) -> Regime {
    let carrying = last.blocks.iter().filter(|b| b.load_fraction >= resolved_load_fraction);
    let (least, most) = carrying
        .map(|b| b.wear_per_cycle)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), w| (lo.min(w), hi.max(w)));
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

fn largest_wear_per_cycle(trajectory: &Trajectory) -> f64 {
    trajectory.samples().iter().flat_map(|s| &s.blocks).map(|b| b.wear_per_cycle.abs()).fold(0.0, f64::max)
}

enum Settling {
    Settled,
    Unsettled { more_cycles: Option<u64> },
}

fn settling(trajectory: &Trajectory) -> Settling {
    let samples = trajectory.samples();
    let last = &samples[samples.len() - 1];
    let rate_last = last.height_difference_rate();
    if rate_last.abs() <= trajectory.relative_rate_resolution * largest_wear_per_cycle(trajectory) {
        return Settling::Settled;
    }
    let baseline = samples.iter().rev().find(|s| (s.cycle as f64) <= 0.9 * last.cycle as f64);
    let Some(earlier) = baseline else {
        return Settling::Unsettled { more_cycles: None };
    };
    // dH did not move over the last tenth of the run by more than the model's error bound (for
    // the exact map, often not at all: the per-cycle change is below what floating point can add
    // to dH), so nothing more can be resolved.
    let moved = (earlier.height_difference - last.height_difference).abs();
    if moved <= trajectory.height_difference_resolution && earlier.cycle < last.cycle {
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

fn regime_of(last: &Sample) -> Regime {
    let (a, b) = (last.blocks[0].wear_per_cycle, last.blocks[1].wear_per_cycle);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::BlockSample;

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
