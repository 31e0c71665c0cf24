use super::tolerance::PairTolerance;
use crate::analytic::dimensionless::DimensionlessMap;
use crate::outcome::{Check, CheckValue, Outcome, Regime, ToleranceSpec, Unresolved};
use crate::scenario::Params;
use crate::trajectory::{self, ModelRun};

/// The checks of `run` against `reference` (the map). A quantity the reference has is always
/// checked: where the model has none, the check says why ([`Unresolved`]) and passes only for a
/// stated limit of the model; one the reference lacks and the model has fails.
/// `why_loosened(field)`: the scenario's reason if it loosened that tolerance field.
pub(super) type WhyLoosened<'a> = &'a dyn Fn(&str) -> Option<String>;

/// Marks `check` as loosened if its tolerance `field` was.
pub(super) fn marked(mut check: Check, field: &str, why_loosened: WhyLoosened) -> Check {
    if let Some(reason) = why_loosened(field) {
        (check.loosened, check.reason) = (true, Some(reason));
    }
    check
}

pub(super) fn checks(
    reference: &ModelRun,
    run: &ModelRun,
    t: PairTolerance,
    why_loosened: WhyLoosened,
) -> Vec<Check> {
    let (r, o) = (&reference.outcome, &run.outcome);
    let prefix = run.model.name();
    let height_difference = height_difference_tolerance(reference, run, t, t.height_difference);
    let mut checks = vec![regime_check(prefix, r, o)];
    let numeric = [
        (
            "final_load_fraction_a",
            "load_fraction",
            r.final_load_fraction_a,
            o.final_load_fraction_a,
            ToleranceSpec::Absolute(t.load_fraction),
        ),
        (
            "final_height_difference",
            "height_difference",
            r.final_height_difference,
            o.final_height_difference,
            ToleranceSpec::Absolute(height_difference),
        ),
        (
            "time_constant_cycles",
            "time_constant",
            r.time_constant_cycles,
            o.time_constant_cycles,
            ToleranceSpec::Relative(t.time_constant),
        ),
    ];
    for (quantity, field, expected, actual, tolerance) in numeric {
        let values = (expected, actual, tolerance);
        checks.extend(optional_check(run, quantity, field, values, PAIR_NO_TIME_CONSTANT, why_loosened));
    }
    checks
}

/// Why the pair's closed forms have no time constant.
const PAIR_NO_TIME_CONSTANT: &str =
    "no closed form: Eq. 24 gives the time constant only with one block constrained (Sect. 2.4)";

/// `<model>.regime`: equal to the map's, which must have decided.
pub(super) fn regime_check(prefix: &str, reference: &Outcome, outcome: &Outcome) -> Check {
    Check {
        name: format!("{prefix}.regime"),
        pass: reference.regime == outcome.regime && reference.regime != Regime::Undecided,
        expected: CheckValue::Regime(reference.regime),
        actual: CheckValue::Regime(outcome.regime),
        tolerance: ToleranceSpec::Equal,
        at_cycle: None,
        loosened: false,
        reason: None,
        recorded: false,
        unresolved: None,
        reference_unsettled: false,
    }
}

/// `<model>.<quantity>` for a value either side may lack: none when neither has one; where only
/// the model lacks it, unresolved with why ([`unresolved`]; `no_time_constant`: why a closed form
/// has no time constant here). `values`: (expected, actual, tolerance).
pub(super) fn optional_check(
    run: &ModelRun,
    quantity: &str,
    field: &str,
    (expected, actual, tolerance): (Option<f64>, Option<f64>, ToleranceSpec),
    no_time_constant: &str,
    why_loosened: WhyLoosened,
) -> Option<Check> {
    if expected.is_none() && actual.is_none() {
        return None; // neither has one: nothing to compare
    }
    let unresolved = actual.is_none().then(|| unresolved(run, quantity, no_time_constant));
    let check = Check {
        name: format!("{}.{quantity}", run.model.name()),
        pass: match (expected, actual) {
            (Some(e), Some(a)) => tolerance.holds(e, a),
            _ => unresolved.as_ref().is_some_and(|u| u.stated_limit),
        },
        expected: expected.map_or(CheckValue::Missing, CheckValue::Number),
        actual: actual.map_or(CheckValue::Missing, CheckValue::Number),
        tolerance,
        at_cycle: None,
        loosened: false,
        reason: None,
        recorded: false,
        unresolved,
        reference_unsettled: false,
    };
    Some(marked(check, field, why_loosened))
}

/// A dH tolerance judged against the size of the signal (`PairTolerance::height_difference_for`)
/// for a model with a trajectory; the absolute one for a model without. The signal is the map's
/// largest change of its height coordinate (dH for a pair, the spread for N blocks).
pub(super) fn height_difference_tolerance(
    reference: &ModelRun,
    run: &ModelRun,
    t: PairTolerance,
    absolute: f64,
) -> f64 {
    let (Some(map), Some(own)) = (&reference.trajectory, &run.trajectory) else { return absolute };
    let start = map.first().map_or(0.0, |s| s.height_difference);
    let signal = map.samples().iter().map(|s| (s.height_difference - start).abs()).fold(0.0, f64::max);
    t.height_difference_for(absolute, signal, own.height_difference_resolution)
}

/// Why `run` has no value of `quantity` where the map has one. Its stated limits: a closed form
/// that does not exist for the scenario (`no_time_constant` says why), and a change of dH within
/// the model's measured error.
fn unresolved(run: &ModelRun, quantity: &str, no_time_constant: &str) -> Unresolved {
    match (&run.trajectory, quantity) {
        (None, "time_constant_cycles") => Unresolved { reason: no_time_constant.into(), stated_limit: true },
        (Some(t), "time_constant_cycles") => {
            let change = trajectory::height_difference_change(t).unwrap_or(0.0);
            let resolved = trajectory::resolved_change(t);
            if change <= resolved {
                Unresolved {
                    reason: format!(
                        "dH changed by {change:.3e}, within {}x the model's dH error bound {:.3e} \
                         over the run",
                        trajectory::RESOLVED_CHANGE_FACTOR,
                        t.height_difference_resolution
                    ),
                    stated_limit: true,
                }
            } else {
                Unresolved {
                    reason: format!(
                        "dH changed by {change:.3e}, above its resolution {resolved:.3e}, yet no \
                         63.2 % crossing was found"
                    ),
                    stated_limit: false,
                }
            }
        }
        _ => Unresolved { reason: format!("the model reports no {quantity}"), stated_limit: false },
    }
}

/// The checks along a model's trajectory against the map's at the same cycles:
/// - `<model>.trajectory_height_difference`: the worst |dH(n) - dH_map(n)| over every sample of
///   the model (the map is iterated once more, exactly, to the model's sample cycles);
/// - `<model>.first_stroke_wear_a` and `_b`: each block's wear per cycle in the first stroke
///   (relative; absolute, scaled by the larger block's, where the map's is zero);
/// - `<model>.runaway_cycles`: when both have one (one without the other fails).
pub(super) fn trajectory_checks(
    params: &Params,
    reference: &ModelRun,
    run: &ModelRun,
    t: PairTolerance,
    why_loosened: WhyLoosened,
) -> Vec<Check> {
    let (Some(trajectory), Some(reference_trajectory)) = (&run.trajectory, &reference.trajectory) else {
        return Vec::new();
    };
    let prefix = run.model.name();
    let samples = trajectory.samples();
    let map = DimensionlessMap::new(params);
    let mut state = map.start();
    let mut worst: Option<(f64, u64, f64, f64)> = None;
    for s in samples {
        map.run_to(&mut state, s.cycle);
        let deviation = (s.height_difference - state.height_difference()).abs();
        if worst.is_none_or(|(w, ..)| deviation > w) {
            worst = Some((deviation, s.cycle, state.height_difference(), s.height_difference));
        }
    }
    let mut checks = Vec::new();
    if let Some((_, cycle, expected, actual)) = worst {
        let tolerance = ToleranceSpec::Absolute(height_difference_tolerance(
            reference,
            run,
            t,
            t.trajectory_height_difference,
        ));
        let check = Check {
            at_cycle: Some(cycle),
            ..Check::number(format!("{prefix}.trajectory_height_difference"), expected, actual, tolerance)
        };
        checks.push(marked(check, "trajectory_height_difference", why_loosened));
    }
    if let (Some(first), Some(map_first)) = (samples.first(), reference_trajectory.first()) {
        // A block the map does not wear (constrained, or lifted off) has no scale of its own:
        // its wear is measured against the larger of the two blocks' first-stroke wear.
        let larger_wear = map_first.blocks[0].wear_per_cycle.max(map_first.blocks[1].wear_per_cycle);
        for (i, side) in ["a", "b"].into_iter().enumerate() {
            let expected = map_first.blocks[i].wear_per_cycle;
            let tolerance = if expected == 0.0 {
                ToleranceSpec::Absolute(t.first_stroke_wear * larger_wear)
            } else {
                ToleranceSpec::Relative(t.first_stroke_wear)
            };
            let check = Check::number(
                format!("{prefix}.first_stroke_wear_{side}"),
                expected,
                first.blocks[i].wear_per_cycle,
                tolerance,
            );
            checks.push(marked(check, "first_stroke_wear", why_loosened));
        }
    }
    let (expected, actual) = (reference.outcome.runaway_cycles, run.outcome.runaway_cycles);
    if expected.is_some() || actual.is_some() {
        let tolerance = ToleranceSpec::Relative(t.runaway_cycles);
        checks.push(marked(
            Check {
                name: format!("{prefix}.runaway_cycles"),
                pass: matches!((expected, actual), (Some(e), Some(a)) if tolerance.holds(e as f64, a as f64)),
                expected: expected.map_or(CheckValue::Missing, |c| CheckValue::Number(c as f64)),
                actual: actual.map_or(CheckValue::Missing, |c| CheckValue::Number(c as f64)),
                tolerance,
                at_cycle: None,
                loosened: false,
                reason: None,
                recorded: false,
                unresolved: None,
                reference_unsettled: false,
            },
            "runaway_cycles",
            why_loosened,
        ));
    }
    checks
}
