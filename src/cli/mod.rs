//! The `janus` command line.

mod replay;
mod validate;

use crate::compare::{ScenarioResult, Verdict};
use crate::models::ModelId;
use crate::report::{self, json::Json, table::Table, Export};
use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exit status: every scenario agrees.
pub const EXIT_AGREE: u8 = 0;
/// Exit status: some scenario disagrees.
pub const EXIT_DISAGREE: u8 = 1;
/// Exit status: bad input or usage (nothing was run or written).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status: a simulation blew up (NaN, runaway velocity, a block through the slider).
pub const EXIT_SIMULATION_FAILED: u8 = 3;
/// Exit status: stopped by Ctrl-C (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: u8 = 130;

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
    /// failed, 130 stopped by Ctrl-C (recordings and the report are still written whole).
    Validate {
        /// Scenario files (RON). Without any, the paper's Table 1 scenario built into janus runs.
        scenarios: Vec<PathBuf>,
        /// Models to run, comma-separated; the map is the reference and must be among them.
        #[arg(long, value_delimiter = ',', default_values_t = ModelId::ALL.to_vec())]
        models: Vec<ModelId>,
        /// Also write the results as JSON to this file (replaced atomically).
        #[arg(long, value_name = "FILE.json")]
        report: Option<PathBuf>,
        /// Record each scenario to a Rerun file: FILE.rrd for one scenario, FILE-<name>.rrd
        /// beside it for each of several.
        #[arg(long, value_name = "FILE.rrd")]
        rrd: Option<PathBuf>,
    },
    /// Re-check recordings without re-simulating: rebuild every model's outcome from the
    /// recorded series, re-run the checks, print the same table with the same exit status.
    Replay {
        /// Recordings made by `janus validate --rrd`.
        #[arg(required = true)]
        recordings: Vec<PathBuf>,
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
        Command::Validate { scenarios, models, report, rrd } => {
            validate::run(&scenarios, &models, report.as_deref(), rrd.as_deref())
        }
        Command::Replay { recordings, report } => replay::run(&recordings, report.as_deref()),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(message) => {
            eprintln!("janus: {message}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

/// Prints one scenario's table on stdout and returns it.
fn print_result(result: &ScenarioResult) -> Result<String, String> {
    let mut text = Vec::new();
    Table.export(std::slice::from_ref(result), &mut text).map_err(|e| format!("cannot print: {e}"))?;
    let mut out = std::io::stdout().lock();
    out.write_all(&text).and_then(|()| out.flush()).map_err(|e| format!("cannot print: {e}"))?;
    Ok(String::from_utf8_lossy(&text).into_owned())
}

/// Writes the JSON report, prints the summary line and picks the exit status.
fn conclude(results: &[ScenarioResult], report_path: Option<&Path>) -> Result<u8, String> {
    if let Some(path) = report_path {
        report::write_file(path, &Json, results)
            .map_err(|e| format!("{}: cannot write the report: {e}", path.display()))?;
    }
    let named = |verdict: Verdict| -> Vec<&str> {
        results.iter().filter(|r| r.verdict == verdict).map(|r| r.scenario.scenario.name.as_str()).collect()
    };
    let n = results.len();
    let (interrupted, failed, disagreeing) =
        (named(Verdict::Interrupted), named(Verdict::SimulationFailed), named(Verdict::Disagree));
    if !interrupted.is_empty() {
        println!("interrupted during {}; {n} scenario(s) reported", interrupted.join(", "));
        Ok(EXIT_INTERRUPTED)
    } else if !failed.is_empty() {
        println!("{} of {n} scenario(s) failed to simulate: {}", failed.len(), failed.join(", "));
        Ok(EXIT_SIMULATION_FAILED)
    } else if !disagreeing.is_empty() {
        println!("{} of {n} scenario(s) disagree: {}", disagreeing.len(), disagreeing.join(", "));
        Ok(EXIT_DISAGREE)
    } else {
        println!("all {n} scenario(s) agree");
        Ok(EXIT_AGREE)
    }
}
