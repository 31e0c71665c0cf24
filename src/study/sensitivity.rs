//! `janus sensitivity`: the gate's power to say "disagree" when the engine is wrong. The rapier
//! model runs under each named engine fault (`rapier_model::faults`, injected into the rig only,
//! never into the map) and the same comparison as `validate` says which checks catch it; the
//! smallest relative error in the engine's friction and in kN that the gate detects is found by
//! bisection on a log scale.

use crate::compare::{self, Verdict};
use crate::execute::{execute, Model, Runs, StopFlag};
use crate::observe::Unobserved;
use crate::rapier_model::faults::{self, EngineFaults};
use crate::rapier_model::RapierModel;
use crate::scenario::LoadedScenario;
use crate::trajectory::ModelRun;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct FaultResult {
    pub fault: String,
    /// The comparison did not agree (it disagreed, or the simulation failed).
    pub caught: bool,
    pub failed_checks: Vec<String>,
}

#[derive(Debug, Clone, Serialize)]
pub struct ScenarioSensitivity {
    pub name: String,
    /// The verdict without any fault: the study means something only if it agrees.
    pub baseline: Verdict,
    pub faults: Vec<FaultResult>,
    /// Smallest relative friction error found to make the gate disagree (within the bisection's
    /// resolution); `None` if even the largest tried passes.
    pub detectable_friction_error: Option<f64>,
    pub detectable_normal_stiffness_error: Option<f64>,
}

/// The largest and smallest relative errors tried, and the bisection steps between them (each
/// halves the log-interval: 8 steps from 1e-4 to 0.3 resolve a factor of 1.03).
const ERROR_RANGE: (f64, f64) = (1e-4, 0.3);
const BISECTION_STEPS: usize = 8;

/// The verdict and failing checks of the rig with `faults` against `map_run`.
fn judge_with(scenario: &LoadedScenario, map_run: &ModelRun, faults: EngineFaults) -> (Verdict, Vec<String>) {
    let model = RapierModel { faults, ..RapierModel::default() };
    let stop = StopFlag::new();
    let runs = match execute(&model, &scenario.scenario, &mut Unobserved, &stop) {
        Ok(rig) => Runs { runs: vec![map_run.clone(), rig], failure: None, stopped: false },
        Err(failure) => Runs { runs: vec![map_run.clone()], failure: Some(failure), stopped: false },
    };
    let result = compare::judge(scenario, runs);
    let failed = result.checks.iter().filter(|c| !c.pass).map(|c| c.name.clone()).collect::<Vec<_>>();
    let failed = match result.failure {
        Some(f) => [vec![format!("simulation failed: {f}")], failed].concat(),
        None => failed,
    };
    (result.verdict, failed)
}

/// The smallest error in ERROR_RANGE that `with_error(e)` makes the gate catch, assuming a
/// larger error is caught whenever a smaller one is.
fn smallest_caught(caught: impl Fn(f64) -> bool) -> Option<f64> {
    let (mut low, mut high) = ERROR_RANGE;
    if !caught(high) {
        return None;
    }
    if caught(low) {
        return Some(low);
    }
    for _ in 0..BISECTION_STEPS {
        let middle = (low * high).sqrt();
        if caught(middle) {
            high = middle;
        } else {
            low = middle;
        }
    }
    Some(high)
}

/// The rig under each named fault against `map_run`, on two threads, in report order.
pub fn fault_rows(
    scenario: &LoadedScenario,
    map_run: &ModelRun,
    progress: &(dyn Fn(&str) + Sync),
) -> Vec<FaultResult> {
    let named = faults::named();
    let row = |(name, f): &(&str, EngineFaults)| {
        progress(name);
        let (verdict, failed_checks) = judge_with(scenario, map_run, *f);
        FaultResult { fault: name.to_string(), caught: verdict != Verdict::Agree, failed_checks }
    };
    let (first, second) = named.split_at(named.len().div_ceil(2));
    std::thread::scope(|scope| {
        let other = scope.spawn(|| second.iter().map(row).collect::<Vec<_>>());
        let mut rows: Vec<FaultResult> = first.iter().map(row).collect();
        rows.extend(other.join().expect("the fault runs do not panic"));
        rows
    })
}

/// The map's run on the scenario, the reference every faulty rig is judged against.
pub fn reference(scenario: &LoadedScenario, map: &dyn Model) -> Result<ModelRun, String> {
    execute(map, &scenario.scenario, &mut Unobserved, &StopFlag::new()).map_err(|e| e.to_string())
}

/// Runs the study on one scenario. `map` is the reference model; `progress` hears each step.
pub fn study(
    scenario: &LoadedScenario,
    map: &dyn Model,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<ScenarioSensitivity, String> {
    let map_run = reference(scenario, map)?;
    progress("baseline");
    let (baseline, _) = judge_with(scenario, &map_run, EngineFaults::default());
    let faults = fault_rows(scenario, &map_run, progress);
    // The two bisections side by side.
    let caught_with = |faults: fn(f64) -> EngineFaults| {
        smallest_caught(|e| {
            progress(&format!("bisection at {e:.2e}"));
            judge_with(scenario, &map_run, faults(e)).0 != Verdict::Agree
        })
    };
    let (friction, stiffness) = std::thread::scope(|scope| {
        let stiffness = scope
            .spawn(|| caught_with(|e| EngineFaults { normal_stiffness_error: e, ..EngineFaults::default() }));
        let friction = caught_with(|e| EngineFaults { friction_error: e, ..EngineFaults::default() });
        (friction, stiffness.join().expect("the bisection does not panic"))
    });
    Ok(ScenarioSensitivity {
        name: scenario.scenario.name.clone(),
        baseline,
        faults,
        detectable_friction_error: friction,
        detectable_normal_stiffness_error: stiffness,
    })
}

/// The table `janus sensitivity` prints.
pub fn table(studies: &[ScenarioSensitivity]) -> String {
    let mut out = String::new();
    for s in studies {
        out += &format!("{} (without a fault: {:?})\n", s.name, s.baseline);
        out += &format!("  {:<34} {:<8} {}\n", "fault", "caught", "failed checks");
        for f in &s.faults {
            out += &format!(
                "  {:<34} {:<8} {}\n",
                f.fault,
                if f.caught { "yes" } else { "NO" },
                f.failed_checks.join(", ")
            );
        }
        let error = |e: Option<f64>| {
            e.map_or(format!("not detected up to {:.0} %", 100.0 * ERROR_RANGE.1), |e| {
                format!("{:.2} %", 100.0 * e)
            })
        };
        out += &format!("  smallest detected friction error:      {}\n", error(s.detectable_friction_error));
        out += &format!(
            "  smallest detected normal-stiffness error: {}\n\n",
            error(s.detectable_normal_stiffness_error)
        );
    }
    out
}
