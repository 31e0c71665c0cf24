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

/// A scenario: the rig, its blocks and how they are coupled, and the run. A file lists the blocks
/// as `a:` and `b:` (the paper's pair) or as `blocks: [Block(...), ...]` (2 to 64); both read into
/// [`Scenario::blocks`], and a pair on the paper's platen is written back as `a:`/`b:`, so every
/// file, report and recording of two blocks keeps its text (`ScenarioFile`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ScenarioFile", into = "ScenarioFile")]
pub struct Scenario {
    /// Short identifier; used in reports and to name recordings, so limited to `[A-Za-z0-9_.-]`.
    pub name: String,
    pub description: String,
    pub rig: Rig,
    /// The blocks in list order (a chain couples neighbours in this order).
    pub blocks: Vec<Block>,
    /// How the platen carries the load.
    pub coupling: Coupling,
    /// Lateral springs between neighbouring blocks, if any.
    pub chain: Option<Chain>,
    /// Number of slider strokes to simulate (one stroke = one cycle), or `Settle(max: N)`.
    pub cycles: Cycles,
    /// `false`: the map takes error-controlled steps of many cycles, within 1e-6 in dH of
    /// running every cycle (`analytic::macro_steps`). Every cycle by default.
    pub exact: bool,
    /// Overrides of the comparator's default tolerances.
    pub tolerances: Tolerances,
    /// Overrides of the rig's physical defaults, which every engine reads
    /// (`rig::settings::RigSettings`); read them with [`Scenario::simulation_settings`], which
    /// adds those given in `rapier:`.
    pub simulation: SimulationOverrides,
    /// Overrides of rapier's own settings (`rapier_model::settings::RapierExtras`), and, as
    /// files gave them before `simulation:` existed, of the physical ones.
    pub rapier: RapierOverrides,
    /// Overrides of avian's own settings (`avian_model::settings::AvianExtras`).
    pub avian: AvianOverrides,
    /// Overrides of MuJoCo's own settings (`mujoco_model::settings::MujocoExtras`).
    pub mujoco: MujocoOverrides,
    /// Overrides of Bullet's own settings, sent to the PyBullet adapter (its defaults:
    /// adapters/pybullet_adapter.py, measured in docs/pybullet-settings.md).
    pub pybullet: PybulletOverrides,
    /// Overrides of Drake's own settings, sent to the Drake adapter (its defaults:
    /// adapters/drake_adapter.py, measured in docs/drake-settings.md).
    pub drake: DrakeOverrides,
}

/// A scenario as written in a file: the blocks as `a:`/`b:` or as `blocks:`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Scenario", deny_unknown_fields)]
struct ScenarioFile {
    name: String,
    #[serde(default)]
    description: String,
    rig: Rig,
    #[serde(default, skip_serializing_if = "Option::is_none", serialize_with = "the_value")]
    a: Option<Block>,
    #[serde(default, skip_serializing_if = "Option::is_none", serialize_with = "the_value")]
    b: Option<Block>,
    #[serde(default, skip_serializing_if = "Option::is_none", serialize_with = "the_value")]
    blocks: Option<Vec<Block>>,
    #[serde(default, skip_serializing_if = "Coupling::is_rigid")]
    coupling: Coupling,
    #[serde(default, skip_serializing_if = "Option::is_none", serialize_with = "the_value")]
    chain: Option<Chain>,
    cycles: Cycles,
    #[serde(default = "every_cycle", skip_serializing_if = "is_every_cycle")]
    exact: bool,
    #[serde(default)]
    tolerances: Tolerances,
    #[serde(default, skip_serializing_if = "SimulationOverrides::is_default")]
    simulation: SimulationOverrides,
    #[serde(default)]
    rapier: RapierOverrides,
    #[serde(default, skip_serializing_if = "AvianOverrides::is_default")]
    avian: AvianOverrides,
    #[serde(default, skip_serializing_if = "MujocoOverrides::is_default")]
    mujoco: MujocoOverrides,
    #[serde(default, skip_serializing_if = "PybulletOverrides::is_default")]
    pybullet: PybulletOverrides,
    #[serde(default, skip_serializing_if = "DrakeOverrides::is_default")]
    drake: DrakeOverrides,
}

/// Writes a present optional field as its value (`a: (friction: 0.9)`), as the files have it and
/// as the two-block scenario always was, rather than as `Some(...)`: recordings and sweep
/// fingerprints keep their text.
fn the_value<T: Serialize, S: serde::Serializer>(value: &Option<T>, s: S) -> Result<S::Ok, S::Error> {
    value.as_ref().expect("skipped when absent").serialize(s)
}

impl TryFrom<ScenarioFile> for Scenario {
    type Error = String;
    fn try_from(f: ScenarioFile) -> Result<Scenario, String> {
        let blocks = match (f.a, f.b, f.blocks) {
            (Some(a), Some(b), None) => vec![a, b],
            (None, None, Some(blocks)) => blocks,
            (_, _, Some(_)) => {
                return Err("give the blocks either as a: and b: or as blocks: [...], not both".into())
            }
            _ => return Err(
                "a scenario needs its blocks: a: Block(...) and b: Block(...), or blocks: [Block(...), ...]"
                    .into(),
            ),
        };
        let mut scenario = Scenario {
            name: f.name,
            description: f.description,
            rig: f.rig,
            blocks,
            coupling: f.coupling,
            chain: f.chain,
            cycles: f.cycles,
            exact: f.exact,
            tolerances: f.tolerances,
            simulation: f.simulation,
            rapier: f.rapier,
            avian: f.avian,
            mujoco: f.mujoco,
            pybullet: f.pybullet,
            drake: f.drake,
        };
        // Two blocks listed with the default names and positions are the paper's pair, the same
        // scenario as a:/b: (which leave both unset).
        if scenario.is_paper_pair() {
            for block in &mut scenario.blocks {
                (block.name, block.position_mm) = (None, None);
            }
        }
        Ok(scenario)
    }
}

impl From<Scenario> for ScenarioFile {
    fn from(s: Scenario) -> ScenarioFile {
        let pair = s.is_paper_pair();
        let mut blocks = s.blocks.into_iter();
        let (a, b, blocks) =
            if pair { (blocks.next(), blocks.next(), None) } else { (None, None, Some(blocks.collect())) };
        ScenarioFile {
            name: s.name,
            description: s.description,
            rig: s.rig,
            a,
            b,
            blocks,
            coupling: s.coupling,
            chain: s.chain,
            cycles: s.cycles,
            exact: s.exact,
            tolerances: s.tolerances,
            simulation: s.simulation,
            rapier: s.rapier,
            avian: s.avian,
            mujoco: s.mujoco,
            pybullet: s.pybullet,
            drake: s.drake,
        }
    }
}

/// How the platen carries the load (docs/couplings.md).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub enum Coupling {
    /// Translates only: the paper's platen.
    #[default]
    Rigid,
    /// Also tilts about the sliding axis through the load point, against a torsional spring
    /// [N mm/rad]; 0.0 is a free hinge.
    Tilting {
        #[serde(rename = "rotational_stiffness")]
        rotational_stiffness_n_mm_per_rad: f64,
    },
}

impl Coupling {
    fn is_rigid(&self) -> bool {
        *self == Coupling::Rigid
    }
}

/// Lateral springs between neighbouring blocks (in list order).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Chain", deny_unknown_fields)]
pub struct Chain {
    /// k_c [N/mm].
    #[serde(rename = "stiffness")]
    pub stiffness_n_per_mm: f64,
}

/// Blocks evenly spaced and centred on the load point, 4 sqrt(A) apart: two blocks sit at
/// -2 sqrt(A) and +2 sqrt(A), where the rapier rig has always put them (20 mm for A = 100 mm^2).
pub fn default_positions_mm(blocks: usize, contact_area_mm2: f64) -> Vec<f64> {
    let pitch = 4.0 * contact_area_mm2.sqrt();
    (0..blocks).map(|i| pitch * (i as f64 - (blocks as f64 - 1.0) / 2.0)).collect()
}

/// Block names by index when a file gives none: a, b, c, ..., z, then b26, b27, ...
pub fn default_block_name(index: usize) -> String {
    match u8::try_from(index).ok().filter(|&i| i < 26) {
        Some(i) => char::from(b'a' + i).to_string(),
        None => format!("b{index}"),
    }
}

impl Scenario {
    /// The physical settings every engine reads: `simulation:`'s, with those still given in
    /// `rapier:` (validation refuses a key set in both).
    pub fn simulation_settings(&self) -> SimulationOverrides {
        let (s, r) = (&self.simulation, self.rapier.physical());
        SimulationOverrides {
            timestep: s.timestep.or(r.timestep),
            stroke_duration: s.stroke_duration.or(r.stroke_duration),
            block_mass: s.block_mass.or(r.block_mass),
            platen_mass: s.platen_mass.or(r.platen_mass),
            settle_steps: s.settle_steps.or(r.settle_steps),
            jump_error_budget: s.jump_error_budget.or(r.jump_error_budget),
        }
    }

    /// Two blocks with the default names and positions (a at -2 sqrt(A), b at +2 sqrt(A), or
    /// none given) on the paper's rigid platen, laterally uncoupled: what a file's `a:`/`b:` say,
    /// and the same two blocks written as `blocks: [...]`. Its reports keep the pair's fields.
    pub fn is_paper_pair(&self) -> bool {
        let defaults = default_positions_mm(2, self.rig.contact_area_mm2);
        self.blocks.len() == 2
            && self.blocks.iter().enumerate().all(|(i, b)| {
                b.name.as_ref().is_none_or(|name| *name == default_block_name(i))
                    && b.position_mm.is_none_or(|d| d == defaults[i])
            })
            && self.coupling == Coupling::Rigid
            && self.chain.is_none()
    }

    /// Every block's name when the scenario is not the paper's pair (its runs are read as N
    /// blocks); `None` for the pair.
    pub fn block_names(&self) -> Option<Vec<String>> {
        (!self.is_paper_pair()).then(|| (0..self.blocks.len()).map(|i| self.block_name(i)).collect())
    }

    /// Block `index`'s name: its own, or a, b, c, ... by index.
    pub fn block_name(&self, index: usize) -> String {
        self.blocks[index].name.clone().unwrap_or_else(|| default_block_name(index))
    }

    /// Each block's position d_i [mm]: its own, else evenly spaced and centred, 4 sqrt(A) apart
    /// (two blocks at -2 sqrt(A) and +2 sqrt(A), where the rapier rig puts them).
    pub fn block_positions_mm(&self) -> Vec<f64> {
        let defaults = default_positions_mm(self.blocks.len(), self.rig.contact_area_mm2);
        self.blocks.iter().zip(defaults).map(|(b, d)| b.position_mm.unwrap_or(d)).collect()
    }

    /// How errors name a field of block `index`: `a.friction` in a pair file, `blocks[3].friction`
    /// in a list.
    pub fn block_field(&self, index: usize, field: &str) -> String {
        if self.is_paper_pair() {
            format!("{}.{field}", default_block_name(index))
        } else {
            format!("blocks[{index}].{field}")
        }
    }
}

/// How long a run is: a fixed number of cycles (`cycles: 100000`), or `cycles: Settle(max: N)`:
/// the map runs, in its macro steps (as with `exact: false`), until its regime is decided or N
/// cycles pass, and the other models then run for the cycles the map needed
/// (`execute::run_models`).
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
    /// Its name in reports: `[A-Za-z0-9_.-]`, unique; by default a, b, c, ... by index.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Its offset across the sliding direction from the platen's load point [mm]; by default
    /// evenly spaced and centred (`analytic::array::default_positions_mm`).
    #[serde(rename = "position", default, skip_serializing_if = "Option::is_none")]
    pub position_mm: Option<f64>,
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
    /// the avian rig vs the iterated map (read only in a build with avian).
    #[serde(skip_serializing_if = "ToleranceOverrides::is_empty")]
    pub avian: ToleranceOverrides,
    /// the MuJoCo rig vs the iterated map (read only in a build with mujoco).
    #[serde(skip_serializing_if = "ToleranceOverrides::is_empty")]
    pub mujoco: ToleranceOverrides,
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
            #[cfg(feature = "avian")]
            ModelId::Avian => Some(&self.avian),
            #[cfg(feature = "mujoco")]
            ModelId::Mujoco => Some(&self.mujoco),
            ModelId::External(_) => Some(&NO_OVERRIDES),
        }
    }
}

/// An external engine's overrides: none (a scenario file has no block for engines it cannot know).
static NO_OVERRIDES: ToleranceOverrides = ToleranceOverrides {
    load_fraction: None,
    height_difference: None,
    time_constant: None,
    trajectory_height_difference: None,
    first_stroke_wear: None,
    runaway_cycles: None,
    height_difference_signal_fraction: None,
    reason: None,
};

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
    /// Nothing overridden (such a block is left out when a scenario is written back).
    pub fn is_empty(&self) -> bool {
        *self == ToleranceOverrides::default()
    }

    /// The overridable tolerances' field names, in the one order every list of them follows
    /// (`values` here, `compare::tolerance::PairTolerance`).
    pub const FIELDS: [&'static str; 7] = [
        "load_fraction",
        "height_difference",
        "time_constant",
        "trajectory_height_difference",
        "first_stroke_wear",
        "runaway_cycles",
        "height_difference_signal_fraction",
    ];

    /// Every overridable tolerance as (field name, value if set): the one list the range rules,
    /// the loosening rule and the comparator read.
    pub fn values(&self) -> [(&'static str, Option<f64>); 7] {
        let values = [
            self.load_fraction,
            self.height_difference,
            self.time_constant,
            self.trajectory_height_difference,
            self.first_stroke_wear,
            self.runaway_cycles,
            self.height_difference_signal_fraction,
        ];
        std::array::from_fn(|i| (Self::FIELDS[i], values[i]))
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

/// How every engine runs the rig, in physical terms (`simulation: Simulation(...)`); absent values
/// take `RigSettings::default()` (docs/rapier-settings.md, where each was measured).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Simulation", deny_unknown_fields, default)]
pub struct SimulationOverrides {
    /// Physics step [s].
    pub timestep: Option<f64>,
    /// Duration of one stroke [s].
    pub stroke_duration: Option<f64>,
    /// Mass of each block [kg].
    pub block_mass: Option<f64>,
    /// Mass of the load platen [kg].
    pub platen_mass: Option<f64>,
    /// Steps at rest after each stroke and wear update.
    pub settle_steps: Option<u64>,
    /// Estimated dH error cycle jumping may accumulate over the run; 0 simulates every stroke.
    pub jump_error_budget: Option<f64>,
}

impl SimulationOverrides {
    pub fn is_default(&self) -> bool {
        *self == SimulationOverrides::default()
    }

    /// Each key's name and whether it is set.
    pub fn set_keys(&self) -> [(&'static str, bool); 6] {
        [
            ("timestep", self.timestep.is_some()),
            ("stroke_duration", self.stroke_duration.is_some()),
            ("block_mass", self.block_mass.is_some()),
            ("platen_mass", self.platen_mass.is_some()),
            ("settle_steps", self.settle_steps.is_some()),
            ("jump_error_budget", self.jump_error_budget.is_some()),
        ]
    }
}

/// How the rapier rig is run; absent values take `RapierExtras::default()`. The physical keys
/// are those of `simulation:`, as files gave them before that block existed: every engine still
/// reads them, and a key is set in one of the two blocks only.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Rapier", deny_unknown_fields, default)]
pub struct RapierOverrides {
    /// `simulation.timestep`, given here.
    pub timestep: Option<f64>,
    /// `simulation.stroke_duration`, given here.
    pub stroke_duration: Option<f64>,
    /// `simulation.block_mass`, given here.
    pub block_mass: Option<f64>,
    /// `simulation.platen_mass`, given here.
    pub platen_mass: Option<f64>,
    /// Natural frequency of rapier's contacts [Hz].
    pub contact_frequency: Option<f64>,
    pub solver_iterations: Option<usize>,
    /// `simulation.settle_steps`, given here.
    pub settle_steps: Option<u64>,
    /// `simulation.jump_error_budget`, given here.
    pub jump_error_budget: Option<f64>,
}

impl RapierOverrides {
    /// Its physical keys, as `simulation:` names them.
    pub fn physical(&self) -> SimulationOverrides {
        SimulationOverrides {
            timestep: self.timestep,
            stroke_duration: self.stroke_duration,
            block_mass: self.block_mass,
            platen_mass: self.platen_mass,
            settle_steps: self.settle_steps,
            jump_error_budget: self.jump_error_budget,
        }
    }
}

/// How the avian rig is run beyond the physical settings every engine reads (`simulation:`);
/// absent values take `AvianExtras::default()` (docs/avian-settings.md).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Avian", deny_unknown_fields, default)]
pub struct AvianOverrides {
    /// Solver substeps per physics step.
    pub substeps: Option<u32>,
    /// Natural frequency of the contacts [Hz].
    pub contact_frequency: Option<f64>,
    /// Damping ratio of the contacts.
    pub contact_damping_ratio: Option<f64>,
}

impl AvianOverrides {
    pub fn is_default(&self) -> bool {
        *self == AvianOverrides::default()
    }
}

/// How the MuJoCo rig is run beyond the physical settings every engine reads (`simulation:`);
/// absent values take `MujocoExtras::default()` (docs/mujoco-settings.md, where each default is
/// measured).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Mujoco", deny_unknown_fields, default)]
pub struct MujocoOverrides {
    /// MuJoCo steps per physics step of the rig.
    pub substeps: Option<u32>,
    /// The friction cone (`option/@cone`).
    pub cone: Option<Cone>,
    /// Frictional to normal impedance ratio (`option/@impratio`).
    pub impratio: Option<f64>,
    /// Iterations of the noslip solver (`option/@noslip_iterations`); 0 turns it off.
    pub noslip_iterations: Option<u32>,
    /// The contacts' time constant [s] (`solref`'s first value).
    pub contact_time_constant: Option<f64>,
    /// The contacts' damping ratio (`solref`'s second value).
    pub contact_damping_ratio: Option<f64>,
    /// The contacts' impedance where they touch, in (0, 1) (`solimp`'s dmin).
    pub contact_impedance_at_touch: Option<f64>,
    /// The impedance at `contact_impedance_width` deep and deeper, in (0, 1) (`solimp`'s dmax).
    pub contact_impedance_deep: Option<f64>,
    /// The penetration over which the impedance goes from one to the other [mm] (`solimp`'s width).
    pub contact_impedance_width: Option<f64>,
}

impl MujocoOverrides {
    pub fn is_default(&self) -> bool {
        *self == MujocoOverrides::default()
    }
}

/// How Bullet is run through the PyBullet adapter beyond the physical settings every engine reads
/// (`simulation:`); absent values take the adapter's defaults (docs/pybullet-settings.md, where
/// each is measured). Sent to the adapter as its build request's `settings`, unset keys as null.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Pybullet", deny_unknown_fields, default)]
pub struct PybulletOverrides {
    /// Bullet steps per physics step of the rig (the springs held over them).
    pub substeps: Option<u32>,
    /// Iterations of Bullet's sequential-impulse solver per step (`numSolverIterations`).
    pub solver_iterations: Option<u32>,
    /// The fraction of a contact's penetration corrected per step, in [0, 1] (`contactERP`).
    pub contact_erp: Option<f64>,
    /// The fraction of a friction constraint's drift corrected per step, in [0, 1] (`frictionERP`).
    pub friction_erp: Option<f64>,
    /// Coulomb's cone rather than Bullet's two friction directions (`enableConeFriction`).
    pub cone_friction: Option<bool>,
    /// A soft contact instead of a rigid one with `contact_erp`: its stiffness [N/mm]
    /// (`contactStiffness`); needs `contact_damping`.
    pub contact_stiffness: Option<f64>,
    /// The soft contact's damping [N s/mm] (`contactDamping`); needs `contact_stiffness`.
    pub contact_damping: Option<f64>,
}

impl PybulletOverrides {
    pub fn is_default(&self) -> bool {
        *self == PybulletOverrides::default()
    }
}

/// How Drake is run through the Drake adapter (every contact approximation, `drake-lagged`,
/// `drake-sap`, `drake-similar`) beyond the physical settings every engine reads (`simulation:`);
/// absent values take the adapter's defaults (docs/drake-settings.md, where each is measured).
/// Sent to the adapter as its build request's `settings`, unset keys as null.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Drake", deny_unknown_fields, default)]
pub struct DrakeOverrides {
    /// Drake steps per physics step of the rig (the springs held over them).
    pub substeps: Option<u32>,
    /// Hunt and Crossley's dissipation d [s/mm] of the blocks' contacts (kLagged, kSimilar): the
    /// normal force is k x (1 + d v).
    pub dissipation_s_per_mm: Option<f64>,
    /// The relaxation time of the blocks' contacts' linear dissipation [s] (kSap).
    pub relaxation_time_s: Option<f64>,
    /// SAP's near-rigid threshold beta (`sap_near_rigid_threshold`), in [0, 1]; 0 turns it off.
    pub near_rigid_threshold: Option<f64>,
    /// The slip speed below which friction is regularised [mm/s] (`stiction_tolerance`; kLagged,
    /// kSimilar).
    pub stiction_tolerance_mm_per_s: Option<f64>,
    /// Hydroelastic contact instead of point contact: each block a compliant box of this
    /// hydroelastic modulus [N/mm^2] on a rigid slider.
    pub hydroelastic_modulus_n_per_mm2: Option<f64>,
}

impl DrakeOverrides {
    pub fn is_default(&self) -> bool {
        *self == DrakeOverrides::default()
    }
}

/// MuJoCo's friction cone (`option/@cone`), as a scenario names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cone {
    Pyramidal,
    Elliptic,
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
