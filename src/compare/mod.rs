//! Runs the selected models on one scenario and checks each against the map, the reference:
//! regime equal, final load fraction and height difference within absolute tolerances, time
//! constant within a relative one. The verdict is `agree` only if every check passes.

mod check;
pub mod tolerance;

pub use check::{Check, Quantity, ToleranceSpec};

use crate::models::{Model, ModelFailure, ModelId, ModelRun};
use crate::observe::Observe;
use crate::scenario::LoadedScenario;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Agree,
    Disagree,
    /// A model's simulation failed; nothing was classified.
    SimulationFailed,
}

/// Everything known about one scenario after the comparison.
#[derive(Debug, Clone)]
pub struct ScenarioResult {
    pub scenario: LoadedScenario,
    pub runs: Vec<ModelRun>,
    pub checks: Vec<Check>,
    pub failure: Option<ModelFailure>,
    pub verdict: Verdict,
}

/// Runs `models` on the scenario and compares each with the map (when the map ran).
pub fn compare(
    scenario: &LoadedScenario,
    models: &[Box<dyn Model>],
    observer: &mut dyn Observe,
) -> ScenarioResult {
    let mut runs: Vec<ModelRun> = Vec::with_capacity(models.len());
    let mut failure = None;
    for model in models {
        match model.run(&scenario.scenario, observer) {
            Ok(run) => runs.push(run),
            Err(e) => failure = failure.or(Some(e)),
        }
    }
    let mut checks: Vec<Check> = runs.iter().flat_map(|r| r.self_checks.iter().cloned()).collect();
    if let Some(reference) = runs.iter().find(|r| r.model == ModelId::Map) {
        for run in &runs {
            if let Some(tolerance) = tolerance::for_model(run.model, &scenario.scenario.tolerances) {
                checks.extend(check::against_reference(reference, run, tolerance));
            }
        }
    }
    let verdict = if failure.is_some() {
        Verdict::SimulationFailed
    } else if !checks.is_empty() && checks.iter().all(|c| c.pass) {
        Verdict::Agree
    } else {
        Verdict::Disagree
    };
    ScenarioResult { scenario: scenario.clone(), runs, checks, failure, verdict }
}
