//! Runs the selected models on one scenario and checks each against the map, the reference:
//! regime equal, final load fraction and height difference within absolute tolerances, time
//! constant within a relative one. The verdict is `agree` only if every check passes.

mod check;
pub mod tolerance;

pub use check::{Check, Quantity, ToleranceSpec};

use crate::models::{Model, ModelId, ModelRun};
use crate::observe::Observe;
use crate::scenario::LoadedScenario;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Agree,
    Disagree,
}

/// Everything known about one scenario after the comparison.
#[derive(Debug, Clone)]
pub struct ScenarioResult {
    pub scenario: LoadedScenario,
    pub runs: Vec<ModelRun>,
    pub checks: Vec<Check>,
    pub verdict: Verdict,
}

/// Runs `models` (which must include the map) on the scenario and compares them.
pub fn compare(
    scenario: &LoadedScenario,
    models: &[Box<dyn Model>],
    observer: &mut dyn Observe,
) -> ScenarioResult {
    let runs: Vec<ModelRun> = models
        .iter()
        .map(|m| m.run(&scenario.scenario, observer))
        .collect();
    let reference = runs
        .iter()
        .find(|r| r.model == ModelId::Map)
        .expect("the map always runs");
    let checks: Vec<Check> = runs
        .iter()
        .filter_map(|run| {
            let tolerance = tolerance::for_model(run.model, &scenario.scenario.tolerances)?;
            Some(check::against_reference(reference, run, tolerance))
        })
        .flatten()
        .collect();
    let verdict = if !checks.is_empty() && checks.iter().all(|c| c.pass) {
        Verdict::Agree
    } else {
        Verdict::Disagree
    };
    ScenarioResult {
        scenario: scenario.clone(),
        runs,
        checks,
        verdict,
    }
}
