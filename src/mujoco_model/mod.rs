//! The Janus rig in MuJoCo as a model: the engine code (`engine.rs`) and MuJoCo's own settings
//! (`settings`), on the engine-neutral rig layer (`crate::rig`).

pub mod engine;
pub mod settings;

use crate::execute::{Model, Start};
use crate::outcome::{ModelFailure, ModelId};
use crate::rig::conformance::{self, Conformance};
use crate::rig::faults::EngineFaults;
use crate::rig::settings::RigSettings;
use crate::scenario::Scenario;
use engine::MujocoRig;
use settings::MujocoExtras;

/// The rig's dH error without cycle jumping, relative to the largest |dH - dH(0)| of the run
/// (part of the run's dH error bound); taken as rapier's.
pub const MUJOCO_RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = 1e-3;

/// The MuJoCo rig as a model; `faults` is empty except in `janus sensitivity`.
#[derive(Debug, Clone, Copy, Default)]
pub struct MujocoModel {
    pub faults: EngineFaults,
}

impl Model for MujocoModel {
    fn id(&self) -> ModelId {
        ModelId::Mujoco
    }

    fn start(&self, scenario: &Scenario) -> Result<Start, ModelFailure> {
        let settings = RigSettings { faults: self.faults, ..RigSettings::from_overrides(&scenario.rapier) };
        crate::rig::start::<MujocoRig>(self.id(), scenario, &settings, &MujocoExtras::default())
    }
}

impl MujocoModel {
    /// The conformance routine (`rig::conformance`) on MuJoCo's rig, with the default settings
    /// and the model's faults.
    pub fn conformance(&self) -> Conformance {
        let settings = RigSettings { faults: self.faults, ..RigSettings::default() };
        conformance::run::<MujocoRig>(self.id(), &settings, &MujocoExtras::default())
    }
}
