//! The Janus rig in rapier3d as a model, in two precisions from one source: the engine code
//! (`engine.rs`, compiled for f64 in `engine_f64` and for f32 in `engine_f32`) and rapier's own
//! settings (`settings`). The rig contract, the wear hook, cycle jumping, the runner and the
//! self-checks are engine-neutral (`crate::rig`).

pub mod engine_f32;
pub mod engine_f64;
pub mod settings;

use crate::execute::{Model, Start};
use crate::outcome::{ModelFailure, ModelId};
use crate::rig::conformance::{self, Conformance};
use crate::rig::contract::EngineRig;
use crate::rig::faults::EngineFaults;
use crate::rig::settings::RigSettings;
use crate::scenario::Scenario;
use settings::RapierExtras;

/// The rig's dH error without cycle jumping, relative to the largest |dH - dH(0)| of the run: its
/// loads carry ~1e-5 relative error (contact compliance in series with kN), about 1e-4 of the wear
/// imbalance, and the height difference keeps that relative size as it grows. Measured on every
/// stroke of a bifurcating run (fast_wear, 200 strokes): 3.9e-5 in f64, 5.3e-5 in f32
/// (tests/rapier.rs, `the_unjumped_rig_reproduces_the_map`, which holds the rig to this bound).
pub const RAPIER_RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = 1e-3;

/// The engine's floating-point precision: rapier3d-f64 or rapier3d (f32).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Precision {
    #[default]
    F64,
    F32,
}

/// The rapier rig as a model; `faults` is empty except in `janus sensitivity`.
#[derive(Debug, Clone, Copy, Default)]
pub struct RapierModel {
    pub precision: Precision,
    pub faults: EngineFaults,
}

impl Model for RapierModel {
    fn id(&self) -> ModelId {
        match self.precision {
            Precision::F64 => ModelId::Rapier,
            Precision::F32 => ModelId::RapierF32,
        }
    }

    fn start(&self, scenario: &Scenario) -> Result<Start, ModelFailure> {
        match self.precision {
            Precision::F64 => self.start_with::<engine_f64::RapierRig>(scenario),
            Precision::F32 => self.start_with::<engine_f32::RapierRig>(scenario),
        }
    }
}

impl RapierModel {
    /// The conformance routine (`rig::conformance`) on this precision's rig, with the default
    /// settings and the model's faults.
    pub fn conformance(&self) -> Conformance {
        let settings = RigSettings { faults: self.faults, ..RigSettings::default() };
        let extras = RapierExtras::default();
        match self.precision {
            Precision::F64 => conformance::run::<engine_f64::RapierRig>(self.id(), &settings, &extras),
            Precision::F32 => conformance::run::<engine_f32::RapierRig>(self.id(), &settings, &extras),
        }
    }

    fn start_with<R: EngineRig<Extras = RapierExtras> + 'static>(
        &self,
        scenario: &Scenario,
    ) -> Result<Start, ModelFailure> {
        let settings = RigSettings { faults: self.faults, ..RigSettings::from_overrides(&scenario.rapier) };
        crate::rig::start::<R>(
            self.id(),
            scenario,
            &settings,
            &RapierExtras::from_overrides(&scenario.rapier),
        )
    }
}
