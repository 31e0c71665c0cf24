//! The model registry: which [`Model`] each [`ModelId`] runs. It lives where models are chosen.

use super::error::CliError;
use crate::analytic::closed_form::ClosedForm;
use crate::analytic::map_model::IteratedMap;
use crate::execute::Model;
use crate::outcome::ModelId;
use crate::rapier_model::{Precision, RapierModel};
use crate::rig::conformance::Conformance;

pub fn model(id: ModelId) -> Box<dyn Model> {
    match id {
        ModelId::Map => Box::new(IteratedMap),
        ModelId::ClosedForm => Box::new(ClosedForm),
        ModelId::Rapier => Box::new(RapierModel::default()),
        ModelId::RapierF32 => Box::new(RapierModel { precision: Precision::F32, ..RapierModel::default() }),
    }
}

/// The engines built in: the models that simulate a rig, each with its conformance routine.
pub fn engines() -> Vec<ModelId> {
    ModelId::ALL.into_iter().filter(|&id| conformance(id).is_some()).collect()
}

/// How to run the conformance routine (`rig::conformance`) on engine `id`; `None` for a model
/// that simulates no rig.
pub fn conformance(id: ModelId) -> Option<fn() -> Conformance> {
    match id {
        ModelId::Map | ModelId::ClosedForm => None,
        ModelId::Rapier => Some(|| RapierModel::default().conformance()),
        ModelId::RapierF32 => {
            Some(|| RapierModel { precision: Precision::F32, ..RapierModel::default() }.conformance())
        }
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
