use super::tolerance::PairTolerance;
use crate::models::{ModelRun, Regime};
use serde::{Deserialize, Serialize};
use std::fmt;

/// One comparison of a model with the reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// `<model>.<quantity>`, e.g. `closed_form.final_load_fraction_a`.
    pub name: String,
    pub pass: bool,
    /// The reference (map) value.
    pub expected: Quantity,
    /// The checked model's value.
    pub actual: Quantity,
    pub tolerance: ToleranceSpec,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Quantity {
    Regime(Regime),
    Number(f64),
    Missing,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ToleranceSpec {
    Equal,
    Absolute(f64),
    Relative(f64),
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Quantity::Regime(r) => write!(f, "{r}"),
            Quantity::Number(x) => write!(f, "{x:.6}"),
            Quantity::Missing => f.write_str("-"),
        }
    }
}

impl fmt::Display for ToleranceSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ToleranceSpec::Equal => f.write_str("equal"),
            ToleranceSpec::Absolute(t) => write!(f, "±{t:e}"),
            ToleranceSpec::Relative(t) => write!(f, "±{:.3} %", t * 100.0),
        }
    }
}

/// The checks of `run` against `reference`. A quantity the checked model does not provide (a
/// closed form without a time constant) is not checked; one the reference lacks fails.
pub(super) fn against_reference(reference: &ModelRun, run: &ModelRun, t: PairTolerance) -> Vec<Check> {
    let (r, o) = (&reference.outcome, &run.outcome);
    let prefix = run.model.key();
    let mut checks = vec![Check {
        name: format!("{prefix}.regime"),
        pass: r.regime == o.regime && r.regime != Regime::Undecided,
        expected: Quantity::Regime(r.regime),
        actual: Quantity::Regime(o.regime),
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
        let pass = expected.is_some_and(|e| tolerance.holds(e, actual));
        checks.push(Check {
            name: format!("{prefix}.{quantity}"),
            pass,
            expected: expected.map_or(Quantity::Missing, Quantity::Number),
            actual: Quantity::Number(actual),
            tolerance,
        });
    }
    checks
}

impl ToleranceSpec {
    /// Whether `actual` is within this tolerance of `expected`.
    pub fn holds(self, expected: f64, actual: f64) -> bool {
        match self {
            ToleranceSpec::Equal => expected == actual,
            ToleranceSpec::Absolute(t) => (actual - expected).abs() <= t,
            ToleranceSpec::Relative(t) => (actual - expected).abs() <= t * expected.abs(),
        }
    }
}
