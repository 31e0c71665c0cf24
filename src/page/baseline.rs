//! What changed since a baseline report (`conformance --baseline OLD.json`): a cell is marked when
//! its verdict differs from the baseline's (a case's pass, FAIL or unsupported), or when its worst
//! check moved by more than [`MOVED_FRACTION_OF_TOLERANCE`] of its tolerance. Cells are matched by
//! engine name and scenario (or case), not by release: comparing releases is the point.

use crate::report::conformance::{CaseReport, ConformanceReport, ScenarioRun};

/// A worst check that moved by more than this fraction of its tolerance is marked even when the
/// verdict stands (issue 32: a tenth of the tolerance, well above the run-to-run spread of a
/// deterministic engine, 1e-9 of a tolerance here, and below the margin a release would notice).
pub const MOVED_FRACTION_OF_TOLERANCE: f64 = 0.1;

#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// The same verdict, the worst check within a tenth of its tolerance of the baseline's.
    Unchanged,
    /// Not in the baseline: a new engine, scenario or case.
    New,
    /// The verdict changed; the baseline's verdict and worst fraction of tolerance.
    Verdict { was: String, fraction: f64 },
    /// The same verdict, the worst check moved by more than a tenth; the baseline's fraction.
    Moved { was: f64 },
}

impl Change {
    /// A cell with verdict and worst fraction `now` against the baseline's `was` (`None`: absent).
    pub fn between(was: Option<(&str, f64)>, now: (&str, f64)) -> Change {
        match was {
            None => Change::New,
            Some((verdict, fraction)) if verdict != now.0 => {
                Change::Verdict { was: verdict.to_string(), fraction }
            }
            Some((_, fraction)) if (now.1 - fraction).abs() > MOVED_FRACTION_OF_TOLERANCE => {
                Change::Moved { was: fraction }
            }
            Some(_) => Change::Unchanged,
        }
    }

    pub fn is_marked(&self) -> bool {
        *self != Change::Unchanged
    }

    /// What the baseline said, for the cell's title and the list of changes.
    pub fn describe(&self) -> String {
        match self {
            Change::Unchanged => "as in the baseline".into(),
            Change::New => "not in the baseline".into(),
            Change::Verdict { was, fraction } => format!("was {} {fraction:.3}", was.replace('_', " ")),
            Change::Moved { was } => format!("worst check was {was:.3} of its tolerance"),
        }
    }
}

/// `run` against the baseline's run of the same scenario on the same engine.
pub fn of_scenario(baseline: &ConformanceReport, run: &ScenarioRun) -> Change {
    let was = baseline.scenarios.iter().find(|b| b.scenario == run.scenario && b.engine == run.engine);
    let verdict = was.map(ScenarioRun::verdict_name);
    Change::between(
        verdict.as_deref().zip(was.map(|b| b.worst_fraction_of_tolerance)),
        (&run.verdict_name(), run.worst_fraction_of_tolerance),
    )
}

/// `case` of `engine`'s routine against the baseline's same case on that engine.
pub fn of_case(baseline: &ConformanceReport, engine: &str, case: &CaseReport) -> Change {
    let was = baseline
        .engines
        .iter()
        .find(|e| e.engine == engine)
        .and_then(|e| e.cases.iter().find(|c| c.case == case.case));
    Change::between(
        was.map(|c| (c.status(), c.worst_fraction_of_tolerance)),
        (case.status(), case.worst_fraction_of_tolerance),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cell_is_marked_when_its_verdict_changes_or_it_moves_past_a_tenth_of_its_tolerance() {
        assert_eq!(Change::between(Some(("agree", 0.30)), ("agree", 0.39)), Change::Unchanged);
        assert_eq!(Change::between(Some(("agree", 0.30)), ("agree", 0.41)), Change::Moved { was: 0.30 });
        assert_eq!(Change::between(Some(("agree", 0.50)), ("agree", 0.39)), Change::Moved { was: 0.50 });
        assert_eq!(
            Change::between(Some(("agree", 0.95)), ("disagree", 1.01)),
            Change::Verdict { was: "agree".into(), fraction: 0.95 }
        );
        assert_eq!(Change::between(None, ("agree", 0.1)), Change::New);
        assert!(!Change::Unchanged.is_marked());
        assert!(Change::New.is_marked());
    }
}
