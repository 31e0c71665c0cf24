//! The model registry: which [`Model`] each [`ModelId`] runs. It lives where models are chosen.

use super::error::CliError;
use crate::analytic::closed_form::ClosedForm;
use crate::analytic::map_model::IteratedMap;
use crate::execute::Model;
use crate::outcome::{ExternalName, ModelId};
use crate::process_model::registry::{self, Registered};
use crate::process_model::rig::{ProcessExtras, ProcessRig};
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
/// layer and has its conformance routine). External engines: [`external_engines`].
pub fn engines() -> Vec<ModelId> {
    ModelId::ALL.iter().copied().filter(|&id| engine(id, EngineFaults::default()).is_some()).collect()
}

/// The external engines janus can name: the user's (`--engine`), then the registry's.
pub fn external_engines() -> Result<Vec<Registered>, CliError> {
    registry::all().map_err(|e| {
        CliError::Usage(format!("{e}\nfix or remove that file of {}", registry::registry_dir().display()))
    })
}

/// The engines `--engines` names, or every engine built in and every external engine that is
/// installed when it names none (each one that is not is named on stderr with its install
/// command); a model that simulates no rig is a usage error that lists the engines.
pub fn chosen_engines(named: &[ModelId]) -> Result<Vec<ModelId>, CliError> {
    if named.is_empty() {
        let mut all = engines();
        for external in external_engines()? {
            match external.not_installed() {
                None => all.push(external.id()),
                Some(why) => eprintln!("janus: leaving out {why}"),
            }
        }
        return Ok(all);
    }
    for &id in named {
        match id {
            ModelId::External(name) => drop(external(name)?),
            _ if !engines().contains(&id) => {
                return Err(CliError::Usage(format!(
                    "--engines: {id} simulates no rig; the engines are {}",
                    engines().iter().map(|e| e.name()).collect::<Vec<_>>().join(", ")
                )))
            }
            _ => {}
        }
    }
    Ok(named.to_vec())
}

/// External engine `name`'s registration, if it is registered and installed; else a usage error
/// that says what to do (install it, register it, or build janus with the feature that has it).
pub fn external(name: ExternalName) -> Result<Registered, CliError> {
    let registered = external_engines()?;
    let Some(found) = registered.iter().find(|r| r.name == name) else {
        let feature = ["avian", "mujoco"].contains(&name.as_str());
        let known: Vec<&str> = ModelId::ALL
            .iter()
            .map(|id| id.name())
            .chain(registered.iter().map(|r| r.name.as_str()))
            .collect();
        return Err(CliError::Usage(if feature {
            format!(
                "{0} is built in with the cargo feature `{0}`: run cargo with --features {0}",
                name.as_str()
            )
        } else {
            format!(
                "no model or engine is named {}; the models are {} (external engines are registered in {}); \
                 run your own adapter with --engine NAME=COMMAND",
                name.as_str(),
                known.join(", "),
                registry::registry_dir().display()
            )
        }));
    };
    match found.not_installed() {
        Some(why) => Err(CliError::Usage(why)),
        None => Ok(found.clone()),
    }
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
        ModelId::External(name) => {
            let registered = external(name).expect("an external engine is checked when it is chosen");
            Box::new(RigModel::<ProcessRig>::with_base(id, faults, ProcessExtras::new(registered.engine())))
        }
    })
}

/// The models named by `--models`, in a fixed order, the map first: it is the reference.
pub fn selection(ids: &[ModelId]) -> Result<Vec<Box<dyn Model>>, CliError> {
    let mut ids = ids.to_vec();
    ids.sort();
    ids.dedup();
    for &id in &ids {
        if let ModelId::External(name) = id {
            external(name)?;
        }
    }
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

/// The values of `--models` and `--engines`: a model's name ([`ModelId`]'s `FromStr`), with every
/// built-in model and every registered engine listed in `--help`.
#[derive(Debug, Clone, Copy)]
pub struct ModelNames;

impl clap::builder::TypedValueParser for ModelNames {
    type Value = ModelId;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<ModelId, clap::Error> {
        let text = value.to_string_lossy();
        text.parse().map_err(|why: String| {
            let flag = arg.map_or_else(|| "a model".to_string(), |a| format!("--{}", a.get_id()));
            clap::Error::raw(clap::error::ErrorKind::InvalidValue, format!("{flag}: {why}\n")).with_cmd(cmd)
        })
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        let builtin = ModelId::ALL
            .iter()
            .map(|id| clap::builder::PossibleValue::new(id.name()).help(id.info().summary));
        // A broken registry file is reported when a model is chosen; help lists what reads.
        let external = registry::all()
            .unwrap_or_default()
            .into_iter()
            .map(|r| clap::builder::PossibleValue::new(r.name.as_str()).help(r.summary));
        Some(Box::new(builtin.chain(external)))
    }
}
