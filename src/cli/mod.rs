//! The `janus` command line.

mod validate;

use crate::models::ModelId;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Exit status: every scenario agrees.
pub const EXIT_AGREE: u8 = 0;
/// Exit status: some scenario disagrees.
pub const EXIT_DISAGREE: u8 = 1;
/// Exit status: bad input or usage (nothing was run or written).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status: a simulation blew up (NaN, runaway velocity, a block through the slider).
pub const EXIT_SIMULATION_FAILED: u8 = 3;

#[derive(Debug, Parser)]
#[command(name = "janus", version, about = "Checks models of the Janus-blocks wear rig against each other")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the models on each scenario and check that they agree with the map.
    ///
    /// Exit status: 0 all scenarios agree, 1 some disagree, 2 bad input or usage, 3 a simulation
    /// failed.
    Validate {
        /// Scenario files (RON). Without any, the paper's Table 1 scenario built into janus runs.
        scenarios: Vec<PathBuf>,
        /// Models to run, comma-separated; the map is the reference and must be among them.
        #[arg(long, value_delimiter = ',', default_values_t = ModelId::ALL.to_vec())]
        models: Vec<ModelId>,
        /// Also write the results as JSON to this file (replaced atomically).
        #[arg(long, value_name = "FILE.json")]
        report: Option<PathBuf>,
    },
}

impl std::fmt::Display for ModelId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Validate { scenarios, models, report } => {
            validate::run(&scenarios, &models, report.as_deref())
        }
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(message) => {
            eprintln!("janus: {message}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}
