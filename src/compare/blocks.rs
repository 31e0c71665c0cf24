//! The checks of an N-block run against the map (issue 14), with the pair's tolerances and their
//! reasons (`tolerance`): the regime; the carrying set's size (equal, or for a closed form at
//! most its sticking bound); per block the final load fraction, the final height and the wear of
//! the first stroke, and the worst deviation of its load fraction along the whole trajectory; the
//! time constant of the height spread.

use super::against_map::{height_difference_tolerance, marked, optional_check, regime_check, WhyLoosened};
use super::tolerance::PairTolerance;
use crate::analytic::array::BlockArray;
use crate::outcome::{Check, ToleranceSpec};
use crate::scenario::Scenario;
use crate::trajectory::ModelRun;

pub(super) fn checks(
    scenario: &Scenario,
    reference: &ModelRun,
    run: &ModelRun,
    t: PairTolerance,
    why_loosened: WhyLoosened,
) -> Vec<Check> {
    let (r, o) = (&reference.outcome, &run.outcome);
    let prefix = run.model.name();
    let mut checks = vec![regime_check(prefix, r, o)];
    // The carrying set is compared at what the checked model resolves, the load-fraction
    // tolerance: a block below it cannot be told from one lifted off (both outcomes still report
    // their count at 1e-6 FT).
    let carrying = |blocks: &[crate::outcome::BlockOutcome]| {
        blocks.iter().filter(|b| b.final_load_fraction.is_some_and(|f| f > t.load_fraction)).count() as f64
    };
    if !o.blocks.is_empty() && !r.blocks.is_empty() {
        checks.push(Check::number(
            format!("{prefix}.carrying_blocks"),
            carrying(&r.blocks),
            carrying(&o.blocks),
            ToleranceSpec::Equal,
        ));
    } else if let (false, Some(bound)) = (r.blocks.is_empty(), o.carrying_bound) {
        checks.push(Check::number(
            format!("{prefix}.carrying_bound"),
            carrying(&r.blocks),
            bound as f64,
            ToleranceSpec::UpperBound,
        ));
    }
    let height = height_difference_tolerance(reference, run, t, t.height_difference);
    for (i, (expected, actual)) in r.blocks.iter().zip(&o.blocks).enumerate() {
        let name = &expected.name;
        let numeric = [
            (
                "final_load_fraction",
                "load_fraction",
                expected.final_load_fraction,
                actual.final_load_fraction,
                ToleranceSpec::Absolute(t.load_fraction),
            ),
            (
                "final_height",
                "height_difference",
                expected.final_height,
                actual.final_height,
                ToleranceSpec::Absolute(height),
            ),
        ];
        for (quantity, field, e, a, tolerance) in numeric {
            let (Some(e), Some(a)) = (e, a) else { continue };
            checks.push(marked(
                Check::number(format!("{prefix}.{name}.{quantity}"), e, a, tolerance),
                field,
                why_loosened,
            ));
        }
        if let (Some(map), Some(own)) = (&reference.trajectory, &run.trajectory) {
            if let (Some(e), Some(a)) = (map.first(), own.first()) {
                let larger = e.blocks.iter().map(|b| b.wear_per_cycle).fold(0.0, f64::max);
                let expected = e.blocks[i].wear_per_cycle;
                let tolerance = if expected == 0.0 {
                    ToleranceSpec::Absolute(t.first_stroke_wear * larger)
                } else {
                    ToleranceSpec::Relative(t.first_stroke_wear)
                };
                let check = Check::number(
                    format!("{prefix}.{name}.first_stroke_wear"),
                    expected,
                    a.blocks[i].wear_per_cycle,
                    tolerance,
                );
                checks.push(marked(check, "first_stroke_wear", why_loosened));
            }
        }
    }
    if let Some(own) = &run.trajectory {
        checks.extend(load_fraction_trajectories(scenario, &r.blocks, own, prefix, t, why_loosened));
    }
    let values = (r.time_constant_cycles, o.time_constant_cycles, ToleranceSpec::Relative(t.time_constant));
    checks.extend(optional_check(
        run,
        "time_constant_cycles",
        "time_constant",
        values,
        NO_TIME_CONSTANT,
        why_loosened,
    ));
    let values =
        (r.spread_growth_per_cycle, o.spread_growth_per_cycle, ToleranceSpec::Relative(t.time_constant));
    checks.extend(optional_check(
        run,
        "spread_growth_per_cycle",
        "time_constant",
        values,
        NO_TIME_CONSTANT,
        why_loosened,
    ));
    checks
}

/// Why the N-block closed forms have no time constant.
const NO_TIME_CONSTANT: &str =
    "no closed form: the time constant of N blocks is not derived (docs/couplings.md)";

/// `<model>.<block>.trajectory_load_fraction`: the worst |FN_i/FT - map's| over the model's
/// samples, the map iterated once more, exactly, to the model's sample cycles. The tolerance is
/// the final load fraction's: the same quantity, held along the way.
fn load_fraction_trajectories(
    scenario: &Scenario,
    blocks: &[crate::outcome::BlockOutcome],
    own: &crate::trajectory::Trajectory,
    prefix: &str,
    t: PairTolerance,
    why_loosened: WhyLoosened,
) -> Vec<Check> {
    let array = BlockArray::from_scenario(scenario);
    let mut state = array.start();
    let mut worst: Vec<Option<(f64, u64, f64, f64)>> = vec![None; array.len()];
    for s in own.samples() {
        array.run_to(&mut state, s.cycle);
        let loads = crate::analytic::array::load::split(&array, &state.worn_mm).load_n;
        for (i, b) in s.blocks.iter().enumerate() {
            let expected = loads[i] / array.total_load_n;
            let deviation = (b.load_fraction - expected).abs();
            if worst[i].is_none_or(|(w, ..)| deviation > w) {
                worst[i] = Some((deviation, s.cycle, expected, b.load_fraction));
            }
        }
    }
    worst
        .into_iter()
        .zip(blocks)
        .filter_map(|(w, block)| {
            let (_, cycle, expected, actual) = w?;
            let check = Check {
                at_cycle: Some(cycle),
                ..Check::number(
                    format!("{prefix}.{}.trajectory_load_fraction", block.name),
                    expected,
                    actual,
                    ToleranceSpec::Absolute(t.load_fraction),
                )
            };
            Some(marked(check, "load_fraction", why_loosened))
        })
        .collect()
}
