//! The models the comparator runs on one scenario, behind one trait. Each turns a scenario into
//! an [`Outcome`] (and, if it iterates cycles, a [`Trajectory`] the outcome was read from).

use crate::compare::Check;
use crate::observe::Observe;
use crate::scenario::Scenario;
use crate::trajectory::Trajectory;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Which terminal state a run reached (paper Sect. 2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// Both blocks keep wearing at a fixed load split.
    SteadyWear,
    /// Wear has stopped: one block sticks under the load, the other carries none.
    ZeroWear,
    /// The run had not settled when it ended; it names no terminal state.
    Undecided,
}

impl fmt::Display for Regime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Regime::SteadyWear => "steady_wear",
            Regime::ZeroWear => "zero_wear",
            Regime::Undecided => "undecided",
        })
    }
}

/// What a model says about one scenario. Heights are dimensionless (Eq. 9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    pub regime: Regime,
    /// H_a - H_b at the end of the run (or as n -> infinity for a closed form without n).
    pub final_height_difference: Option<f64>,
    /// FN_a / FT at the end of the run.
    pub final_load_fraction_a: Option<f64>,
    /// First cycle count at which |dH - dH(0)| reaches (1 - 1/e) of its final value.
    pub time_constant_cycles: Option<f64>,
    /// Cycles the values refer to; `None` for an n -> infinity closed form.
    pub cycles: Option<u64>,
    /// For an undecided run: estimated further cycles to settle, when the approach to the terminal
    /// state is already geometric; `None` when no estimate can be made yet.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub more_cycles_needed: Option<u64>,
    /// What a simulated run cost and how far cycle jumping may have taken it off course.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub statistics: Option<RunStatistics>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunStatistics {
    pub strokes_simulated: u64,
    pub physics_steps: u64,
    /// Sum of the cycle-jumping local error estimates, in dH.
    pub estimated_jump_error: f64,
}

/// A model run that could not finish: a simulation that blew up, or the user's Ctrl-C. It is
/// reported, never classified.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[error("{} {} at cycle {cycle}: {reason}", model.name(), if *interrupted { "stopped" } else { "failed" })]
pub struct ModelFailure {
    pub model: ModelId,
    pub cycle: u64,
    pub reason: String,
    /// Stopped by the user rather than failed.
    pub interrupted: bool,
}

impl ModelFailure {
    pub fn simulation(model: ModelId, cycle: u64, reason: String) -> ModelFailure {
        ModelFailure { model, cycle, reason, interrupted: false }
    }

    pub fn interrupted(model: ModelId, cycle: u64) -> ModelFailure {
        ModelFailure { model, cycle, reason: "interrupted (Ctrl-C)".into(), interrupted: true }
    }
}

/// The models `janus validate` knows.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, clap::ValueEnum, Serialize, Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum ModelId {
    /// The iterated per-cycle map (Eqs. 1–12): the reference every other model is checked against.
    Map,
    /// The closed forms: terminal-state criterion and steady split (Sect. 2.3), Eqs. 23–24.
    ClosedForm,
    /// The rig built in rapier3d with an Archard wear hook.
    Rapier,
}

impl ModelId {
    pub const ALL: [ModelId; 3] = [ModelId::Map, ModelId::ClosedForm, ModelId::Rapier];

    /// Name on the command line and in tables.
    pub fn name(self) -> &'static str {
        match self {
            ModelId::Map => "map",
            ModelId::ClosedForm => "closed-form",
            ModelId::Rapier => "rapier",
        }
    }

    /// Key in the JSON report.
    pub fn key(self) -> &'static str {
        match self {
            ModelId::Map => "map",
            ModelId::ClosedForm => "closed_form",
            ModelId::Rapier => "rapier",
        }
    }

    pub fn model(self) -> Box<dyn Model> {
        match self {
            ModelId::Map => Box::new(crate::analytic::map_model::IteratedMap),
            ModelId::ClosedForm => Box::new(crate::analytic::closed_form::ClosedForm),
            ModelId::Rapier => Box::new(crate::rapier_model::RapierRig),
        }
    }
}

/// One model's result on one scenario.
#[derive(Debug, Clone)]
pub struct ModelRun {
    pub model: ModelId,
    pub outcome: Outcome,
    pub trajectory: Option<Trajectory>,
    /// The model's checks of itself (the rapier rig's engine configuration), part of the verdict.
    pub self_checks: Vec<Check>,
}

pub trait Model {
    fn id(&self) -> ModelId;
    /// Runs the scenario; `observer` sees the trajectory as it is recorded.
    fn run(&self, scenario: &Scenario, observer: &mut dyn Observe) -> Result<ModelRun, ModelFailure>;
}
