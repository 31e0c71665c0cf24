//! The model registry: which [`Model`] each [`ModelId`] runs. It lives where models are chosen.

use super::error::CliError;
use crate::analytic::closed_form::ClosedForm;
use crate::analytic::map_model::IteratedMap;
use crate::execute::Model;
use crate::outcome::ModelId;
use crate::rig::conformance::Conformance;
use crate::rig::faults::EngineFaults;
use crate::rig::model::{EngineModel, RigModel};

pub fn model(id: ModelId) -> Box<dyn Model> {
    match id {
        ModelId::Map => Box::new(IteratedMap),
        ModelId::ClosedForm => Box::new(ClosedForm),
        _ => with_faults(id, EngineFaults::default()).expect("an engine's rig model"),
    }
}

/// The engines built in: the models that simulate a rig (each takes its faults through the rig
/// layer and has its conformance routine).
pub fn engines() -> Vec<ModelId> {
    ModelId::ALL.iter().copied().filter(|&id| engine(id, EngineFaults::default()).is_some()).collect()
}

/// The engines `--engines` names, or every engine built in when it names none; a model that
/// simulates no rig is a usage error that lists the engines.
pub fn chosen_engines(named: &[ModelId]) -> Result<Vec<ModelId>, CliError> {
    if named.is_empty() {
        return Ok(engines());
    }
    if let Some(id) = named.iter().find(|id| !engines().contains(id)) {
        return Err(CliError::Usage(format!(
            "--engines: {id} simulates no rig; the engines are {}",
            engines().iter().map(|e| e.name()).collect::<Vec<_>>().join(", ")
        )));
    }
    Ok(named.to_vec())
}

/// The conformance routine (`rig::conformance`) on engine `id`; `None` for a model that simulates
/// no rig.
pub fn conformance(id: ModelId) -> Option<Conformance> {
    Some(engine(id, EngineFaults::default())?.conformance())
}

/// The engine release engine `id` runs; `None` for a model that simulates no rig.
pub fn engine_version(id: ModelId) -> Option<String> {
    Some(engine(id, EngineFaults::default())?.engine_version())
}

/// Engine `id`'s rig model with `faults` injected (`janus sensitivity`); `None` for a model that
/// simulates no rig.
pub fn with_faults(id: ModelId, faults: EngineFaults) -> Option<Box<dyn Model>> {
    Some(engine(id, faults)?)
}

/// The engine model of `id` with `faults`, if `id` is an engine: the rig each engine's folder
/// builds, on the one model over the rig contract.
fn engine(id: ModelId, faults: EngineFaults) -> Option<Box<dyn EngineModel>> {
    Some(match id {
        ModelId::Map | ModelId::ClosedForm => return None,
        ModelId::Rapier => Box::new(RigModel::<crate::rapier_model::engine_f64::RapierRig>::new(id, faults)),
        ModelId::RapierF32 => {
            Box::new(RigModel::<crate::rapier_model::engine_f32::RapierRig>::new(id, faults))
        }
        #[cfg(feature = "avian")]
        ModelId::Avian => Box::new(RigModel::<crate::avian_model::engine::AvianRig>::new(id, faults)),
        #[cfg(feature = "mujoco")]
        ModelId::Mujoco => Box::new(RigModel::<crate::mujoco_model::engine::MujocoRig>::new(id, faults)),
    })
}

/// The models named by `--models`, in a fixed order, the map first: it is the reference.
pub fn selection(ids: &[ModelId]) -> Result<Vec<Box<dyn Model>>, CliError> {
    let mut ids = ids.to_vec();
    ids.sort();
    ids.dedup();
    if !ids.contains(&ModelId::Map) {
        return Err(CliError::Usage(
            "--models must include map: it is the reference the other models are checked against \
             (e.g. --models map,closed-form)"
                .into(),
        ));
    }
    if ids.len() < 2 {
        return Err(CliError::Usage(
            "--models names only the map: name at least one model to check against it \
             (e.g. --models map,closed-form)"
                .into(),
        ));
    }
    Ok(ids.into_iter().map(model).collect())
}
