//! Runs the selected models on one scenario and checks each against the map, the reference:
//! regime equal, final load fraction and height difference within absolute tolerances, time
//! constant within a relative one. The verdict is `agree` only if every check passes.

mod check;
pub mod tolerance;

pub use check::{Check, Quantity, ToleranceSpec};

use crate::models::{Model, ModelFailure, ModelId, ModelRun};
use crate::observe::Observe;
use crate::scenario::LoadedScenario;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Agree,
    Disagree,
    /// A model's simulation failed; nothing was classified.
    SimulationFailed,
    /// The user stopped the run.
    Interrupted,
}

/// Everything known about one scenario after the comparison.
#[derive(Debug, Clone)]
pub struct ScenarioResult {
    pub scenario: LoadedScenario,
    pub runs: Vec<ModelRun>,
    pub checks: Vec<Check>,
    pub failure: Option<ModelFailure>,
    pub verdict: Verdict,
    /// How long each model ran [s], when the models ran here (not on replay). Printed by
    /// `validate`, kept out of reports and recordings so identical runs record identically.
    pub wall_times_s: Vec<(ModelId, f64)>,
}

/// Runs `models` on the scenario and compares each with the map (when the map ran).
pub fn compare(
    scenario: &LoadedScenario,
    models: &[Box<dyn Model>],
    observer: &mut dyn Observe,
) -> ScenarioResult {
    let mut runs: Vec<ModelRun> = Vec::with_capacity(models.len());
    let mut wall_times_s = Vec::with_capacity(models.len());
    let mut failure = None;
    for model in models {
        let started = std::time::Instant::now();
        let run = model.run(&scenario.scenario, observer);
        wall_times_s.push((model.id(), started.elapsed().as_secs_f64()));
        match run {
            Ok(run) => runs.push(run),
            Err(e) => {
                let stop = e.interrupted;
                failure = failure.or(Some(e));
                if stop {
                    break;
                }
            }
        }
    }
    ScenarioResult { wall_times_s, ..judge(scenario, runs, failure) }
}

/// The checks and the verdict for finished runs (also used to re-check a recording).
pub fn judge(
    scenario: &LoadedScenario,
    runs: Vec<ModelRun>,
    failure: Option<ModelFailure>,
) -> ScenarioResult {
    let mut checks: Vec<Check> = runs.iter().flat_map(|r| r.self_checks.iter().cloned()).collect();
    if let Some(reference) = runs.iter().find(|r| r.model == ModelId::Map) {
        for run in &runs {
            if let Some(tolerance) = tolerance::for_model(run.model, &scenario.scenario.tolerances) {
                checks.extend(check::against_reference(reference, run, tolerance));
            }
        }
    }
    let verdict = match &failure {
        Some(f) if f.interrupted => Verdict::Interrupted,
        Some(_) => Verdict::SimulationFailed,
        None if !checks.is_empty() && checks.iter().all(|c| c.pass) => Verdict::Agree,
        None => Verdict::Disagree,
    };
    ScenarioResult { scenario: scenario.clone(), runs, checks, failure, verdict, wall_times_s: Vec::new() }
}
