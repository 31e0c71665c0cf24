//! Expected failures: where an engine disagrees with the map on a shipped scenario for a reason
//! that is a named, documented finding (docs/engine-findings.md), in one place. The gate then
//! shows the disagreement as `expected failure` with its finding instead of failing; and when
//! the engine agrees again (a fix upstream), the entry fails the gate until it is removed, so the
//! change is seen. No engine built in has one today: rapier and avian agree on every shipped
//! scenario.

use crate::outcome::{Check, ModelId};

/// One engine's known disagreement on one scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExpectedFailure {
    pub engine: ModelId,
    /// The scenario's name.
    pub scenario: &'static str,
    /// The finding it comes from: a section of docs/engine-findings.md.
    pub finding: &'static str,
}

/// Every expected failure. An entry here needs its finding written up and a test that passes
/// while the defect is present.
pub const EXPECTED_FAILURES: &[ExpectedFailure] = &[];

/// How the expected failures of `expected` bear on one scenario's checks.
#[derive(Debug, Clone, PartialEq)]
pub enum Expectation {
    /// Nothing is expected to fail here.
    None,
    /// Every failing check is of an engine expected to fail here: the findings, one note each.
    Met(Vec<String>),
    /// An engine expected to fail here passes every check: remove its entry (one note each).
    Outdated(Vec<String>),
}

/// Reads `checks` (of the scenario named `scenario`, by the engines in `engines_run`) against
/// `expected`.
pub fn expectation(
    expected: &[ExpectedFailure],
    scenario: &str,
    engines_run: &[ModelId],
    checks: &[Check],
) -> Expectation {
    let here: Vec<&ExpectedFailure> =
        expected.iter().filter(|e| e.scenario == scenario && engines_run.contains(&e.engine)).collect();
    if here.is_empty() {
        return Expectation::None;
    }
    let of = |engine: ModelId, c: &Check| c.name.starts_with(&format!("{}.", engine.name()));
    let outdated: Vec<String> = here
        .iter()
        .filter(|e| checks.iter().filter(|c| of(e.engine, c)).all(|c| c.pass))
        .map(|e| {
            format!(
                "{} was expected to fail on {scenario} ({}) and now agrees: remove its entry from \
                 compare::expected::EXPECTED_FAILURES and its finding's note",
                e.engine, e.finding
            )
        })
        .collect();
    if !outdated.is_empty() {
        return Expectation::Outdated(outdated);
    }
    let failing_elsewhere = checks.iter().any(|c| !c.pass && !here.iter().any(|e| of(e.engine, c)));
    if failing_elsewhere {
        return Expectation::None;
    }
    Expectation::Met(
        here.iter()
            .map(|e| format!("expected failure of {} on {scenario}: {}", e.engine, e.finding))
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

    const EXPECTED: &[ExpectedFailure] =
        &[ExpectedFailure { engine: ModelId::RapierF32, scenario: "s", finding: "finding 9" }];

    #[test]
    fn an_expected_engines_failure_is_met_and_its_pass_is_outdated() {
        let engines = [ModelId::Map, ModelId::Rapier, ModelId::RapierF32];
        let failing = [check("rapier.regime", true), check("rapier-f32.regime", false)];
        assert!(
            matches!(expectation(EXPECTED, "s", &engines, &failing), Expectation::Met(n) if n[0].contains("finding 9"))
        );
        // Another model failing too: not explained by the entry.
        let more = [check("rapier.regime", false), check("rapier-f32.regime", false)];
        assert_eq!(expectation(EXPECTED, "s", &engines, &more), Expectation::None);
        // The expected engine agrees now: the entry must go.
        let fixed = [check("rapier.regime", true), check("rapier-f32.regime", true)];
        assert!(matches!(expectation(EXPECTED, "s", &engines, &fixed), Expectation::Outdated(_)));
        // Other scenarios, or the engine not run: nothing expected.
        assert_eq!(expectation(EXPECTED, "other", &engines, &failing), Expectation::None);
        assert_eq!(expectation(EXPECTED, "s", &engines[..2], &failing), Expectation::None);
    }
}
