//! The `janus` command line: parses arguments, chooses the models, wires the pipeline (scenario
//! -> executor -> comparison -> report, the recorder and progress bar watching) and maps what
//! happened to an exit status (`exit`).

mod conformance;
mod error;
pub mod exit;
pub mod models;
mod output;
mod replay;
mod sweep;
mod validate;

pub use error::CliError;

use crate::compare::{ScenarioResult, Verdict};
use crate::execute::StopFlag;
use crate::outcome::ModelId;
use crate::report::{self, json::Json, table::Table, Export};
use crate::study::Shard;
use clap::{Parser, Subcommand};
use output::Stdout;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Every argument has its help text (`help_expected`, checked by `Cli::command().debug_assert()`
/// in the tests); arguments several commands share are defined once, below, and flattened in.
#[derive(Debug, Parser)]
#[command(
    name = "janus",
    version,
    about = "Checks models of the Janus-blocks wear rig against each other",
    help_expected = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// Scenario files, or the built-in Table 1 (`validate`, `sensitivity`).
#[derive(Debug, clap::Args)]
pub struct ScenarioFiles {
    /// Scenario files (RON). Without any, the paper's Table 1 scenario built into janus runs.
    pub scenarios: Vec<PathBuf>,
}

/// `--report FILE.json` (`validate`, `sensitivity`, `replay`, `conformance`).
#[derive(Debug, clap::Args)]
pub struct JsonReport {
    /// Also write the results as JSON to this file (replaced atomically).
    #[arg(long, value_name = "FILE.json")]
    pub report: Option<PathBuf>,
}

/// `--engine NAME=COMMAND` (`validate`, `conformance`, `sensitivity`).
#[derive(Debug, clap::Args)]
pub struct UserEngines {
    /// Also run your own engine adapter (docs/engine-protocol.md) as model NAME: COMMAND is its
    /// program and arguments, separated by spaces. Repeat for several. `conformance` with
    /// `--engine` and no `--engines` runs only these.
    #[arg(long = "engine", value_name = "NAME=COMMAND")]
    pub specs: Vec<String>,
}

impl UserEngines {
    /// `named` with each `--engine` registered and added (once).
    pub fn added_to(&self, named: &[ModelId]) -> Result<Vec<ModelId>, CliError> {
        let mut ids = named.to_vec();
        for spec in &self.specs {
            let id = crate::process_model::registry::add_user_engine(spec).map_err(CliError::Usage)?;
            if !ids.contains(&id) {
                ids.push(id);
            }
        }
        Ok(ids)
    }
}

/// `--jobs N` (`sweep`, `figures`, `conformance`).
#[derive(Debug, clap::Args)]
pub struct Jobs {
    /// Threads to run on [default: the number of cores].
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
}

impl Jobs {
    /// `--jobs N`, or the number of cores.
    pub fn threads(&self) -> usize {
        self.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    }
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the models on each scenario and check that they agree with the map.
    ///
    /// Exit status: 0 all scenarios agree, 1 some disagree, 2 bad input or usage (nothing run or
    /// written), 3 a simulation failed, 4 a report or recording could not be written, 130 stopped
    /// by Ctrl-C, SIGTERM or SIGHUP (recordings and the report are still written whole).
    Validate {
        #[command(flatten)]
        scenarios: ScenarioFiles,
        /// Models to run, comma-separated; the map is the reference and must be among them.
        #[arg(long, value_delimiter = ',', default_values_t = ModelId::ALL.to_vec(), value_parser = models::ModelNames)]
        models: Vec<ModelId>,
        #[command(flatten)]
        user_engines: UserEngines,
        #[command(flatten)]
        report: JsonReport,
        /// Record each scenario to a Rerun file: FILE.rrd for one scenario, FILE-<name>.rrd
        /// beside it for each of several.
        #[arg(long, value_name = "FILE.rrd")]
        rrd: Option<PathBuf>,
        /// Stream each scenario live to a Rerun viewer instead: one already listening on the
        /// default port, else one spawned from PATH (`rerun`, version 0.36.3).
        #[arg(long, conflicts_with = "rrd")]
        view: bool,
    },
    /// Run a sweep: every member of a grid or of random samples through the same models and
    /// checks as `validate`, in parallel. Exit status as `validate`.
    Sweep {
        /// The sweep file (RON): a base scenario and `grid` or `samples` (README "Sweeps").
        sweep: PathBuf,
        /// Models to run per member, comma-separated; the map must be among them.
        #[arg(long, value_delimiter = ',', default_values_t = [ModelId::Map, ModelId::ClosedForm], value_parser = models::ModelNames)]
        models: Vec<ModelId>,
        #[command(flatten)]
        jobs: Jobs,
        /// Run only the members with index = K-1 (mod N); merge the shard reports with `janus merge`.
        #[arg(long, value_name = "K/N")]
        shard: Option<Shard>,
        /// Write the members' results as JSON (one member per line; replaced atomically). Members
        /// are journalled to FILE.json.journal as they finish, so a run cut short loses only the
        /// members in flight.
        #[arg(long, value_name = "FILE.json")]
        report: Option<PathBuf>,
        /// Resume the cut-off run whose report (and journal) is FILE.json: run only the members it
        /// did not finish and write the report the uninterrupted run would have written.
        #[arg(long, value_name = "FILE.json", conflicts_with = "report")]
        resume: Option<PathBuf>,
        /// Run every member with `cycles: Settle(max: MAX)`: the map until its regime is decided
        /// or MAX cycles pass, the other models for the cycles it needed.
        #[arg(long, value_name = "MAX")]
        settle: Option<u64>,
        /// Write one CSV row per member (replaced atomically).
        #[arg(long, value_name = "FILE.csv")]
        csv: Option<PathBuf>,
        /// Record every member's trajectories to one Rerun file (written whole or not at all).
        #[arg(long, value_name = "FILE.rrd")]
        rrd: Option<PathBuf>,
    },
    /// Combine the shard reports of one sweep run into the report of the unsharded run (byte for
    /// byte); refuses reports of different runs and missing or duplicate members (exit 2).
    Merge {
        /// Shard reports written by `janus sweep --shard K/N --report`.
        #[arg(required = true)]
        reports: Vec<PathBuf>,
        /// Where to write the merged report (replaced atomically).
        #[arg(long, value_name = "FILE.json")]
        report: PathBuf,
        /// Also write the merged CSV, one row per member (replaced atomically).
        #[arg(long, value_name = "FILE.csv")]
        csv: Option<PathBuf>,
    },
    /// Make the paper's Figs. 3, 4 and 5, the regime map, the variability histograms and N pads on
    /// one platen (arrays): SVG and PNG, with each figure's data as CSV beside it.
    Figures {
        /// Where to write them (created if missing).
        #[arg(long, default_value = "figures")]
        out: PathBuf,
        #[command(flatten)]
        jobs: Jobs,
        /// Leave out the rapier rig's strokes drawn over Figs. 3 and 5 and the arrays cascade (and
        /// their CSVs).
        #[arg(long)]
        no_rig: bool,
    },
    /// Run the conformance routine on each engine built in: the cases every engine's rig must
    /// pass (first-stroke slip, the load split under each coupling, the tilting platen's moment,
    /// the chain, no creep, a held block, a height change applied in full), as one table.
    ///
    /// Then every scenario on each engine against the map: verdict, the worst check as a fraction
    /// of its tolerance, strokes per second. Exit status as `validate`.
    Conformance {
        /// Scenario files to run on each engine (default: every shipped scenario, `scenarios/*.ron`
        /// but the sweeps, from the repository root).
        scenarios: Vec<PathBuf>,
        /// Engines to run, comma-separated (default: every engine built in).
        #[arg(long, value_delimiter = ',', value_parser = models::ModelNames)]
        engines: Vec<ModelId>,
        #[command(flatten)]
        user_engines: UserEngines,
        /// Print the tables as Markdown.
        #[arg(long)]
        markdown: bool,
        #[command(flatten)]
        jobs: Jobs,
        #[command(flatten)]
        report: JsonReport,
        /// Also draw the scenario table as DIR/conformance.png, .svg and .csv (engines x
        /// scenarios, coloured by the worst check's fraction of its tolerance).
        #[arg(long, value_name = "DIR")]
        figure: Option<PathBuf>,
        /// Also write the report as a self-contained page, DIR/index.html: the routine's and the
        /// scenario tables coloured as the figure, each engine's release, expected failures
        /// linked to their findings, every scenario's trajectories against the map.
        #[arg(long, value_name = "DIR")]
        html: Option<PathBuf>,
        /// Mark on the page every cell whose verdict changed, or whose worst check moved by more
        /// than a tenth of its tolerance, since OLD.json (a report `--report` wrote earlier).
        #[arg(long, value_name = "OLD.json", requires = "html")]
        baseline: Option<PathBuf>,
    },
    /// Run the rapier rig under each named engine fault (injected into the rig only) and report
    /// which checks catch it, and the smallest friction and kN errors the gate detects.
    ///
    /// A fault that moves no check by a thousandth of its tolerance is `inert` (it does not act
    /// on that rig), not missed. Exit status: 0 every fault that changes the run is caught, 1 some such fault passes
    /// (or the scenario disagrees without a fault), 2 bad input, 3 the map (the reference)
    /// failed, 4 the report could not be written.
    Sensitivity {
        #[command(flatten)]
        scenarios: ScenarioFiles,
        /// Engines to study, comma-separated (default: rapier, the reference rig; name others,
        /// e.g. rapier,rapier-f32,avian, to study them too: each adds its rig's runs).
        #[arg(long, value_delimiter = ',', value_parser = models::ModelNames)]
        engines: Vec<ModelId>,
        #[command(flatten)]
        user_engines: UserEngines,
        #[command(flatten)]
        report: JsonReport,
    },
    /// Re-check recordings without re-simulating: rebuild every model's outcome from the
    /// recorded series, re-run the checks, print the same table with the same exit status.
    Replay {
        /// Recordings made by `janus validate --rrd`.
        #[arg(required = true)]
        recordings: Vec<PathBuf>,
        #[command(flatten)]
        report: JsonReport,
    },
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Validate { scenarios, models, user_engines, report, rrd, view } => {
            user_engines.added_to(&models).and_then(|models| {
                validate::run(&scenarios.scenarios, &models, report.report.as_deref(), rrd.as_deref(), view)
            })
        }
        Command::Sweep { sweep: file, models, jobs, shard, report, resume, settle, csv, rrd } => {
            sweep::run_sweep(
                &file,
                &models,
                sweep::Running { jobs: jobs.jobs, shard: shard.unwrap_or(Shard::WHOLE), settle },
                sweep::Outputs {
                    report: resume.as_deref().or(report.as_deref()),
                    csv: csv.as_deref(),
                    resume: resume.is_some(),
                },
                rrd.as_deref(),
                &stop_on_signal(),
            )
        }
        Command::Merge { reports, report, csv } => sweep::run_merge(
            &reports,
            sweep::Outputs { report: Some(&report), csv: csv.as_deref(), resume: false },
        ),
        Command::Figures { out, jobs, no_rig } => figures(&out, jobs, !no_rig),
        Command::Conformance {
            scenarios,
            engines,
            user_engines,
            markdown,
            jobs,
            report,
            figure,
            html,
            baseline,
        } => user_engines.added_to(&engines).and_then(|engines| {
            let outputs = conformance::Outputs {
                report: report.report.as_deref(),
                figure: figure.as_deref(),
                html: html.as_deref(),
                baseline: baseline.as_deref(),
            };
            conformance::run(&engines, &scenarios, jobs.threads(), markdown, outputs)
        }),
        Command::Sensitivity { scenarios, engines, user_engines, report } => {
            user_engines.added_to(&engines).and_then(|engines| {
                validate::sensitivity(&scenarios.scenarios, &engines, report.report.as_deref())
            })
        }
        Command::Replay { recordings, report } => replay::run(&recordings, report.report.as_deref()),
    };
    match result {
        Ok(status) => ExitCode::from(status),
        Err(e) => {
            eprintln!("janus: {e}");
            ExitCode::from(e.exit_status())
        }
    }
}

/// One scenario's table as printed.
fn table_text(result: &ScenarioResult) -> String {
    let mut text = Vec::new();
    Table.export(std::slice::from_ref(result), &mut text).expect("writing to memory cannot fail");
    String::from_utf8(text).expect("the table is UTF-8")
}

/// Writes the JSON report, prints the summary line and picks the exit status. `write_errors` are
/// the recordings that could not be written (already reported on stderr); `not_run` names the
/// scenarios a stop request kept from starting.
fn conclude(
    results: &[ScenarioResult],
    report_path: Option<&Path>,
    mut write_errors: Vec<String>,
    not_run: &[&str],
    out: &mut Stdout,
) -> u8 {
    if let Some(path) = report_path {
        if let Err(e) = report::write_file(path, &Json, results) {
            let message = format!(
                "{}: cannot write the report: {e} (no file was left there; the table above has \
                 the results: free space or fix permissions, then run again)",
                path.display()
            );
            eprintln!("janus: {message}");
            write_errors.push(message);
        }
    }
    let named = |verdict: Verdict| -> Vec<&str> {
        results.iter().filter(|r| r.verdict == verdict).map(|r| r.scenario.scenario.name.as_str()).collect()
    };
    let n = results.len();
    let (interrupted, failed, disagreeing, unsettled) = (
        named(Verdict::Interrupted),
        named(Verdict::SimulationFailed),
        named(Verdict::Disagree),
        named(Verdict::Unsettled),
    );
    let summary = if !write_errors.is_empty() {
        format!("{} file(s) could not be written (see the errors above)", write_errors.len())
    } else if !interrupted.is_empty() || !not_run.is_empty() {
        let during = if interrupted.is_empty() {
            String::new()
        } else {
            format!(" during {}", interrupted.join(", "))
        };
        let skipped =
            if not_run.is_empty() { String::new() } else { format!("; not run: {}", not_run.join(", ")) };
        format!("interrupted{during}; {n} scenario(s) reported{skipped}")
    } else if !failed.is_empty() {
        format!("{} of {n} scenario(s) failed to simulate: {}", failed.len(), failed.join(", "))
    } else if !disagreeing.is_empty() || !unsettled.is_empty() {
        let mut parts = Vec::new();
        if !disagreeing.is_empty() {
            parts.push(format!(
                "{} of {n} scenario(s) disagree: {}",
                disagreeing.len(),
                disagreeing.join(", ")
            ));
        }
        if !unsettled.is_empty() {
            parts.push(format!(
                "{} of {n} scenario(s) unsettled (the map had not settled): {}",
                unsettled.len(),
                unsettled.join(", ")
            ));
        }
        parts.join("; ")
    } else {
        let expected = named(Verdict::ExpectedFailure);
        if expected.is_empty() {
            format!("all {n} scenario(s) agree")
        } else {
            format!(
                "all {n} scenario(s) agree or fail as expected ({} expected failure(s), named findings: {})",
                expected.len(),
                expected.join(", ")
            )
        }
    };
    let verdicts: Vec<Verdict> = results.iter().map(|r| r.verdict).collect();
    let status = exit_status(!write_errors.is_empty(), !not_run.is_empty(), &verdicts);
    out.print(&format!("{summary}\n"));
    status
}

/// The exit status for a run (`exit`'s precedence: 4, 130, 3, 1, 0).
fn exit_status(write_failed: bool, interrupted: bool, verdicts: &[Verdict]) -> u8 {
    let any = |v: Verdict| verdicts.contains(&v);
    if write_failed {
        exit::WRITE_FAILED
    } else if interrupted || any(Verdict::Interrupted) {
        exit::INTERRUPTED
    } else if any(Verdict::SimulationFailed) {
        exit::SIMULATION_FAILED
    } else if any(Verdict::Disagree) || any(Verdict::Unsettled) || verdicts.is_empty() {
        exit::DISAGREE
    } else {
        exit::AGREE
    }
}

/// Refuses, before anything runs, an output path whose directory does not exist.
fn writable_dir(path: &Path) -> Result<(), CliError> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if dir.is_dir() {
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "{}: cannot write there: directory {} does not exist (create it first); nothing was run",
            path.display(),
            dir.display()
        )))
    }
}

/// A stop flag the first Ctrl-C, SIGTERM or SIGHUP sets (Slurm sends SIGTERM at a job's time
/// limit and on pre-emption): runs stop at their next sample, so recordings and reports are
/// finished rather than cut off.
fn stop_on_signal() -> StopFlag {
    let stop = StopFlag::new();
    let handle = stop.clone();
    // Fails only if a handler is already installed (a second call in one process); the first
    // one then keeps stopping runs through its own flag, so nothing is lost by going on.
    // A run on an external engine stops at its next sample too; one whose adapter hangs is given
    // up on a second later instead of at the adapter's timeout.
    let _ = ctrlc::set_handler(move || {
        handle.request();
        crate::process_model::protocol::stopping();
    });
    stop
}

/// `janus figures`: every figure, with a progress line per figure on a terminal.
fn figures(out: &Path, jobs: Jobs, with_rig: bool) -> Result<u8, CliError> {
    let threads = jobs.threads();
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(crate::figures::NAMES.len() as u64),
        indicatif::ProgressDrawTarget::stderr(),
    );
    bar.set_style(
        indicatif::ProgressStyle::with_template("figures [{bar:20}] {pos}/{len} {msg} ({elapsed})")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    let models = models::selection(&[ModelId::Map, ModelId::ClosedForm])?;
    let rig = with_rig.then(|| models::model(ModelId::Rapier));
    let inputs = crate::figures::Inputs { threads, models: &models, rig: rig.as_deref() };
    let made = crate::figures::make_all(out, &inputs, |name| {
        bar.set_message(name.to_string());
        bar.inc(1);
    });
    bar.finish_and_clear();
    let mut stdout = Stdout::default();
    match made {
        Ok(made) => {
            for file in &made.files {
                stdout.print(&format!("{}\n", file.display()));
            }
            let timings: Vec<String> = made.timings.iter().map(|(f, s)| format!("{f} {s:.1} s")).collect();
            stdout.print(&format!("wall time: {}\n", timings.join(", ")));
            Ok(exit::AGREE)
        }
        Err(e) => {
            eprintln!("janus: {e} (figures written so far are complete; fix the cause and run again)");
            Ok(figure_exit_status(&e))
        }
    }
}

/// The README's exit status for each way a figure can fail.
fn figure_exit_status(e: &crate::figures::FigureError) -> u8 {
    use crate::figures::FigureError;
    match e {
        FigureError::Unknown(_) | FigureError::Sweep(_) => exit::BAD_INPUT,
        FigureError::Simulation { .. } => exit::SIMULATION_FAILED,
        FigureError::Write { .. } | FigureError::Draw { .. } => exit::WRITE_FAILED,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::FigureError;
    use crate::outcome::ModelFailure;

    #[test]
    fn every_argument_has_help_and_the_command_line_is_consistent() {
        use clap::CommandFactory;
        // With help_expected, debug_assert panics naming any argument without a help text.
        Cli::command().debug_assert();
    }

    #[test]
    fn each_figure_failure_has_its_exit_status() {
        let sweep = crate::study::Sweep::from_ron("Sweep(", "broken.ron").unwrap_err();
        let failure = ModelFailure { model: ModelId::Rapier, cycle: 3, reason: "NaN".into() };
        let io = || std::io::Error::other("disk full");
        for (error, status) in [
            (FigureError::Unknown("fig9".into()), exit::BAD_INPUT),
            (FigureError::Sweep(sweep), exit::BAD_INPUT),
            (FigureError::Simulation { figure: "fig3", failure }, exit::SIMULATION_FAILED),
            (FigureError::Write { path: "f.csv".into(), source: io() }, exit::WRITE_FAILED),
            (FigureError::Draw { path: "f.png".into(), message: "disk full".into() }, exit::WRITE_FAILED),
        ] {
            assert_eq!(figure_exit_status(&error), status, "{error}");
        }
    }
}
