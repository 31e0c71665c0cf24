use super::tolerance::PairTolerance;
use crate::analytic::dimensionless::DimensionlessMap;
use crate::outcome::{Check, CheckValue, Regime, ToleranceSpec};
use crate::scenario::Params;
use crate::trajectory::ModelRun;

/// The checks of `run` against `reference` (the map). A quantity the checked model does not
/// provide (a closed form without a time constant) is not checked; one the reference lacks fails.
/// `why_loosened(field)`: the scenario's reason if it loosened that tolerance field.
pub(super) type WhyLoosened<'a> = &'a dyn Fn(&str) -> Option<String>;

/// Marks `check` as loosened if its tolerance `field` was.
fn marked(mut check: Check, field: &str, why_loosened: WhyLoosened) -> Check {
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
    let mut checks = vec![Check {
        name: format!("{prefix}.regime"),
        pass: r.regime == o.regime && r.regime != Regime::Undecided,
        expected: CheckValue::Regime(r.regime),
        actual: CheckValue::Regime(o.regime),
        tolerance: ToleranceSpec::Equal,
        at_cycle: None,
        loosened: false,
        reason: None,
        recorded: false,
    }];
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
            ToleranceSpec::Absolute(t.height_difference),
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
        let Some(actual) = actual else { continue };
        checks.push(marked(
            Check {
                name: format!("{prefix}.{quantity}"),
                pass: expected.is_some_and(|e| tolerance.holds(e, actual)),
                expected: expected.map_or(CheckValue::Missing, CheckValue::Number),
                actual: CheckValue::Number(actual),
                tolerance,
                at_cycle: None,
                loosened: false,
                reason: None,
                recorded: false,
            },
            field,
            why_loosened,
        ));
    }
    checks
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
        let tolerance = ToleranceSpec::Absolute(t.trajectory_height_difference);
        let check = Check {
            at_cycle: Some(cycle),
            ..Check::number(format!("{prefix}.trajectory_height_difference"), expected, actual, tolerance)
        };
        checks.push(marked(check, "trajectory_height_difference", why_loosened));
    }
    if let (Some(first), Some(map_first)) = (samples.first(), reference_trajectory.first()) {
        // A block the map does not wear (constrained, or lifted off) has no scale of its own:
        // its wear is measured against the larger of the two blocks' first-stroke wear.
        let larger_wear = map_first.wear_per_cycle[0].max(map_first.wear_per_cycle[1]);
        for (i, side) in ["a", "b"].into_iter().enumerate() {
            let expected = map_first.wear_per_cycle[i];
            let tolerance = if expected == 0.0 {
                ToleranceSpec::Absolute(t.first_stroke_wear * larger_wear)
            } else {
                ToleranceSpec::Relative(t.first_stroke_wear)
            };
            let check = Check::number(
                format!("{prefix}.first_stroke_wear_{side}"),
                expected,
                first.wear_per_cycle[i],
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
            },
            "runaway_cycles",
            why_loosened,
        ));
    }
    checks
}
