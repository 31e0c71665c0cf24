//! An engine's rig as a model: one [`RigModel`] over the rig contract serves every engine, so an
//! engine's folder writes its rig (`EngineRig`) and nothing of the executor's.

use super::conformance::{self, Conformance};
use super::contract::EngineRig;
use super::faults::EngineFaults;
use super::settings::RigSettings;
use crate::execute::{Model, Start};
use crate::outcome::{ModelFailure, ModelId};
use crate::scenario::Scenario;
use std::marker::PhantomData;

/// A model that simulates a rig: it runs on scenarios and has the conformance routine.
pub trait EngineModel: Model {
    /// The conformance routine (`rig::conformance`) on this rig, with the default settings and
    /// the model's faults.
    fn conformance(&self) -> Conformance;

    /// The engine release the rig runs ([`EngineRig::engine_version`]).
    fn engine_version(&self) -> String;
}

/// Engine rig `R` run as model `id`; `faults` is empty except in `janus sensitivity`.
pub struct RigModel<R: EngineRig> {
    id: ModelId,
    faults: EngineFaults,
    /// The engine's own settings before a scenario's overrides: an engine built in, its defaults;
    /// an engine over the protocol, its adapter.
    base: R::Extras,
    rig: PhantomData<fn() -> R>,
}

impl<R: EngineRig> RigModel<R> {
    /// An engine built in, with its own settings' defaults.
    pub fn new(id: ModelId, faults: EngineFaults) -> RigModel<R>
    where
        R::Extras: Default,
    {
        RigModel::with_base(id, faults, R::Extras::default())
    }

    pub fn with_base(id: ModelId, faults: EngineFaults, base: R::Extras) -> RigModel<R> {
        RigModel { id, faults, base, rig: PhantomData }
    }
}

impl<R: EngineRig + 'static> Model for RigModel<R> {
    fn id(&self) -> ModelId {
        self.id
    }

    /// The rig settings every engine reads (the scenario's `simulation:` block) and the engine's own
    /// ([`EngineRig::extras_for`]).
    fn start(&self, scenario: &Scenario) -> Result<Start, ModelFailure> {
        let settings = RigSettings {
            faults: self.faults,
            ..RigSettings::from_overrides(&scenario.simulation_settings())
        };
        super::start::<R>(self.id, scenario, &settings, &R::extras_for(&self.base, scenario))
    }
}

impl<R: EngineRig + 'static> EngineModel for RigModel<R> {
    fn conformance(&self) -> Conformance {
        let settings = RigSettings { faults: self.faults, ..RigSettings::default() };
        conformance::run::<R>(self.id, &settings, &self.base)
    }

    fn engine_version(&self) -> String {
        R::engine_version(&self.base)
    }
}
