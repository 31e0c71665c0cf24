use super::exit;
use crate::record::ReplayError;
use crate::scenario::ScenarioError;
use crate::study::journal::ResumeError;
use crate::study::merge::MergeError;
use crate::study::SweepError;

/// Why a command could not start. Every variant means exit status 2: nothing was run and nothing
/// was written. (Failures after the models ran are not errors of the command: they set status 4
/// or 3 and the table is still printed.)
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{}\nnothing was run.", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("\njanus: "))]
    Scenarios(Vec<ScenarioError>),
    #[error(transparent)]
    Replay(#[from] ReplayError),
    #[error("{0}\nnothing was run.")]
    Sweep(#[from] SweepError),
    #[error("{0}\nnothing was written.")]
    Merge(#[from] MergeError),
    #[error("{0}\nnothing was run.")]
    Resume(#[from] ResumeError),
    #[error("{0}")]
    Usage(String),
}

impl CliError {
    pub fn exit_status(&self) -> u8 {
        exit::BAD_INPUT
    }
}
