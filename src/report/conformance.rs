//! `janus conformance --report FILE.json`: the routine per engine and every scenario on each
//! engine, as one JSON document. The same document read back is a baseline
//! (`conformance --html DIR --baseline OLD.json`): what an earlier run, a release's say, gave.

use crate::compare::Verdict;
use crate::outcome::Check;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConformanceReport {
    pub engines: Vec<EngineReport>,
    pub scenarios: Vec<ScenarioRun>,
}

/// One engine's conformance routine (`rig::conformance`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EngineReport {
    pub engine: String,
    /// The engine release the routine ran on (`EngineRig::engine_version`).
    pub engine_version: String,
    /// Whole-routine wall time [s], not in the checks.
    pub seconds: f64,
    /// Why the engine's rig failed before the routine ended (no cases then).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    pub cases: Vec<CaseReport>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseReport {
    pub case: String,
    pub passed: bool,
    #[serde(deserialize_with = "fraction")]
    pub worst_fraction_of_tolerance: f64,
    pub checks: Vec<Check>,
    /// Why the engine could not run the case (its adapter lacks a capability the case needs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unsupported: Option<String>,
}

impl CaseReport {
    /// `pass`, `FAIL` or `unsupported`, as the tables print it.
    pub fn status(&self) -> &'static str {
        match (&self.unsupported, self.passed) {
            (Some(_), _) => "unsupported",
            (None, true) => "pass",
            (None, false) => "FAIL",
        }
    }
}

/// One scenario on one engine, checked against the map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioRun {
    pub scenario: String,
    pub file: String,
    pub engine: String,
    pub verdict: Verdict,
    /// The largest fraction of its tolerance any of the engine's checks used (above 1: failed;
    /// `null` in JSON when infinite: a check without a scale failed, a regime that differs).
    #[serde(deserialize_with = "fraction")]
    pub worst_fraction_of_tolerance: f64,
    /// The check that used it (the name an expected failure's entry gives), if any has a tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worst_check: Option<String>,
    /// For an expected failure: the finding its entry names (src/compare/expected_failures.ron).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub finding: Option<String>,
    /// The engine's strokes simulated per second of its run (not in the checks).
    pub strokes_per_second: Option<f64>,
}

impl ScenarioRun {
    /// The verdict as the JSON report spells it (`agree`, `expected_failure`, ...).
    pub fn verdict_name(&self) -> String {
        verdict_name(self.verdict)
    }
}

/// A verdict as the JSON report spells it (`agree`, `expected_failure`, ...).
pub fn verdict_name(verdict: Verdict) -> String {
    serde_json::to_value(verdict).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
}

/// A worst fraction of tolerance as JSON holds it: a number, or `null` for an infinite one
/// (serde_json writes a non-finite number as `null`).
fn fraction<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(deserializer)?.unwrap_or(f64::INFINITY))
}

/// Reads a report `janus conformance --report` wrote. The error says which file, where in it and
/// why, and what to give instead.
pub fn read(path: &Path) -> Result<ConformanceReport, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| {
        format!(
            "{}:{}:{}: not a conformance report: {e} (give a file `janus conformance --report FILE.json` wrote)",
            path.display(),
            e.line(),
            e.column()
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_infinite_worst_fraction_is_written_as_null_and_read_back_as_infinite() {
        let run = ScenarioRun {
            scenario: "table1".into(),
            file: "scenarios/table1.ron".into(),
            engine: "drake-lagged".into(),
            verdict: Verdict::ExpectedFailure,
            worst_fraction_of_tolerance: f64::INFINITY,
            worst_check: Some("drake-lagged.regime".into()),
            finding: Some("Drake 1".into()),
            strokes_per_second: Some(1.0),
        };
        let report = ConformanceReport { engines: Vec::new(), scenarios: vec![run] };
        let json = serde_json::to_string(&report).unwrap();
        assert!(json.contains(r#""worst_fraction_of_tolerance":null"#), "{json}");
        assert_eq!(serde_json::from_str::<ConformanceReport>(&json).unwrap(), report);
    }
}
