//! Checks each model's finished run against the map, the reference: regime equal, final load
//! fraction and height difference within absolute tolerances, time constant within a relative
//! one. The verdict is `agree` only if every check passes. Running the models is the executor's
//! job (`crate::execute`); this step only compares.

mod against_map;
pub mod tolerance;

use crate::execute::Runs;
use crate::outcome::{Check, ModelFailure, ModelId};
use crate::scenario::{LoadedScenario, Side};
use crate::trajectory::ModelRun;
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
    /// What a reader needs to know to read the checks (for example a comparison outside the
    /// assumptions of one of the models).
    pub notes: Vec<String>,
}

/// The checks and the verdict for finished runs (also used to re-check a recording).
pub fn judge(scenario: &LoadedScenario, runs: Runs) -> ScenarioResult {
    let Runs { runs, failure, stopped } = runs;
    let tolerances = &scenario.scenario.tolerances;
    let mut checks: Vec<Check> = runs.iter().flat_map(|r| r.self_checks.iter().cloned()).collect();
    let mut notes = Vec::new();
    if let Some(reference) = runs.iter().find(|r| r.model == ModelId::Map) {
        for run in &runs {
            if let Some(tolerance) = tolerance::for_model(run.model, tolerances) {
                let why_loosened = |field: &str| tolerance::loosened(run.model, field, tolerances);
                checks.extend(against_map::checks(reference, run, tolerance, &why_loosened));
                let params = scenario.scenario.params();
                checks.extend(against_map::trajectory_checks(
                    &params,
                    reference,
                    run,
                    tolerance,
                    &why_loosened,
                ));
            }
        }
    }
    if runs.iter().any(|r| r.model == ModelId::ClosedForm) {
        notes.extend(large_wear_per_cycle_note(
            scenario,
            tolerance::for_model(ModelId::ClosedForm, tolerances),
        ));
    }
    let verdict = match &failure {
        _ if stopped => Verdict::Interrupted,
        Some(_) => Verdict::SimulationFailed,
        None if !checks.is_empty() && checks.iter().all(|c| c.pass) => Verdict::Agree,
        None => Verdict::Disagree,
    };
    ScenarioResult { scenario: scenario.clone(), runs, checks, failure, verdict, notes }
}

/// The closed forms are continuous in n (Eq. 20 onwards) while the map steps whole cycles; they
/// differ by O(Xs/2) relative, the explicit-Euler error of one cycle. When that exceeds the
/// time-constant tolerance, a failing closed-form check says more about that assumption than
/// about either model, and the report says so.
fn large_wear_per_cycle_note(
    scenario: &LoadedScenario,
    tolerance: Option<tolerance::PairTolerance>,
) -> Option<String> {
    let p = scenario.scenario.params();
    let (side, xs) = Side::BOTH
        .map(|side| (side, p.wear_potential(side)))
        .into_iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let tolerance = tolerance?.time_constant;
    (0.5 * xs > tolerance).then(|| {
        format!(
            "Xs = {xs:.3e} (block {}) is not small: the closed forms treat wear per cycle as \
             infinitesimal (Eqs. 20-24), the map takes whole cycles, so they differ by about \
             Xs/2 = {:.1e} relative, more than the {:.1e} closed-form tolerance",
            side.label(),
            0.5 * xs,
            tolerance
        )
    })
}
