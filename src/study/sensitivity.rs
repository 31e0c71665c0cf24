//! `janus sensitivity`: the gate's power to say "disagree" when the engine is wrong. The rapier
//! model runs under each named engine fault (`rapier_model::faults`, injected into the rig only,
//! never into the map) and the same comparison as `validate` says which checks catch it; the
//! smallest relative error in the engine's friction and in kN that the gate detects is found by
//! bisection on a log scale.

use crate::compare::{self, Verdict};
use crate::execute::{execute, pool, Model, Runs, StopFlag};
use crate::observe::Unobserved;
use crate::outcome::ModelFailure;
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
    /// Not caught, and the faulty rig's run differs from the clean one by less than
    /// [`INERT_FRACTION`] of the rig's own dH error bound: the fault does not act on this rig, so
    /// there was nothing to catch. Not a miss.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub inert: bool,
    /// The largest difference of dH or of FN_a/FT between the faulty and the clean run at their
    /// common samples (infinite if they sampled different cycles).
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

/// The rig with `faults` against `map_run`: the verdict, the failing checks, and the rig's run.
fn judge_with(
    scenario: &LoadedScenario,
    map_run: &ModelRun,
    faults: EngineFaults,
) -> (Verdict, Vec<String>, Option<ModelRun>) {
    let model = RapierModel { faults, ..RapierModel::default() };
    let stop = StopFlag::new();
    let (runs, rig) = match execute(&model, &scenario.scenario, &mut Unobserved, &stop) {
        Ok(rig) => {
            (Runs { runs: vec![map_run.clone(), rig.clone()], failure: None, stopped: false }, Some(rig))
        }
        Err(failure) => (Runs { runs: vec![map_run.clone()], failure: Some(failure), stopped: false }, None),
    };
    let result = compare::judge(scenario, runs);
    let failed = result.checks.iter().filter(|c| !c.pass).map(|c| c.name.clone()).collect::<Vec<_>>();
    let failed = match result.failure {
        Some(f) => [vec![format!("simulation failed: {f}")], failed].concat(),
        None => failed,
    };
    (result.verdict, failed, rig)
}

/// A fault is inert when it moves the run by less than this fraction of the rig's own dH error
/// bound (`rapier_model`: jump estimate plus 1e-3 of the signal): a thousand times below what
/// the rig itself resolves, no check can, or should, see it. `wear_through_set_shape` moves
/// table1's dH by 1.5e-10 against a bound of 1.8e-3.
pub const INERT_FRACTION: f64 = 1e-3;

/// The largest |dH| or |FN_a/FT| difference between two runs at their samples; infinite when they
/// sampled different cycles.
fn effect(faulty: &ModelRun, clean: &ModelRun) -> f64 {
    let (Some(a), Some(b)) = (&faulty.trajectory, &clean.trajectory) else { return f64::INFINITY };
    if a.samples().len() != b.samples().len() {
        return f64::INFINITY;
    }
    a.samples().iter().zip(b.samples()).fold(0.0, |worst, (x, y)| {
        if x.cycle != y.cycle {
            return f64::INFINITY;
        }
        let moved = (x.height_difference - y.height_difference)
            .abs()
            .max((x.load_fraction_a - y.load_fraction_a).abs());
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
/// the rig's run without a fault, to tell an inert fault from a missed one.
pub fn fault_rows(
    scenario: &LoadedScenario,
    map_run: &ModelRun,
    clean: Option<&ModelRun>,
    progress: &(dyn Fn(&str) + Sync),
) -> Vec<FaultResult> {
    let named = faults::named();
    pool::map_in_order(2, &named, |(name, f)| {
        progress(name);
        let (verdict, failed_checks, rig) = judge_with(scenario, map_run, *f);
        let caught = verdict != Verdict::Agree;
        let effect = rig.as_ref().zip(clean).map(|(rig, clean)| effect(rig, clean));
        let bound = clean.and_then(|c| c.trajectory.as_ref()).map_or(0.0, |t| t.height_difference_resolution);
        let inert = !caught && effect.is_some_and(|e| e <= INERT_FRACTION * bound);
        FaultResult { fault: name.to_string(), caught, inert, effect, failed_checks }
    })
}

/// The map's run on the scenario, the reference every faulty rig is judged against.
pub fn reference(scenario: &LoadedScenario, map: &dyn Model) -> Result<ModelRun, SensitivityError> {
    execute(map, &scenario.scenario, &mut Unobserved, &StopFlag::new())
        .map_err(|failure| SensitivityError { origin: scenario.origin.clone(), failure })
}

/// Runs the study on one scenario. `map` is the reference model; `progress` hears each step.
pub fn study(
    scenario: &LoadedScenario,
    map: &dyn Model,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<ScenarioSensitivity, SensitivityError> {
    let map_run = reference(scenario, map)?;
    progress("baseline");
    let (baseline, _, clean) = judge_with(scenario, &map_run, EngineFaults::default());
    let faults = fault_rows(scenario, &map_run, clean.as_ref(), progress);
    // The two bisections side by side.
    let caught_with = |faults: fn(f64) -> EngineFaults| {
        smallest_caught(|e| {
            progress(&format!("bisection at {e:.2e}"));
            judge_with(scenario, &map_run, faults(e)).0 != Verdict::Agree
        })
    };
    // The two bisections side by side.
    let (friction, stiffness) = rayon::join(
        || caught_with(|e| EngineFaults { friction_error: e, ..EngineFaults::default() }),
        || caught_with(|e| EngineFaults { normal_stiffness_error: e, ..EngineFaults::default() }),
    );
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
                match (f.caught, f.inert) {
                    (true, _) => "yes",
                    (false, true) => "inert",
                    (false, false) => "NO",
                },
                if f.inert {
                    format!(
                        "moves the run by {:.1e} at most, below {INERT_FRACTION:e} of the rig's own dH \
                         error bound: it does not act on this rig",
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
