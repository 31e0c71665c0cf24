use super::Regime;
use serde::{Deserialize, Serialize};
use std::fmt;

/// One comparison of a checked value with its reference (the map, or a formula for self-checks).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// `<model>.<quantity>`, e.g. `closed-form.final_load_fraction_a`.
    pub name: String,
    pub pass: bool,
    /// The reference value.
    pub expected: CheckValue,
    /// The checked model's value.
    pub actual: CheckValue,
    pub tolerance: ToleranceSpec,
    /// For a check along a trajectory: the cycle of its worst value (the one shown).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_cycle: Option<u64>,
    /// The scenario loosened this check's tolerance beyond its default.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub loosened: bool,
    /// The scenario's reason for loosening it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Taken from a recording as the engine measured it, not re-derived (`janus replay`: the
    /// engine self-checks, which only the engine can measure again).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub recorded: bool,
    /// The reference has a value and the checked model none: why. Such a check passes only when
    /// the reason is a stated limit of the model (a measured resolution, a closed form that does
    /// not exist), never by silence.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unresolved: Option<Unresolved>,
    /// The reference (the map) had not settled when the run ended: the check compares against an
    /// unfinished run, so a failure says nothing yet (shown as `unsettled`, not `FAIL`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub reference_unsettled: bool,
}

/// Why a checked model has no value where the reference has one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unresolved {
    pub reason: String,
    /// The reason is a stated, measured limit of the model (the check then passes).
    pub stated_limit: bool,
}

/// A value a check compares.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CheckValue {
    Regime(Regime),
    Number(f64),
    Missing,
}

/// How close `actual` must come to `expected`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ToleranceSpec {
    Equal,
    Absolute(f64),
    /// Relative to `expected`.
    Relative(f64),
    /// `actual` is a bound the reference must not exceed (a closed form's most blocks that can
    /// stick together against the map's carrying blocks): passes when expected <= actual.
    UpperBound,
}

impl ToleranceSpec {
    /// Whether `actual` is within this tolerance of `expected`.
    pub fn holds(self, expected: f64, actual: f64) -> bool {
        match self {
            ToleranceSpec::Equal => expected == actual,
            ToleranceSpec::Absolute(t) => (actual - expected).abs() <= t,
            ToleranceSpec::Relative(t) => (actual - expected).abs() <= t * expected.abs(),
            ToleranceSpec::UpperBound => expected <= actual,
        }
    }
}

impl Check {
    /// How much of its tolerance the check used: |actual - expected| over what the tolerance
    /// allows (above 1: failed). For `Equal` and `UpperBound`, 0 if it holds and infinity otherwise; `None` when a
    /// value is not a number.
    pub fn tolerance_used(&self) -> Option<f64> {
        if matches!(self.tolerance, ToleranceSpec::Equal | ToleranceSpec::UpperBound) {
            return Some(if self.pass { 0.0 } else { f64::INFINITY });
        }
        let (CheckValue::Number(expected), CheckValue::Number(actual)) = (self.expected, self.actual) else {
            return None;
        };
        let allowed = match self.tolerance {
            ToleranceSpec::Absolute(t) => t,
            ToleranceSpec::Relative(t) => t * expected.abs(),
            ToleranceSpec::Equal | ToleranceSpec::UpperBound => unreachable!("handled above"),
        };
        Some((actual - expected).abs() / allowed)
    }

    /// A numeric check: passes when `actual` is within `tolerance` of `expected`.
    pub fn number(name: String, expected: f64, actual: f64, tolerance: ToleranceSpec) -> Check {
        Check {
            name,
            pass: tolerance.holds(expected, actual),
            expected: CheckValue::Number(expected),
            actual: CheckValue::Number(actual),
            tolerance,
            at_cycle: None,
            loosened: false,
            reason: None,
            recorded: false,
            unresolved: None,
            reference_unsettled: false,
        }
    }
}

impl fmt::Display for CheckValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckValue::Regime(r) => write!(f, "{r}"),
            // Small values in scientific notation, so their digits show.
            CheckValue::Number(x) if *x != 0.0 && x.abs() < 1e-3 => write!(f, "{x:.6e}"),
            CheckValue::Number(x) => write!(f, "{x:.6}"),
            CheckValue::Missing => f.write_str("-"),
        }
    }
}

impl fmt::Display for ToleranceSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ToleranceSpec::Equal => f.write_str("equal"),
            ToleranceSpec::UpperBound => f.write_str("bound"),
            ToleranceSpec::Absolute(t) => write!(f, "±{}", three_significant_digits(*t)),
            ToleranceSpec::Relative(t) => write!(f, "±{:.3} %", t * 100.0),
        }
    }
}

/// `t` in scientific notation with at most three significant digits and no trailing zeros
/// (1e-3, 1.25e-7): a tolerance derived from other numbers stays readable.
fn three_significant_digits(t: f64) -> String {
    let text = format!("{t:.2e}");
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let mantissa =
        if mantissa.contains('.') { mantissa.trim_end_matches('0').trim_end_matches('.') } else { mantissa };
    format!("{mantissa}e{exponent}")
}

#[cfg(test)]
mod tests {
    use super::ToleranceSpec;

    #[test]
    fn absolute_tolerances_print_at_most_three_significant_digits() {
        let shown = |t: f64| ToleranceSpec::Absolute(t).to_string();
        assert_eq!(shown(1e-3), "±1e-3");
        assert_eq!(shown(5e-3 * 2.5e-5), "±1.25e-7");
        assert_eq!(shown(0.05), "±5e-2");
        assert_eq!(shown(2.0 / 3.0), "±6.67e-1");
    }
}
