//! `janus conformance`: the conformance routine (`rig::conformance`) on each engine built in, as
//! one table (case x engine -> pass or FAIL with the worst check's fraction of its tolerance),
//! then every scenario on each engine against the map (scenario x engine -> verdict, the worst
//! check's fraction of its tolerance, strokes simulated per second). A progress bar on stderr
//! (hidden when it is not a terminal) counts the scenario runs. The report (`--report`), the
//! figure (`--figure`) and the page (`--html`, marked against `--baseline`) show the same runs.

use super::error::CliError;
use super::{exit_status, models, stop_on_signal, validate, writable_dir};
use crate::compare::expected::EXPECTED_FAILURES;
use crate::compare::{judge, Verdict};
use crate::execute::{pool, run_models, StopFlag};
use crate::figures::conformance::{ConformanceCell, EngineColumn, ModelCurves};
use crate::observe::Unobserved;
use crate::outcome::ModelId;
use crate::page::PageInput;
use crate::report::conformance::{CaseReport, ConformanceReport, EngineReport, ScenarioRun};
use crate::rig::conformance::{CaseResult, CASES};
use crate::scenario::LoadedScenario;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One engine's routine: its id, the routine's wall time [s], and its cases or why its rig failed.
type EngineRun = (ModelId, f64, Result<Vec<CaseResult>, String>);

/// One scenario on one engine: the report's cell and, for the page, the map's curves and the
/// engine's (when it iterated cycles).
type PairRun = (ScenarioRun, Option<ModelCurves>, Option<ModelCurves>);

/// Where the conformance run writes what, besides its tables on stdout.
pub struct Outputs<'a> {
    /// `--report FILE.json`.
    pub report: Option<&'a Path>,
    /// `--figure DIR`: the scenario table as conformance.png/.svg/.csv.
    pub figure: Option<&'a Path>,
    /// `--html DIR`: the page, DIR/index.html.
    pub html: Option<&'a Path>,
    /// `--baseline OLD.json`: an earlier report the page marks changes against.
    pub baseline: Option<&'a Path>,
}

/// Runs the routine on `engines` (every engine built in when empty), then every scenario in
/// `paths` (the shipped ones when none is named) on each engine, on `jobs` threads, and prints
/// both tables, as Markdown with `markdown`, then writes the [`Outputs`] asked for. Exit status as
/// `validate`'s: 0 when every engine passes every case it supports and agrees on every scenario (a
/// case that needs a capability its adapter lacks shows as `unsupported`), 1 when a case
/// fails or a scenario disagrees, 2 bad input, 3 a rig blew up, 4 the report cannot be written,
/// 130 stopped.
pub fn run(
    engines: &[ModelId],
    paths: &[PathBuf],
    jobs: usize,
    markdown: bool,
    outputs: Outputs,
) -> Result<u8, CliError> {
    let engines = models::chosen_engines(engines)?;
    let paths = if paths.is_empty() { shipped()? } else { paths.to_vec() };
    let scenarios = validate::load_all(&paths)?;
    if let Some(path) = outputs.report {
        writable_dir(path)?;
    }
    let baseline = outputs
        .baseline
        .map(|path| crate::report::conformance::read(path).map(|b| (path, b)))
        .transpose()
        .map_err(CliError::Usage)?;
    let mut runs: Vec<EngineRun> = Vec::new();
    for &id in &engines {
        let started = Instant::now();
        let result = models::conformance(id).expect("an engine (checked above)").map_err(|e| e.to_string());
        runs.push((id, started.elapsed().as_secs_f64(), result));
    }
    print!("{}", case_table(&runs, markdown));
    println!("{}", engine_versions(&engines, markdown));
    let stop = stop_on_signal();
    let pairs: Vec<(&LoadedScenario, ModelId)> =
        scenarios.iter().flat_map(|s| engines.iter().map(move |&e| (s, e))).collect();
    let bar = ProgressBar::with_draw_target(Some(pairs.len() as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "conformance [{bar:30}] {pos}/{len} runs ({elapsed}, ETA {eta}) {wide_msg}",
        )
        .expect("the template is valid")
        .progress_chars("=> "),
    );
    let pair_runs: Vec<PairRun> = pool::map_in_order(jobs, &pairs, |&(s, engine)| {
        let run = on_engine(s, engine, outputs.html.is_some(), &stop);
        bar.set_message(format!("last: {} on {}, {}", run.0.scenario, run.0.engine, run.0.verdict_name()));
        bar.inc(1);
        run
    });
    bar.finish_and_clear();
    let trajectories = trajectories(&pair_runs, engines.len());
    let scenario_runs: Vec<ScenarioRun> = pair_runs.into_iter().map(|(run, ..)| run).collect();
    print!("{}", scenario_table(&engines, &scenario_runs, markdown));

    let mut verdicts: Vec<Verdict> = scenario_runs.iter().map(|r| r.verdict).collect();
    if runs.iter().any(|(_, _, r)| r.is_err()) {
        verdicts.push(Verdict::SimulationFailed);
    } else if !runs
        .iter()
        .all(|(_, _, r)| r.as_ref().is_ok_and(|cases| cases.iter().all(CaseResult::passed_or_unsupported)))
    {
        verdicts.push(Verdict::Disagree);
    }
    let figure_failed = outputs.figure.is_some_and(|dir| {
        let cells: Vec<ConformanceCell> = scenario_runs
            .iter()
            .map(|r| ConformanceCell {
                scenario: r.scenario.clone(),
                engine: r.engine.clone(),
                verdict: r.verdict_name(),
                worst_fraction_of_tolerance: r.worst_fraction_of_tolerance,
                strokes_per_second: r.strokes_per_second,
            })
            .collect();
        let columns: Vec<EngineColumn> = engines
            .iter()
            .map(|&id| EngineColumn {
                name: id.name(),
                version: models::engine_version(id).expect("an engine"),
            })
            .collect();
        match crate::figures::conformance::conformance(dir, &columns, &cells) {
            Ok(written) => {
                println!(
                    "figure: {}",
                    written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
                );
                false
            }
            Err(e) => {
                eprintln!("janus: {e}");
                true
            }
        }
    });
    let report = ConformanceReport { engines: engine_reports(&runs), scenarios: scenario_runs };
    let page_failed = outputs.html.is_some_and(|dir| {
        let input = PageInput {
            report: &report,
            trajectories: &trajectories,
            baseline: baseline.as_ref().map(|(path, old)| (*path, old)),
        };
        match crate::page::write(dir, &input) {
            Ok(path) => {
                println!("page: {}", path.display());
                false
            }
            Err(e) => {
                eprintln!("janus: {e}");
                true
            }
        }
    });
    let report_failed = outputs.report.is_some_and(|path| {
        let written = crate::report::write_atomically(path, |out| {
            serde_json::to_writer_pretty(&mut *out, &report)?;
            writeln!(out)
        });
        written
            .map_err(|e| {
                eprintln!(
                    "janus: {}: cannot write the report: {e} (free space or fix permissions, then run again)",
                    path.display()
                )
            })
            .is_err()
    });
    Ok(exit_status(figure_failed | page_failed | report_failed, stop.requested(), &verdicts))
}

fn engine_reports(runs: &[EngineRun]) -> Vec<EngineReport> {
    runs.iter()
        .map(|(id, seconds, result)| EngineReport {
            engine: id.name().to_string(),
            engine_version: models::engine_version(*id).expect("an engine"),
            seconds: *seconds,
            failure: result.as_ref().err().cloned(),
            cases: result.as_ref().map_or(Vec::new(), |cases| {
                cases
                    .iter()
                    .map(|c| CaseReport {
                        case: c.case.to_string(),
                        passed: c.passed(),
                        worst_fraction_of_tolerance: c.worst_fraction(),
                        checks: c.checks.clone(),
                        unsupported: c.unsupported.clone(),
                    })
                    .collect()
            }),
        })
        .collect()
}

/// Per scenario (the pairs are scenario-major, `engines` per scenario): its name and the curves
/// of the map (from its first engine's run) and of every engine that iterated cycles.
fn trajectories(pair_runs: &[PairRun], engines: usize) -> Vec<(String, Vec<ModelCurves>)> {
    pair_runs
        .chunks(engines.max(1))
        .map(|row| {
            let map = row.first().and_then(|(_, map, _)| map.clone());
            let curves =
                map.into_iter().chain(row.iter().filter_map(|(_, _, engine)| engine.clone())).collect();
            (row[0].0.scenario.clone(), curves)
        })
        .collect()
}

/// Every shipped scenario file (`scenarios/*.ron` but the sweeps), in name order.
fn shipped() -> Result<Vec<PathBuf>, CliError> {
    let dir = Path::new("scenarios");
    let entries = std::fs::read_dir(dir).map_err(|e| {
        CliError::Usage(format!(
            "{}: {e}: name scenario files, or run from the repository root to take the shipped ones",
            dir.display()
        ))
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .filter(|p| std::fs::read_to_string(p).is_ok_and(|text| !is_sweep(&text)))
        .collect();
    files.sort();
    Ok(files)
}

/// A sweep file's first item is `Sweep(` (as `.ci/run` tells them apart).
fn is_sweep(text: &str) -> bool {
    text.lines().any(|l| l.trim_start().starts_with("Sweep("))
}

/// `scenario` on `engine` against the map: its verdict and how close it came, and with `curves`
/// the map's and the engine's trajectories as the page draws them.
fn on_engine(scenario: &LoadedScenario, engine: ModelId, curves: bool, stop: &StopFlag) -> PairRun {
    let models = [models::model(ModelId::Map), models::model(engine)];
    let result = judge(scenario, run_models(&scenario.scenario, &models, &mut Unobserved, stop));
    let own = format!("{}.", engine.name());
    let worst = result
        .checks
        .iter()
        .filter(|c| c.name.starts_with(&own))
        .filter_map(|c| Some((c, c.tolerance_used()?)))
        .max_by(|(_, a), (_, b)| a.total_cmp(b));
    let engine_run = result.runs.iter().find(|r| r.model == engine);
    let strokes_per_second = engine_run.and_then(|r| {
        let strokes = r.outcome.statistics?.strokes_simulated as f64;
        Some(strokes / r.wall_time_s?)
    });
    let name = &scenario.scenario.name;
    let finding = (result.verdict == Verdict::ExpectedFailure)
        .then(|| {
            let version = engine_run.and_then(|r| r.outcome.engine_version.as_deref());
            EXPECTED_FAILURES
                .iter()
                .find(|e| {
                    e.engine == engine.name()
                        && &e.scenario == name
                        && Some(e.engine_version.as_str()) == version
                })
                .map(|e| e.finding.clone())
        })
        .flatten();
    let curves_of = |model: ModelId| {
        let run = result.runs.iter().find(|r| r.model == model)?;
        Some(ModelCurves::new(model.name(), run.trajectory.as_ref()?))
    };
    let (map_curves, engine_curves) =
        if curves { (curves_of(ModelId::Map), curves_of(engine)) } else { (None, None) };
    let run = ScenarioRun {
        scenario: name.clone(),
        file: scenario.origin.clone(),
        engine: engine.name().to_string(),
        verdict: result.verdict,
        worst_fraction_of_tolerance: worst.map_or(0.0, |(_, fraction)| fraction),
        worst_check: worst.map(|(check, _)| check.name.clone()),
        finding,
        strokes_per_second,
    };
    (run, map_curves, engine_curves)
}

/// A row per case, a column per engine, each cell `pass` or `FAIL` with the worst check's fraction
/// of its tolerance; then each engine's time, and why a rig failed.
fn case_table(runs: &[EngineRun], markdown: bool) -> String {
    let mut rows: Vec<Vec<String>> = vec![std::iter::once("case".to_string())
        .chain(runs.iter().map(|(id, ..)| id.name().to_string()))
        .collect()];
    for (k, (case, _)) in CASES.iter().enumerate() {
        let mut row = vec![case.to_string()];
        for (_, _, result) in runs {
            row.push(match result {
                Ok(cases) => {
                    let c = &cases[k];
                    match c.unsupported {
                        Some(_) => "unsupported".into(),
                        None => {
                            format!("{} {:.3}", if c.passed() { "pass" } else { "FAIL" }, c.worst_fraction())
                        }
                    }
                }
                Err(_) => "failed".into(),
            });
        }
        rows.push(row);
    }
    rows.push(
        std::iter::once("seconds".to_string())
            .chain(runs.iter().map(|(_, s, _)| format!("{s:.1}")))
            .collect(),
    );
    let title =
        "conformance (src/rig/conformance.rs): each case's worst check as a fraction of its tolerance";
    let mut out = render(&rows, markdown, title);
    for (id, _, result) in runs {
        match result {
            Err(e) => out += &format!("{id}: the rig failed: {e}\n"),
            Ok(cases) => {
                for c in cases {
                    if let Some(why) = &c.unsupported {
                        out += &format!("{id}: {} not run: {why}\n", c.case);
                    }
                }
            }
        }
    }
    out
}

/// Which release each engine is: a line under the case table.
fn engine_versions(engines: &[ModelId], markdown: bool) -> String {
    let each: Vec<String> = engines
        .iter()
        .map(|&id| format!("{} = {}", id.name(), models::engine_version(id).expect("an engine")))
        .collect();
    format!("{}engines: {}\n", if markdown { "" } else { "  " }, each.join(", "))
}

/// A row per scenario, a column per engine: verdict, worst fraction of tolerance, strokes per second.
fn scenario_table(engines: &[ModelId], runs: &[ScenarioRun], markdown: bool) -> String {
    let mut rows: Vec<Vec<String>> = vec![std::iter::once("scenario".to_string())
        .chain(engines.iter().map(|e| e.name().to_string()))
        .collect()];
    for per_scenario in runs.chunks(engines.len().max(1)) {
        let mut row = vec![per_scenario[0].scenario.clone()];
        for r in per_scenario {
            let speed = r.strokes_per_second.map_or("-".into(), |s| format!("{s:.1}/s"));
            row.push(format!("{} {:.3} {speed}", r.verdict_name(), r.worst_fraction_of_tolerance));
        }
        rows.push(row);
    }
    let title = "scenarios against the map: verdict, the worst check as a fraction of its tolerance, strokes per second";
    render(&rows, markdown, title)
}

/// Rows as a Markdown table, or as aligned text under `title`.
fn render(rows: &[Vec<String>], markdown: bool, title: &str) -> String {
    let mut out = String::new();
    if markdown {
        for (i, row) in rows.iter().enumerate() {
            out += &format!("| {} |\n", row.join(" | "));
            if i == 0 {
                out += &format!("|{}\n", "---|".repeat(row.len()));
            }
        }
        out += "\n";
    } else {
        out += &format!("{title}\n");
        let first = rows.iter().map(|r| r[0].len()).max().unwrap_or(0) + 2;
        let width = rows.iter().flat_map(|r| r[1..].iter().map(String::len)).max().unwrap_or(0) + 2;
        for row in rows {
            let cells: String = row[1..].iter().map(|c| format!("{c:>width$}")).collect();
            out += &format!("  {:<first$}{cells}\n", row[0]);
        }
    }
    out
}
