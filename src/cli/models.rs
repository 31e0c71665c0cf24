//! The model registry: which [`Model`] each [`ModelId`] runs. It lives where models are chosen.

use super::error::CliError;
use crate::analytic::closed_form::ClosedForm;
use crate::analytic::map_model::IteratedMap;
#[cfg(feature = "avian")]
use crate::avian_model::AvianModel;
use crate::execute::Model;
#[cfg(feature = "mujoco")]
use crate::mujoco_model::MujocoModel;
use crate::outcome::ModelId;
use crate::rapier_model::{Precision, RapierModel};
use crate::rig::conformance::Conformance;
use crate::rig::faults::EngineFaults;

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
    Some(match engine(id, EngineFaults::default())? {
        Engine::Rapier(model) => model.conformance(),
        #[cfg(feature = "avian")]
        Engine::Avian(model) => model.conformance(),
        #[cfg(feature = "mujoco")]
        Engine::Mujoco(model) => model.conformance(),
    })
}

/// Engine `id`'s rig model with `faults` injected (`janus sensitivity`); `None` for a model that
/// simulates no rig.
pub fn with_faults(id: ModelId, faults: EngineFaults) -> Option<Box<dyn Model>> {
    Some(match engine(id, faults)? {
        Engine::Rapier(model) => Box::new(model),
        #[cfg(feature = "avian")]
        Engine::Avian(model) => Box::new(model),
        #[cfg(feature = "mujoco")]
        Engine::Mujoco(model) => Box::new(model),
    })
}

/// An engine's rig model.
enum Engine {
    Rapier(RapierModel),
    #[cfg(feature = "avian")]
    Avian(AvianModel),
    #[cfg(feature = "mujoco")]
    Mujoco(MujocoModel),
}

/// The engine model of `id` with `faults`, if `id` is an engine.
fn engine(id: ModelId, faults: EngineFaults) -> Option<Engine> {
    let rapier = |precision| Some(Engine::Rapier(RapierModel { precision, faults }));
    match id {
        ModelId::Map | ModelId::ClosedForm => None,
        ModelId::Rapier => rapier(Precision::F64),
        ModelId::RapierF32 => rapier(Precision::F32),
        #[cfg(feature = "avian")]
        ModelId::Avian => Some(Engine::Avian(AvianModel { faults })),
        #[cfg(feature = "mujoco")]
        ModelId::Mujoco => Some(Engine::Mujoco(MujocoModel { faults })),
    }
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
