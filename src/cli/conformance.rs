//! `janus conformance`: the conformance routine (`rig::conformance`) on each engine built in, as
//! one table (case x engine -> pass or FAIL with the worst check's fraction of its tolerance),
//! then every scenario on each engine against the map (scenario x engine -> verdict, the worst
//! check's fraction of its tolerance, strokes simulated per second). A progress bar on stderr
//! (hidden when it is not a terminal) counts the scenario runs.

use super::error::CliError;
use super::{exit_status, models, stop_on_signal, validate, writable_dir};
use crate::compare::{judge, Verdict};
use crate::execute::{pool, run_models, StopFlag};
use crate::figures::conformance::{ConformanceCell, EngineColumn};
use crate::observe::Unobserved;
use crate::outcome::{Check, ModelId};
use crate::rig::conformance::{CaseResult, CASES};
use crate::scenario::LoadedScenario;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One engine's routine: its id, the routine's wall time [s], and its cases or why its rig failed.
type EngineRun = (ModelId, f64, Result<Vec<CaseResult>, String>);

#[derive(Serialize)]
struct EngineReport<'a> {
    engine: &'static str,
    /// The engine release the routine ran on (`EngineRig::engine_version`).
    engine_version: String,
    /// Whole-routine wall time [s], not in the checks.
    seconds: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    failure: Option<String>,
    cases: Vec<CaseReport<'a>>,
}

#[derive(Serialize)]
struct CaseReport<'a> {
    case: &'static str,
    passed: bool,
    worst_fraction_of_tolerance: f64,
    checks: &'a [Check],
    /// Why the engine could not run the case (its adapter lacks a capability the case needs).
    #[serde(skip_serializing_if = "Option::is_none")]
    unsupported: Option<&'a str>,
}

/// One scenario on one engine, checked against the map.
#[derive(Debug, Clone, Serialize)]
struct ScenarioRun {
    scenario: String,
    file: String,
    engine: &'static str,
    verdict: Verdict,
    /// The largest fraction of its tolerance any of the engine's checks used (above 1: failed).
    worst_fraction_of_tolerance: f64,
    /// The check that used it (the name an expected failure's entry gives), if any has a tolerance.
    #[serde(skip_serializing_if = "Option::is_none")]
    worst_check: Option<String>,
    /// The engine's strokes simulated per second of its run (not in the checks).
    strokes_per_second: Option<f64>,
}

/// Runs the routine on `engines` (every engine built in when empty), then every scenario in
/// `paths` (the shipped ones when none is named) on each engine, on `jobs` threads, and prints
/// both tables, as Markdown with `markdown`; `report`: the same as JSON; `figure`: the scenario
/// table as `conformance.png/.svg/.csv` in that folder. Exit status as
/// `validate`'s: 0 when every engine passes every case it supports and agrees on every scenario (a
/// case that needs a capability its adapter lacks shows as `unsupported`), 1 when a case
/// fails or a scenario disagrees, 2 bad input, 3 a rig blew up, 4 the report cannot be written,
/// 130 stopped.
pub fn run(
    engines: &[ModelId],
    paths: &[PathBuf],
    jobs: usize,
    markdown: bool,
    report: Option<&Path>,
    figure: Option<&Path>,
) -> Result<u8, CliError> {
    let engines = models::chosen_engines(engines)?;
    let paths = if paths.is_empty() { shipped()? } else { paths.to_vec() };
    let scenarios = validate::load_all(&paths)?;
    if let Some(path) = report {
        writable_dir(path)?;
    }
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
    let scenario_runs = pool::map_in_order(jobs, &pairs, |&(s, engine)| {
        let run = on_engine(s, engine, &stop);
        bar.set_message(format!("last: {} on {}, {}", run.scenario, run.engine, verdict_name(run.verdict)));
        bar.inc(1);
        run
    });
    bar.finish_and_clear();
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
    let figure_failed = figure.is_some_and(|dir| {
        let cells: Vec<ConformanceCell> = scenario_runs
            .iter()
            .map(|r| ConformanceCell {
                scenario: r.scenario.clone(),
                engine: r.engine,
                verdict: verdict_name(r.verdict),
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
    let write_failed = figure_failed
        | report.is_some_and(|path| {
            let written = crate::report::write_atomically(path, |out| {
                let json =
                    serde_json::json!({ "engines": engine_reports(&runs), "scenarios": scenario_runs });
                serde_json::to_writer_pretty(&mut *out, &json)?;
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
    Ok(exit_status(write_failed, stop.requested(), &verdicts))
}

fn engine_reports(runs: &[EngineRun]) -> Vec<EngineReport<'_>> {
    runs.iter()
        .map(|(id, seconds, result)| EngineReport {
            engine: id.name(),
            engine_version: models::engine_version(*id).expect("an engine"),
            seconds: *seconds,
            failure: result.as_ref().err().cloned(),
            cases: result.as_ref().map_or(Vec::new(), |cases| {
                cases
                    .iter()
                    .map(|c| CaseReport {
                        case: c.case,
                        passed: c.passed(),
                        worst_fraction_of_tolerance: c.worst_fraction(),
                        checks: &c.checks,
                        unsupported: c.unsupported.as_deref(),
                    })
                    .collect()
            }),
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

/// `scenario` on `engine` against the map: its verdict and how close it came.
fn on_engine(scenario: &LoadedScenario, engine: ModelId, stop: &StopFlag) -> ScenarioRun {
    let models = [models::model(ModelId::Map), models::model(engine)];
    let result = judge(scenario, run_models(&scenario.scenario, &models, &mut Unobserved, stop));
    let own = format!("{}.", engine.name());
    let worst = result
        .checks
        .iter()
        .filter(|c| c.name.starts_with(&own))
        .filter_map(|c| Some((c, c.tolerance_used()?)))
        .max_by(|(_, a), (_, b)| a.total_cmp(b));
    let strokes_per_second = result.runs.iter().find(|r| r.model == engine).and_then(|r| {
        let strokes = r.outcome.statistics?.strokes_simulated as f64;
        Some(strokes / r.wall_time_s?)
    });
    ScenarioRun {
        scenario: scenario.scenario.name.clone(),
        file: scenario.origin.clone(),
        engine: engine.name(),
        verdict: result.verdict,
        worst_fraction_of_tolerance: worst.map_or(0.0, |(_, fraction)| fraction),
        worst_check: worst.map(|(check, _)| check.name.clone()),
        strokes_per_second,
    }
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

/// A verdict as the JSON report spells it (`agree`, `expected_failure`, ...).
fn verdict_name(verdict: Verdict) -> String {
    serde_json::to_value(verdict).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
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
            row.push(format!("{} {:.3} {speed}", verdict_name(r.verdict), r.worst_fraction_of_tolerance));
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
