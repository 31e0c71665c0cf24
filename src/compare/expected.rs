//! Expected failures: where an engine release disagrees with the map on a shipped scenario for a
//! reason that is a named, documented finding (docs/engine-findings.md), as data in one file,
//! `expected_failures.ron` beside this one, keyed by engine, engine version and scenario. The
//! gate then shows the disagreement as `expected failure` with its finding instead of failing;
//! when the engine agrees again (a fix upstream), the entry fails the gate until it is removed;
//! and an entry measured on another release of the engine does not apply, with a note saying so.

use crate::outcome::{Check, ModelId};
use serde::Deserialize;
use std::sync::LazyLock;

/// One engine release's known disagreement on one scenario.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExpectedFailure {
    /// The engine's model id as printed (`mujoco`); an engine not built in is passed over.
    pub engine: String,
    /// The release it was measured on, as reports print it (`EngineRig::engine_version`).
    pub engine_version: String,
    /// The scenario's name.
    pub scenario: String,
    /// The finding it comes from: a section of docs/engine-findings.md.
    pub finding: String,
    /// The check that failed worst when it was measured, and by how much (a fraction of its
    /// tolerance): shown with the finding, so that a reader sees how far off the engine is.
    pub worst_check: String,
    pub worst_fraction_of_tolerance: f64,
}

/// The shipped expected failures (`expected_failures.ron`, compiled in; a test parses it).
pub static EXPECTED_FAILURES: LazyLock<Vec<ExpectedFailure>> = LazyLock::new(|| {
    parse(include_str!("expected_failures.ron"))
        .unwrap_or_else(|e| panic!("src/compare/expected_failures.ron: {e}"))
});

/// A list of [`ExpectedFailure`]s in RON.
pub fn parse(text: &str) -> Result<Vec<ExpectedFailure>, ron::error::SpannedError> {
    ron::from_str(text)
}

/// An engine run on the scenario: its model and the release it ran (`None` for a model without
/// an engine).
pub type EngineRun<'a> = (ModelId, Option<&'a str>);

/// How the expected failures of `expected` bear on one scenario's checks.
#[derive(Debug, Clone, PartialEq)]
pub enum Expectation {
    /// Nothing is expected to fail here.
    None,
    /// Every failing check is of an engine expected to fail here: the findings, one note each.
    Met(Vec<String>),
    /// An engine expected to fail here passes every check: remove its entry (one note each).
    Outdated(Vec<String>),
    /// An engine fails where an entry of another release of it expects a failure: the entry does
    /// not apply (one note each, to measure the release run).
    OtherRelease(Vec<String>),
    /// An engine expected to fail here fails, but not on the check its entry names: a failure
    /// the finding does not explain (one note each).
    OtherCheck(Vec<String>),
}

/// Reads `checks` (of the scenario named `scenario`, by the models in `runs`) against `expected`.
/// An entry applies to a run of its engine at its engine version; one of another version is named
/// in a note when the engine fails, and changes nothing.
pub fn expectation(
    expected: &[ExpectedFailure],
    scenario: &str,
    runs: &[EngineRun],
    checks: &[Check],
) -> Expectation {
    let of = |engine: ModelId, c: &Check| c.name.starts_with(&format!("{}.", engine.name()));
    let mut here: Vec<(ModelId, &ExpectedFailure)> = Vec::new();
    let mut other_release = Vec::new();
    for e in expected.iter().filter(|e| e.scenario == scenario) {
        let Some(&(engine, version)) = runs.iter().find(|(id, _)| id.name() == e.engine) else { continue };
        if version == Some(e.engine_version.as_str()) {
            here.push((engine, e));
        } else if checks.iter().any(|c| of(engine, c) && !c.pass) {
            other_release.push(format!(
                "{} was expected to fail on {scenario} at {} ({}), but ran {}: measure this release \
                 and update its entry in src/compare/expected_failures.ron",
                e.engine,
                e.engine_version,
                e.finding,
                version.unwrap_or("no known version")
            ));
        }
    }
    if here.is_empty() {
        return if other_release.is_empty() {
            Expectation::None
        } else {
            Expectation::OtherRelease(other_release)
        };
    }
    let outdated: Vec<String> = here
        .iter()
        .filter(|(engine, _)| checks.iter().filter(|c| of(*engine, c)).all(|c| c.pass))
        .map(|(_, e)| {
            format!(
                "{} {} was expected to fail on {scenario} ({}) and now agrees: remove its entry from \
                 src/compare/expected_failures.ron and its finding's note",
                e.engine, e.engine_version, e.finding
            )
        })
        .collect();
    if !outdated.is_empty() {
        return Expectation::Outdated(outdated);
    }
    let other_check: Vec<String> = here
        .iter()
        .filter(|(_, e)| !checks.iter().any(|c| c.name == e.worst_check && !c.pass))
        .map(|(engine, e)| {
            let failing: Vec<&str> =
                checks.iter().filter(|c| of(*engine, c) && !c.pass).map(|c| c.name.as_str()).collect();
            format!(
                "{} was expected to fail on {scenario} on {} ({}), but fails on {} and passes that \
                 check: a failure its finding does not explain; trace it, then update its entry in \
                 src/compare/expected_failures.ron",
                e.engine,
                e.worst_check,
                e.finding,
                failing.join(", ")
            )
        })
        .collect();
    if !other_check.is_empty() {
        return Expectation::OtherCheck(other_check);
    }
    let failing_elsewhere = checks.iter().any(|c| !c.pass && !here.iter().any(|(engine, _)| of(*engine, c)));
    if failing_elsewhere {
        return Expectation::None;
    }
    Expectation::Met(
        here.iter()
            .map(|(_, e)| {
                format!(
                    "expected failure of {} on {scenario}: {} (measured on {}: {} at {:.3} of its tolerance)",
                    e.engine, e.finding, e.engine_version, e.worst_check, e.worst_fraction_of_tolerance
                )
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outcome::ToleranceSpec;

    fn check(name: &str, pass: bool) -> Check {
        Check::number(name.into(), 1.0, if pass { 1.0 } else { 2.0 }, ToleranceSpec::Relative(1e-3))
    }

    fn expected() -> Vec<ExpectedFailure> {
        parse(
            r#"[ExpectedFailure(engine: "rapier-f32", engine_version: "rapier3d 9.9.9", scenario: "s",
                finding: "finding 9", worst_check: "rapier-f32.regime", worst_fraction_of_tolerance: 2.0)]"#,
        )
        .unwrap()
    }

    #[test]
    fn the_shipped_file_parses_and_names_documented_findings() {
        assert!(EXPECTED_FAILURES.iter().all(|e| e.worst_fraction_of_tolerance > 1.0));
        let findings = include_str!("../../docs/engine-findings.md");
        for e in EXPECTED_FAILURES.iter() {
            // "MuJoCo 5 (...) and MuJoCo 3 (...)": each name before a parenthesis is a section.
            for name in e.finding.split(") and ").map(|part| part.split(" (").next().unwrap().trim()) {
                assert!(findings.contains(&format!("## {name}. ")), "{}: no section {name:?}", e.scenario);
            }
        }
    }

    #[test]
    fn an_expected_engines_failure_is_met_and_its_pass_is_outdated() {
        let expected = expected();
        let runs = [
            (ModelId::Map, None),
            (ModelId::Rapier, Some("rapier3d-f64 9.9.9")),
            (ModelId::RapierF32, Some("rapier3d 9.9.9")),
        ];
        let failing = [check("rapier.regime", true), check("rapier-f32.regime", false)];
        assert!(
            matches!(expectation(&expected, "s", &runs, &failing), Expectation::Met(n) if n[0].contains("finding 9") && n[0].contains("at 2.000 of its tolerance"))
        );
        // The engine failing another check than the entry's: not explained by it.
        let elsewhere = [check("rapier-f32.regime", true), check("rapier-f32.jump_error", false)];
        assert!(
            matches!(expectation(&expected, "s", &runs, &elsewhere), Expectation::OtherCheck(n) if n[0].contains("fails on rapier-f32.jump_error"))
        );
        // Another model failing too: not explained by the entry.
        let more = [check("rapier.regime", false), check("rapier-f32.regime", false)];
        assert_eq!(expectation(&expected, "s", &runs, &more), Expectation::None);
        // The expected engine agrees now: the entry must go.
        let fixed = [check("rapier.regime", true), check("rapier-f32.regime", true)];
        assert!(matches!(expectation(&expected, "s", &runs, &fixed), Expectation::Outdated(_)));
        // Other scenarios, or the engine not run: nothing expected.
        assert_eq!(expectation(&expected, "other", &runs, &failing), Expectation::None);
        assert_eq!(expectation(&expected, "s", &runs[..2], &failing), Expectation::None);
        // Another release of the engine: the entry does not apply, and a note says to measure it.
        let newer = [runs[0], runs[1], (ModelId::RapierF32, Some("rapier3d 10.0.0"))];
        assert!(
            matches!(expectation(&expected, "s", &newer, &failing), Expectation::OtherRelease(n) if n[0].contains("ran rapier3d 10.0.0"))
        );
        assert_eq!(expectation(&expected, "s", &newer, &fixed), Expectation::None);
    }
}
