//! Scenario files: the user-facing contract, written in RON.
//!
//! A scenario names the rig (paper Table 1 quantities), the two blocks and the run length. Field
//! names in the file are short (`total_load`); the Rust names carry the unit (`total_load_n`).
//! [`load`] parses and validates a file and reports errors with file, line, column or field.

mod error;
mod params;
mod validate;

pub use error::{Problem, ScenarioError};
pub use params::{BlockParams, Params, Side};

use crate::outcome::ModelId;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The paper's Table 1 scenario, built into the binary (the same text as `scenarios/table1.ron`).
pub const TABLE1_RON: &str = include_str!("../../scenarios/table1.ron");
/// Where the built-in Table 1 scenario claims to come from, for reports.
pub const TABLE1_ORIGIN: &str = "<built-in scenarios/table1.ron>";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short identifier; used in reports and to name recordings, so limited to `[A-Za-z0-9_.-]`.
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub rig: Rig,
    pub a: Block,
    pub b: Block,
    /// Number of slider strokes to simulate (one stroke = one cycle), or `Settle(max: N)`.
    pub cycles: Cycles,
    /// `false`: the map takes error-controlled steps of many cycles, within 1e-6 in dH of
    /// running every cycle (`analytic::macro_steps`). Every cycle by default.
    #[serde(default = "every_cycle", skip_serializing_if = "is_every_cycle")]
    pub exact: bool,
    /// Overrides of the comparator's default tolerances.
    #[serde(default)]
    pub tolerances: Tolerances,
    /// Overrides of the rapier rig's defaults (`rapier_model::RapierSettings`).
    #[serde(default)]
    pub rapier: RapierOverrides,
}

/// How long a run is: a fixed number of cycles (`cycles: 100000`), or `cycles: Settle(max: N)`:
/// the map runs until its regime is decided or N cycles pass, and the other models then run for
/// the cycles the map needed (`execute::run_models`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Cycles {
    Fixed(u64),
    Settle(Settle),
}

/// `Settle(max: N)`: see [`Cycles::Settle`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename = "Settle", deny_unknown_fields)]
pub struct Settle {
    pub max: u64,
}

impl Cycles {
    /// The cycles to run: the fixed count, or the most a settling run may take.
    pub fn count(self) -> u64 {
        match self {
            Cycles::Fixed(n) | Cycles::Settle(Settle { max: n }) => n,
        }
    }

    pub fn settles(self) -> bool {
        matches!(self, Cycles::Settle(_))
    }
}

impl From<u64> for Cycles {
    fn from(cycles: u64) -> Cycles {
        Cycles::Fixed(cycles)
    }
}

fn every_cycle() -> bool {
    true
}

fn is_every_cycle(exact: &bool) -> bool {
    *exact
}

/// The shared rig (paper Fig. 1, Table 1). Units: N, mm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rig {
    /// FT, total normal load on the pair [N].
    #[serde(rename = "total_load")]
    pub total_load_n: f64,
    /// kN, normal spring stiffness of each block [N/mm] (a block may override it).
    #[serde(rename = "normal_stiffness")]
    pub normal_stiffness_n_per_mm: f64,
    /// kL, lateral spring stiffness of each block [N/mm] (a block may override it).
    #[serde(rename = "lateral_stiffness")]
    pub lateral_stiffness_n_per_mm: f64,
    /// L, slider displacement per cycle [mm].
    #[serde(rename = "stroke")]
    pub stroke_mm: f64,
    /// A, nominal contact area of each block [mm^2].
    #[serde(rename = "contact_area")]
    pub contact_area_mm2: f64,
    /// K, Archard wear rate [mm^3/(N mm)] (a block may override it).
    #[serde(rename = "wear_rate")]
    pub wear_rate_mm3_per_n_mm: f64,
}

/// One block; every field but `friction` is an optional per-block override.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Block {
    /// mu, friction coefficient against the slider.
    pub friction: f64,
    #[serde(rename = "normal_stiffness", default)]
    pub normal_stiffness_n_per_mm: Option<f64>,
    #[serde(rename = "lateral_stiffness", default)]
    pub lateral_stiffness_n_per_mm: Option<f64>,
    #[serde(rename = "wear_rate", default)]
    pub wear_rate_mm3_per_n_mm: Option<f64>,
    /// Undeformed-length excess of this block over nominal [mm]: a positive offset compresses its
    /// normal spring further, so the block starts with more than half the load.
    #[serde(rename = "height_offset", default)]
    pub height_offset_mm: f64,
    /// The block never slips and never wears (paper Sect. 2.4).
    #[serde(default)]
    pub constrained: bool,
}

/// Per-comparison tolerance overrides; absent values take the documented defaults
/// (see `compare::tolerance`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tolerances {
    /// closed forms vs the iterated map.
    pub closed_form: ToleranceOverrides,
    /// the rapier rig (f64) vs the iterated map.
    pub rapier: ToleranceOverrides,
    /// the rapier rig in f32 vs the iterated map.
    pub rapier_f32: ToleranceOverrides,
}

impl Tolerances {
    /// The override block of `model` (the field `ModelInfo::tolerance_block` names); `None` for
    /// the map, the reference.
    pub fn block(&self, model: ModelId) -> Option<&ToleranceOverrides> {
        match model {
            ModelId::Map => None,
            ModelId::ClosedForm => Some(&self.closed_form),
            ModelId::Rapier => Some(&self.rapier),
            ModelId::RapierF32 => Some(&self.rapier_f32),
        }
    }
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ToleranceOverrides {
    /// Absolute tolerance on the final load fraction FN_a/FT.
    pub load_fraction: Option<f64>,
    /// Absolute tolerance on the final dimensionless height difference H_a - H_b.
    pub height_difference: Option<f64>,
    /// Relative tolerance on the time constant.
    pub time_constant: Option<f64>,
    /// Absolute tolerance on dH along the whole trajectory (models with a trajectory).
    pub trajectory_height_difference: Option<f64>,
    /// Relative tolerance on each block's first-stroke wear per cycle.
    pub first_stroke_wear: Option<f64>,
    /// Relative tolerance on the runaway cycle.
    pub runaway_cycles: Option<f64>,
    /// The dH checks of a model with a trajectory allow at most this fraction of the map's dH change.
    pub height_difference_signal_fraction: Option<f64>,
    /// Why a tolerance in this block is looser than its default; required for loosening
    /// (`compare::tolerance`), shown on every loosened check.
    pub reason: Option<String>,
}

impl ToleranceOverrides {
    /// Every overridable tolerance as (field name, value if set): the one list the range rules,
    /// the loosening rule and the comparator read.
    pub fn values(&self) -> [(&'static str, Option<f64>); 7] {
        [
            ("load_fraction", self.load_fraction),
            ("height_difference", self.height_difference),
            ("time_constant", self.time_constant),
            ("trajectory_height_difference", self.trajectory_height_difference),
            ("first_stroke_wear", self.first_stroke_wear),
            ("runaway_cycles", self.runaway_cycles),
            ("height_difference_signal_fraction", self.height_difference_signal_fraction),
        ]
    }
}

/// The rapier rig's defaults that the scenario's range rules need (the rest, and what each was
/// measured to do, are in `rapier_model::settings`, which takes these from here).
pub mod rapier_defaults {
    /// Physics step [s].
    pub const TIMESTEP_S: f64 = 5e-4;
    /// One stroke [s].
    pub const STROKE_DURATION_S: f64 = 0.5;
    /// Steps at rest after each stroke and wear update.
    pub const SETTLE_STEPS: u64 = 150;
    /// The estimated dH error cycle jumping may accumulate over a run.
    pub const JUMP_ERROR_BUDGET: f64 = 2e-3;
}

/// How the rapier rig is run; absent values take `RapierSettings::default()`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Rapier", deny_unknown_fields, default)]
pub struct RapierOverrides {
    /// Physics step [s].
    pub timestep: Option<f64>,
    /// Duration of one stroke [s].
    pub stroke_duration: Option<f64>,
    /// Mass of each block [kg].
    pub block_mass: Option<f64>,
    /// Mass of the load platen [kg].
    pub platen_mass: Option<f64>,
    /// Natural frequency of the contacts [Hz].
    pub contact_frequency: Option<f64>,
    pub solver_iterations: Option<usize>,
    /// Steps at rest after each stroke and wear update.
    pub settle_steps: Option<u64>,
    /// Estimated dH error cycle jumping may accumulate over the run; 0 simulates every stroke.
    pub jump_error_budget: Option<f64>,
}

/// A scenario together with where it came from (a path, or the built-in Table 1).
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    pub origin: String,
    pub scenario: Scenario,
}

impl Scenario {
    /// Parses and validates RON text; `origin` names the source in error messages.
    pub fn from_ron(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let scenario: Scenario = ron_options().from_str(text).map_err(|e| {
            let (line, column, message) = ron_error(&e);
            let message = if message.contains("found `Sweep`") {
                format!("{message}: this is a sweep file; run it with `janus sweep {origin}`")
            } else {
                message
            };
            ScenarioError::Syntax { origin: origin.to_string(), line, column, message }
        })?;
        scenario.checked(origin)
    }

    /// The scenario if it passes every rule (fields and derived quantities); `origin` names it in
    /// the error.
    pub fn checked(self, origin: &str) -> Result<Scenario, ScenarioError> {
        let problems = validate::problems(&self);
        if problems.is_empty() {
            Ok(self)
        } else {
            Err(ScenarioError::Invalid { origin: origin.to_string(), problems })
        }
    }

    /// The paper's Table 1 scenario.
    pub fn table1() -> Scenario {
        Scenario::from_ron(TABLE1_RON, TABLE1_ORIGIN).expect("the built-in table1.ron is valid")
    }

    /// Resolved physical parameters (per-block overrides applied).
    pub fn params(&self) -> Params {
        Params::from_scenario(self)
    }
}

/// How janus reads and writes RON: optional fields as plain values (`wear_rate: 1.1e-5`, not
/// `Some(1.1e-5)`). Scenario files, sweep files and recordings all use it.
pub fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// (line, column, message) of a RON parse error, for messages that name the place.
pub fn ron_error(e: &ron::error::SpannedError) -> (usize, usize, String) {
    (e.position.line, e.position.col, e.code.to_string())
}

/// Reads, parses and validates one scenario file.
pub fn load(path: &Path) -> Result<LoadedScenario, ScenarioError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|source| ScenarioError::Read { origin: origin.clone(), source })?;
    let scenario = Scenario::from_ron(&text, &origin)?;
    Ok(LoadedScenario { origin, scenario })
}
