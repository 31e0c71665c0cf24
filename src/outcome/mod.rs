//! The vocabulary every step shares: which model ran, what it concluded about the run, and how a
//! check of it came out. It imports nothing of the crate (`tests/architecture.rs` keeps it so),
//! so every step can use it without pulling in another step.

mod check;
mod model_id;

pub use check::{Check, CheckValue, ToleranceSpec, Unresolved};
pub use model_id::{invalid_name, model_rgb, ExternalName, ModelId};

use serde::{Deserialize, Serialize};
use std::fmt;

/// Which terminal state a run reached (paper Sect. 2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// Both blocks keep wearing at a fixed load split.
    SteadyWear,
    /// Wear has stopped: one block sticks under the load, the other carries none (N blocks:
    /// every carrying block sticks, every other carries nothing).
    ZeroWear,
    /// The load split is fixed and the blocks wear at different rates for ever, so their heights
    /// part without bound (a free-hinged pair: COUPLINGS.md, coupling 2).
    UnboundedWear,
    /// The run had not settled when it ended; it names no terminal state.
    Undecided,
}

impl fmt::Display for Regime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Regime::SteadyWear => "steady_wear",
            Regime::ZeroWear => "zero_wear",
            Regime::UnboundedWear => "unbounded_wear",
            Regime::Undecided => "undecided",
        })
    }
}

/// How a run nears its terminal state (`trajectory::outcome` fits it on the run's last fifth).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Approach {
    /// The distance still to go shrinks by a fixed factor per cycle: the terminal state has a
    /// nonzero linear rate.
    Geometric,
    /// The distance shrinks as a power of the cycle count: on the criterion the linear rate
    /// vanishes and eps(n) = eps0 / (1 + G eps0 n) (docs/errata.md, "On the criterion").
    Algebraic,
}

impl fmt::Display for Approach {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Approach::Geometric => "geometric",
            Approach::Algebraic => "algebraic",
        })
    }
}

/// Whether a steady-wear fixed point attracts (a small height difference dies out) or repels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stability {
    Stable,
    Unstable,
}

impl Stability {
    /// From g, the growth of a small height-difference perturbation per cycle (the map's
    /// derivative at the fixed point minus one): the perturbation is multiplied by 1 + g each
    /// cycle, so the fixed point attracts only for -2 < g <= 0 (below -2 it overshoots further
    /// each cycle).
    pub fn of_growth_rate(growth_rate_per_cycle: f64) -> Stability {
        if !(-2.0..=0.0).contains(&growth_rate_per_cycle) {
            Stability::Unstable
        } else {
            Stability::Stable
        }
    }
}

impl fmt::Display for Stability {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stability::Stable => "stable",
            Stability::Unstable => "unstable",
        })
    }
}

/// How a run ended: it ran all its cycles, or the user stopped it (not a failure: its samples up
/// to then are kept and reported).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    #[default]
    Completed,
    /// Stopped by a signal (Ctrl-C, SIGTERM, SIGHUP) before its last cycle.
    Interrupted,
}

impl Termination {
    pub fn is_completed(&self) -> bool {
        *self == Termination::Completed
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
    /// First cycle count at which |dH - dH(0)| reaches (1 - 1/e) of its final value; `None` when
    /// dH did not change by more than the model resolves, when the run had not settled, and for
    /// unbounded wear (whose change has no final value).
    pub time_constant_cycles: Option<f64>,
    /// First cycle at which one block carries at least 90 % of the load (max(FN_a, FN_b)/FT >=
    /// 0.9); `None` if that never happened (or for a model without a trajectory).
    #[serde(default)]
    pub runaway_cycles: Option<u64>,
    /// Cycles the values refer to; `None` for an n -> infinity closed form.
    pub cycles: Option<u64>,
    /// For steady wear: whether the fixed point the run sits on attracts or repels.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stability: Option<Stability>,
    /// For steady wear: growth of a small height-difference perturbation per cycle at the fixed
    /// point, from the map's derivative there (d(dH_{n+1})/d(dH_n) - 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub growth_rate_per_cycle: Option<f64>,
    /// For an undecided run: estimated further cycles to settle, when the approach to the terminal
    /// state is already geometric; `None` when no estimate can be made yet.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub more_cycles_needed: Option<u64>,
    /// How the run nears its terminal state, where its decay could be fitted; for a closed form
    /// on the criterion, `algebraic` (with [`Outcome::algebraic_rate_per_cycle`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub approach: Option<Approach>,
    /// Closed forms on the criterion: G of the algebraic approach |dH - dH*| = eps0 / (1 + G eps0
    /// n), per cycle (dH dimensionless, Eq. 9).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub algebraic_rate_per_cycle: Option<f64>,
    /// Unbounded wear: how fast the height spread grows, dH per cycle (its time constant is not
    /// defined).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread_growth_per_cycle: Option<f64>,
    /// What a simulated run cost and how far cycle jumping may have taken it off course.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub statistics: Option<RunStatistics>,
    /// For a rig: the engine release it ran on ("rapier3d-f64 0.36.1", "MuJoCo 3.17.0 (mujoco-rs
    /// ...)"), so that a result is tied to a release.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_version: Option<String>,
    /// For the map with `exact: false`: its steps and their estimated error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub macro_steps: Option<MacroStepStatistics>,
    #[serde(default, skip_serializing_if = "Termination::is_completed")]
    pub termination: Termination,
    /// Each block's end state, in the scenario's order (the pair's too: a, then b).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub blocks: Vec<BlockOutcome>,
    /// How many carry at least [`LIFT_OFF_LOAD_FRACTION`] of the load at the end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carrying_blocks: Option<usize>,
    /// How many still wear at the end (at least [`LIFT_OFF_LOAD_FRACTION`] of the run's
    /// largest wear per cycle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wearing_blocks: Option<usize>,
    /// N blocks, closed form of a zero-wear end: the most blocks that can stick together under
    /// the load (sum over C of kL L / mu <= FT, docs/couplings.md); which set the wear picks is
    /// not a closed form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carrying_bound: Option<usize>,
}

/// A block carries no load once FN / FT is below this (the lift-off threshold of issue 14).
pub const LIFT_OFF_LOAD_FRACTION: f64 = 1e-6;

/// One block's end state in an N-block outcome. Heights dimensionless (H = kN h / FT, the rig's
/// kN, Eq. 9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BlockOutcome {
    pub name: String,
    /// FN / FT at the end.
    pub final_load_fraction: Option<f64>,
    /// H at the end; `None` for a closed form (only differences of heights are fixed there).
    pub final_height: Option<f64>,
    /// dH per cycle in the last stroke.
    pub final_wear_per_cycle: Option<f64>,
    /// Carries load and does not slip in the last stroke.
    pub sticking: Option<bool>,
    /// First cycle from which the block carries less than [`LIFT_OFF_LOAD_FRACTION`] of the load
    /// (the first such sample of the run's last stretch below it); `None` if it never does.
    pub lift_off_cycle: Option<u64>,
}

impl Outcome {
    /// An outcome with only the terminal state known; the optional parts empty.
    pub fn new(regime: Regime) -> Outcome {
        Outcome {
            regime,
            final_height_difference: None,
            final_load_fraction_a: None,
            time_constant_cycles: None,
            runaway_cycles: None,
            cycles: None,
            stability: None,
            growth_rate_per_cycle: None,
            more_cycles_needed: None,
            approach: None,
            algebraic_rate_per_cycle: None,
            spread_growth_per_cycle: None,
            statistics: None,
            engine_version: None,
            macro_steps: None,
            termination: Termination::Completed,
            blocks: Vec::new(),
            carrying_blocks: None,
            wearing_blocks: None,
            carrying_bound: None,
        }
    }

    /// Records the stability of the steady-wear fixed point; ignored for other regimes.
    pub fn set_fixed_point_growth_rate(&mut self, growth_rate_per_cycle: Option<f64>) {
        if self.regime != Regime::SteadyWear {
            return;
        }
        self.growth_rate_per_cycle = growth_rate_per_cycle;
        self.stability = growth_rate_per_cycle.map(Stability::of_growth_rate);
    }
}

/// What the map's macro steps (`exact: false`) cost and how far they may have taken the run off
/// the exact map.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MacroStepStatistics {
    pub macro_steps: u64,
    /// Cycles run exactly, one by one, where no macro step fitted.
    pub exact_cycles: u64,
    /// Sum of the accepted steps' error estimates, in dH.
    pub estimated_error: f64,
}

impl MacroStepStatistics {
    /// Macro steps plus exact cycles: the work, in steps, against the run's cycles.
    pub fn steps(&self) -> u64 {
        self.macro_steps + self.exact_cycles
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunStatistics {
    pub strokes_simulated: u64,
    pub physics_steps: u64,
    /// Cycle jumping's error bound in dH: the systematic part plus the statistical part.
    pub estimated_jump_error: f64,
    /// Its systematic part: the sum of the local (curvature) estimates, in dH (`rig::jump`).
    #[serde(default)]
    pub systematic_jump_error: f64,
    /// Its statistical part: three standard deviations of the jumped cycles' scatter, in dH.
    #[serde(default)]
    pub statistical_jump_error: f64,
    /// The per-stroke scatter of the blocks' wear per cycle, relative to the largest block's
    /// mean wear per cycle, pooled over the windows of single-cycle strokes the run averaged and
    /// the strokes repeated at its final state (`rig::jump`). Recordings written before it read
    /// zero.
    #[serde(default)]
    pub relative_wear_scatter: f64,
}

/// A model run that could not finish because its simulation blew up. It is reported, never
/// classified. (A run the user stopped is not a failure: see [`Termination`].)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[error("{model} failed at cycle {cycle}: {reason}")]
pub struct ModelFailure {
    pub model: ModelId,
    pub cycle: u64,
    pub reason: String,
}
