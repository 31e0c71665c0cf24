//! `janus conformance`: the conformance routine (`rig::conformance`) on each engine built in, as
//! one table: case x engine -> pass or FAIL with the worst check's fraction of its tolerance.

use super::error::CliError;
use super::{exit, models};
use crate::outcome::{Check, ModelId};
use crate::rig::conformance::{CaseResult, CASES};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// One engine's run: its id, the routine's wall time [s], and its cases or why its rig failed.
type EngineRun = (ModelId, f64, Result<Vec<CaseResult>, String>);

#[derive(Serialize)]
struct EngineReport<'a> {
    engine: &'static str,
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
}

/// Runs the routine on `engines` (every engine built in when empty) and prints the table, as
/// Markdown with `markdown`; `report`: the same as JSON. Exit status 0 when every engine passes
/// every case, 1 when a case fails, 3 when a rig blew up, 4 when the report cannot be written.
pub fn run(engines: &[ModelId], markdown: bool, report: Option<&Path>) -> Result<u8, CliError> {
    let engines = if engines.is_empty() { models::engines() } else { engines.to_vec() };
    let mut runs: Vec<EngineRun> = Vec::new();
    for id in engines {
        let Some(routine) = models::conformance(id) else {
            return Err(CliError::Usage(format!(
                "--engines: {id} simulates no rig; the engines are {}",
                models::engines().iter().map(|e| e.name()).collect::<Vec<_>>().join(", ")
            )));
        };
        let started = Instant::now();
        let result = routine().map_err(|e| e.to_string());
        runs.push((id, started.elapsed().as_secs_f64(), result));
    }
    print!("{}", table(&runs, markdown));
    let failed = runs.iter().any(|(_, _, r)| r.is_err());
    let passed =
        runs.iter().all(|(_, _, r)| r.as_ref().is_ok_and(|cases| cases.iter().all(CaseResult::passed)));
    if let Some(path) = report {
        let reports: Vec<EngineReport> = runs
            .iter()
            .map(|(id, seconds, result)| EngineReport {
                engine: id.name(),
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
                        })
                        .collect()
                }),
            })
            .collect();
        let written = crate::report::write_atomically(path, |out| {
            serde_json::to_writer_pretty(&mut *out, &serde_json::json!({ "engines": reports }))?;
            writeln!(out)
        });
        if let Err(e) = written {
            eprintln!(
                "janus: {}: cannot write the report: {e} (free space or fix permissions, then run again)",
                path.display()
            );
            return Ok(exit::WRITE_FAILED);
        }
    }
    Ok(if failed {
        exit::SIMULATION_FAILED
    } else if passed {
        exit::AGREE
    } else {
        exit::DISAGREE
    })
}

/// The table: a row per case, a column per engine, each cell `pass` or `FAIL` with the worst
/// check's fraction of its tolerance; then each engine's time.
fn table(runs: &[EngineRun], markdown: bool) -> String {
    let mut rows: Vec<Vec<String>> = vec![std::iter::once("case".to_string())
        .chain(runs.iter().map(|(id, ..)| id.name().to_string()))
        .collect()];
    for (k, (case, _)) in CASES.iter().enumerate() {
        let mut row = vec![case.to_string()];
        for (_, _, result) in runs {
            row.push(match result {
                Ok(cases) => {
                    let c = &cases[k];
                    format!("{} {:.3}", if c.passed() { "pass" } else { "FAIL" }, c.worst_fraction())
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
    let mut out = String::new();
    if markdown {
        for (i, row) in rows.iter().enumerate() {
            out += &format!("| {} |\n", row.join(" | "));
            if i == 0 {
                out += &format!("|{}\n", "---|".repeat(row.len()));
            }
        }
    } else {
        out +=
            "conformance (src/rig/conformance.rs): each case's worst check as a fraction of its tolerance\n";
        for row in &rows {
            out += &format!(
                "  {:<24}{}\n",
                row[0],
                row[1..].iter().map(|c| format!("{c:>14}")).collect::<String>()
            );
        }
    }
    for (id, _, result) in runs {
        if let Err(e) = result {
            out += &format!("{id}: the rig failed: {e}\n");
        }
    }
    out
}
