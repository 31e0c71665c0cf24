//! The model registry: which [`Model`] each [`ModelId`] runs. It lives where models are chosen.

use super::error::CliError;
use crate::analytic::closed_form::ClosedForm;
use crate::analytic::map_model::IteratedMap;
use crate::execute::Model;
use crate::outcome::ModelId;
use crate::rapier_model::{Precision, RapierModel};
use crate::scenario::{Coupling, Scenario};

pub fn model(id: ModelId) -> Box<dyn Model> {
    match id {
        ModelId::Map => Box::new(IteratedMap),
        ModelId::ClosedForm => Box::new(ClosedForm),
        ModelId::Rapier => Box::new(RapierModel::default()),
        ModelId::RapierF32 => Box::new(RapierModel { precision: Precision::F32, ..RapierModel::default() }),
    }
}

/// Refuses, before anything runs, a scenario the models cannot run yet: they run two blocks on
/// the paper's rigid platen. N blocks and the other couplings are read and checked (the scenario
/// contract) and solved by `analytic::array`, but no model runs them yet (issue 14).
pub fn runnable(scenario: &Scenario, origin: &str) -> Result<(), CliError> {
    if scenario.is_paper_pair() {
        return Ok(());
    }
    Err(CliError::Usage(format!(
        "{origin}: {} blocks{}{}: the models run two blocks on the paper's rigid platen so far; N \
         blocks and the other couplings are being built (their load and slip solves are in \
         src/analytic/array, docs/couplings.md). Nothing was run.",
        scenario.blocks.len(),
        if scenario.coupling == Coupling::Rigid { "" } else { " on a tilting platen" },
        if scenario.chain.is_some() { " in a lateral chain" } else { "" },
    )))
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
