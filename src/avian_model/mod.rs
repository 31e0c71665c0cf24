//! The Janus rig in avian3d (f64) as a model: the engine code (`engine.rs`) and avian's own
//! settings (`settings`), on the engine-neutral rig layer (`crate::rig`).

pub mod engine;
pub mod settings;

use crate::execute::{Model, Start};
use crate::outcome::{ModelFailure, ModelId};
use crate::rig::conformance::{self, Conformance};
use crate::rig::faults::EngineFaults;
use crate::rig::settings::RigSettings;
use crate::scenario::Scenario;
use engine::AvianRig;
use settings::AvianExtras;

/// The rig's dH error without cycle jumping, relative to the largest |dH - dH(0)| of the run
/// (part of the run's dH error bound); taken as rapier's. Measured: after 2000 cycles of
/// `above_criterion.ron`, avian's dH is 6e-5 of its change away from the map's
/// (tests/avian_findings.rs), and every shipped scenario agrees (docs/conformance.md).
pub const AVIAN_RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = 1e-3;

/// The avian rig as a model; `faults` is empty except in `janus sensitivity`.
#[derive(Debug, Clone, Copy, Default)]
pub struct AvianModel {
    pub faults: EngineFaults,
}

impl Model for AvianModel {
    fn id(&self) -> ModelId {
        ModelId::Avian
    }

    fn start(&self, scenario: &Scenario) -> Result<Start, ModelFailure> {
        let settings = RigSettings { faults: self.faults, ..RigSettings::from_overrides(&scenario.rapier) };
        crate::rig::start::<AvianRig>(
            self.id(),
            scenario,
            &settings,
            &AvianExtras::from_overrides(&scenario.avian),
        )
    }
}

impl AvianModel {
    /// The conformance routine (`rig::conformance`) on avian's rig, with the default settings and
    /// the model's faults.
    pub fn conformance(&self) -> Conformance {
        let settings = RigSettings { faults: self.faults, ..RigSettings::default() };
        conformance::run::<AvianRig>(self.id(), &settings, &AvianExtras::default())
    }
}
