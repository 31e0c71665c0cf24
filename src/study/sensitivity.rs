//! `janus sensitivity`: the gate's power to say "disagree" when the engine is wrong. An engine's
//! rig model runs under each named engine fault (`rig::faults`, injected through the
//! engine-neutral rig layer into the rig only, never into the map) and the same comparison as `validate` says which checks catch it; the
//! smallest relative error in the engine's friction and in kN that the gate detects is found by
//! bisection on a log scale.

use crate::compare::{self, Verdict};
use crate::execute::{execute, pool, Model, Runs, StopFlag};
use crate::observe::Unobserved;
use crate::outcome::{Check, CheckValue, ModelFailure, ToleranceSpec};
use crate::rig::faults::{self, EngineFaults};
use crate::scenario::LoadedScenario;
use crate::trajectory::ModelRun;
use serde::Serialize;

/// The engine under study: its rig model given the faults to inject (`cli::models::with_faults`).
pub type Engine<'a> = &'a (dyn Fn(EngineFaults) -> Box<dyn Model> + Sync);

#[derive(Debug, Clone, Serialize)]
pub struct FaultResult {
    pub fault: String,
    /// The comparison did not agree (it disagreed, or the simulation failed).
    pub caught: bool,
    /// Not caught, and no check of the faulty rig moved from the clean rig's value by as much as
    /// [`INERT_FRACTION`] of its tolerance: the fault does not act on this rig, so there was
    /// nothing to catch. Not a miss.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub inert: bool,
    /// How far the fault moved the checks: the largest |actual - clean actual| over what the
    /// check's tolerance allows (infinite if a check appeared, vanished or changed its regime).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub effect: Option<f64>,
    pub failed_checks: Vec<String>,
}

impl FaultResult {
    /// Caught, or inert (nothing to catch): what the study asks of every fault.
    pub fn answered(&self) -> bool {
        self.caught || self.inert
    }
}

/// Why the study could not run: the reference map itself failed (a simulation failure, exit 3).
#[derive(Debug, Clone, thiserror::Error)]
#[error("{origin}: the map, the reference of the study, failed: {failure}")]
pub struct SensitivityError {
    pub origin: String,
    pub failure: ModelFailure,
}

#[derive(Debug, Clone, Serialize)]
pub struct ScenarioSensitivity {
    pub name: String,
    /// The engine studied (its model's name).
    pub engine: String,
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

/// The engine's rig with `faults` against `map_run`: the verdict, the failing checks' names,
/// every check.
fn judge_with(
    scenario: &LoadedScenario,
    map_run: &ModelRun,
    engine: Engine,
    faults: EngineFaults,
) -> (Verdict, Vec<String>, Vec<Check>) {
    let model = engine(faults);
    let stop = StopFlag::new();
    let runs = match execute(model.as_ref(), &scenario.scenario, &mut Unobserved, &stop) {
        Ok(rig) => Runs {
            runs: vec![map_run.clone(), rig],
            failure: None,
            stopped: false,
            not_applicable: Vec::new(),
        },
        Err(failure) => Runs {
            runs: vec![map_run.clone()],
            failure: Some(failure),
            stopped: false,
            not_applicable: Vec::new(),
        },
    };
    let result = compare::judge(scenario, runs);
    let failed = result.checks.iter().filter(|c| !c.pass).map(|c| c.name.clone()).collect::<Vec<_>>();
    let failed = match result.failure {
        Some(f) => [vec![format!("simulation failed: {f}")], failed].concat(),
        None => failed,
    };
    (result.verdict, failed, result.checks)
}

/// The clean rig against `map_run`: its verdict and checks, what each fault is measured against.
pub fn baseline(scenario: &LoadedScenario, map_run: &ModelRun, engine: Engine) -> (Verdict, Vec<Check>) {
    let (verdict, _, checks) = judge_with(scenario, map_run, engine, EngineFaults::default());
    (verdict, checks)
}

/// A fault is inert when it moves no check by as much as this fraction of its tolerance: a
/// thousand times below what the gate allows, no check can, or should, see it.
/// `wear_through_set_shape` moves its checks by 7.7e-9 (table1) and 3.3e-5 (steady_wear) of their
/// tolerances (docs/sensitivity.md).
pub const INERT_FRACTION: f64 = 1e-3;

/// The largest move of a check from `clean` to `faulty`, in units of what its tolerance allows.
fn effect(faulty: &[Check], clean: &[Check]) -> f64 {
    if faulty.len() != clean.len() {
        return f64::INFINITY;
    }
    faulty.iter().zip(clean).fold(0.0, |worst, (f, c)| {
        let moved = match (f.name == c.name, f.expected, f.actual, c.actual) {
            (true, CheckValue::Number(expected), CheckValue::Number(a), CheckValue::Number(b)) => {
                let allowed = match f.tolerance {
                    ToleranceSpec::Absolute(t) => t,
                    ToleranceSpec::Relative(t) => t * expected.abs(),
                    ToleranceSpec::Equal | ToleranceSpec::UpperBound => 0.0,
                };
                if a == b {
                    0.0
                } else {
                    (a - b).abs() / allowed
                }
            }
            (true, _, a, b) if a == b => 0.0,
            _ => f64::INFINITY,
        };
        worst.max(moved)
    })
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

/// The rig under each named fault against `map_run`, on two threads, in report order; `clean` is
/// the checks of the rig without a fault ([`baseline`]), to tell an inert fault from a missed one.
pub fn fault_rows(
    scenario: &LoadedScenario,
    map_run: &ModelRun,
    engine: Engine,
    clean: Option<&[Check]>,
    progress: &(dyn Fn(&str) + Sync),
) -> Vec<FaultResult> {
    let named = faults::named();
    pool::map_in_order(2, &named, |(name, f)| {
        progress(name);
        let (verdict, failed_checks, checks) = judge_with(scenario, map_run, engine, *f);
        let caught = verdict != Verdict::Agree;
        let effect = clean.map(|clean| effect(&checks, clean));
        let inert = !caught && effect.is_some_and(|e| e <= INERT_FRACTION);
        FaultResult { fault: name.to_string(), caught, inert, effect, failed_checks }
    })
}

/// The map's run on the scenario, the reference every faulty rig is judged against.
pub fn reference(scenario: &LoadedScenario, map: &dyn Model) -> Result<ModelRun, SensitivityError> {
    execute(map, &scenario.scenario, &mut Unobserved, &StopFlag::new())
        .map_err(|failure| SensitivityError { origin: scenario.origin.clone(), failure })
}

/// Runs the study of `engine` on one scenario. `map` is the reference model; `progress` hears
/// each step.
pub fn study(
    scenario: &LoadedScenario,
    map: &dyn Model,
    engine: Engine,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<ScenarioSensitivity, SensitivityError> {
    let map_run = reference(scenario, map)?;
    progress("baseline");
    let (verdict, clean) = baseline(scenario, &map_run, engine);
    let faults = fault_rows(scenario, &map_run, engine, Some(&clean), progress);
    // The two bisections side by side.
    let caught_with = |faults: fn(f64) -> EngineFaults| {
        smallest_caught(|e| {
            progress(&format!("bisection at {e:.2e}"));
            judge_with(scenario, &map_run, engine, faults(e)).0 != Verdict::Agree
        })
    };
    // The two bisections side by side.
    let (friction, stiffness) = rayon::join(
        || caught_with(|e| EngineFaults { friction_error: e, ..EngineFaults::default() }),
        || caught_with(|e| EngineFaults { normal_stiffness_error: e, ..EngineFaults::default() }),
    );
    Ok(ScenarioSensitivity {
        name: scenario.scenario.name.clone(),
        engine: engine(EngineFaults::default()).id().name().to_string(),
        baseline: verdict,
        faults,
        detectable_friction_error: friction,
        detectable_normal_stiffness_error: stiffness,
    })
}

/// The table `janus sensitivity` prints.
pub fn table(studies: &[ScenarioSensitivity]) -> String {
    let mut out = String::new();
    for s in studies {
        out += &format!("{} on {} (without a fault: {:?})\n", s.name, s.engine, s.baseline);
        out += &format!("  {:<34} {:<8} {}\n", "fault", "caught", "failed checks");
        for f in &s.faults {
            out += &format!(
                "  {:<34} {:<8} {}\n",
                f.fault,
                match (f.caught, f.inert) {
                    (true, _) => "yes",
                    (false, true) => "inert",
                    (false, false) => "NO",
                },
                if f.inert {
                    format!(
                        "moves no check by more than {:.1e} of its tolerance (inert below \
                         {INERT_FRACTION:e}): it does not act on this rig",
                        f.effect.unwrap_or(0.0)
                    )
                } else {
                    f.failed_checks.join(", ")
                }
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
