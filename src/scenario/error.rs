use std::fmt;

/// Why a scenario could not be used. Every variant names its source file.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{origin}: cannot read the scenario file: {source} (check the path; the shipped scenarios are in scenarios/)")]
    Read {
        origin: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{origin}:{line}:{column}: {message}\n  (scenario files are RON; see scenarios/table1.ron for the expected shape)")]
    Syntax { origin: String, line: usize, column: usize, message: String },
    #[error("{origin}: invalid scenario:\n{}\n  (fix the fields named above; docs/scenarios.md lists every field and its unit)", list(problems))]
    Invalid { origin: String, problems: Vec<Problem> },
}

/// One violated rule: `b.friction must be >= 0, got -0.2`.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub field: String,
    pub rule: String,
    pub got: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}, got {}", self.field, self.rule, self.got)
    }
}

fn list(problems: &[Problem]) -> String {
    problems.iter().map(|p| format!("  - {p}")).collect::<Vec<_>>().join("\n")
}
