use super::tolerance::PairTolerance;
use crate::outcome::{Check, CheckValue, Regime, ToleranceSpec};
use crate::trajectory::ModelRun;

/// The checks of `run` against `reference` (the map). A quantity the checked model does not
/// provide (a closed form without a time constant) is not checked; one the reference lacks fails.
pub(super) fn checks(reference: &ModelRun, run: &ModelRun, t: PairTolerance) -> Vec<Check> {
    let (r, o) = (&reference.outcome, &run.outcome);
    let prefix = run.model.name();
    let mut checks = vec![Check {
        name: format!("{prefix}.regime"),
        pass: r.regime == o.regime && r.regime != Regime::Undecided,
        expected: CheckValue::Regime(r.regime),
        actual: CheckValue::Regime(o.regime),
        tolerance: ToleranceSpec::Equal,
    }];
    let numeric = [
        (
            "final_load_fraction_a",
            r.final_load_fraction_a,
            o.final_load_fraction_a,
            ToleranceSpec::Absolute(t.load_fraction),
        ),
        (
            "final_height_difference",
            r.final_height_difference,
            o.final_height_difference,
            ToleranceSpec::Absolute(t.height_difference),
        ),
        (
            "time_constant_cycles",
            r.time_constant_cycles,
            o.time_constant_cycles,
            ToleranceSpec::Relative(t.time_constant),
        ),
    ];
    for (quantity, expected, actual, tolerance) in numeric {
        let Some(actual) = actual else { continue };
        checks.push(Check {
            name: format!("{prefix}.{quantity}"),
            pass: expected.is_some_and(|e| tolerance.holds(e, actual)),
            expected: expected.map_or(CheckValue::Missing, CheckValue::Number),
            actual: CheckValue::Number(actual),
            tolerance,
        });
    }
    checks
}
