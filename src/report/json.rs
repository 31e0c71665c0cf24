//! The JSON report: `{"scenarios": [{"name", "file", "verdict", "models": {...}, "checks": [...],
//! "notes": [...], "failure": {...}}]}`, with `"unsettled": {"cycles_run", "cycles_needed",
//! "estimate"}` after the verdict of an unsettled scenario, models keyed by their name (`map`, `closed-form`, ...).

use super::Export;
use crate::compare::{ScenarioResult, Unsettled, Verdict};
use crate::outcome::{Check, ModelFailure, Outcome};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::{self, Write};

pub struct Json;

#[derive(Serialize)]
struct Report<'a> {
    scenarios: Vec<ScenarioReport<'a>>,
}

#[derive(Serialize)]
struct ScenarioReport<'a> {
    name: &'a str,
    file: &'a str,
    verdict: Verdict,
    #[serde(skip_serializing_if = "Option::is_none")]
    unsettled: Option<Unsettled>,
    models: BTreeMap<&'static str, &'a Outcome>,
    checks: &'a [Check],
    #[serde(skip_serializing_if = "<[String]>::is_empty")]
    notes: &'a [String],
    #[serde(skip_serializing_if = "Option::is_none")]
    failure: Option<&'a ModelFailure>,
}

impl Export for Json {
    fn export(&self, results: &[ScenarioResult], out: &mut dyn Write) -> io::Result<()> {
        let report = Report {
            scenarios: results
                .iter()
                .map(|r| ScenarioReport {
                    name: &r.scenario.scenario.name,
                    file: &r.scenario.origin,
                    verdict: r.verdict,
                    unsettled: r.unsettled,
                    models: r.runs.iter().map(|run| (run.model.name(), &run.outcome)).collect(),
                    checks: &r.checks,
                    notes: &r.notes,
                    failure: r.failure.as_ref(),
                })
                .collect(),
        };
        serde_json::to_writer_pretty(&mut *out, &report)?;
        writeln!(out)
    }
}
