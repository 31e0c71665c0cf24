use serde::{Deserialize, Serialize};
use std::fmt;

/// The models janus knows, each with one spelling (`name`): on the command line, in tables, as
/// the key in JSON reports and recordings, and as the prefix of its check names. What each is:
/// [`ModelId::info`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
// The same kebab-case spelling as `ModelInfo::name` (a test holds them together).
#[serde(rename_all = "kebab-case")]
pub enum ModelId {
    Map,
    ClosedForm,
    Rapier,
    RapierF32,
    #[cfg(feature = "avian")]
    Avian,
    #[cfg(feature = "mujoco")]
    Mujoco,
}

/// The command line's values and their help, from [`ModelId::info`].
impl clap::ValueEnum for ModelId {
    fn value_variants<'a>() -> &'a [Self] {
        ModelId::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.name()).help(self.info().summary))
    }
}

/// What janus knows of a model, in one place: every other list of models derives from
/// [`ModelId::ALL`] and this (the command line's values, the tolerance blocks a scenario may set,
/// the range rules on them, the default tolerances with their reasons (`compare::tolerance::
/// default_for`), the registry that builds each model (`cli::models`); each is one match on
/// [`ModelId`], and `tests/registry.rs` runs every rule on every model's block).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelInfo {
    /// The one spelling: command line, tables, JSON keys, check-name prefixes.
    pub name: &'static str,
    /// What it is, for help texts and the README.
    pub summary: &'static str,
    /// The field of `tolerances:` in a scenario file that overrides its comparison with the map;
    /// `None` for the map, the reference.
    pub tolerance_block: Option<&'static str>,
}

impl ModelId {
    /// Every model built in, in report order (avian with the default cargo feature `avian`, mujoco with the feature `mujoco`).
    pub const ALL: &[ModelId] = &[
        ModelId::Map,
        ModelId::ClosedForm,
        ModelId::Rapier,
        ModelId::RapierF32,
        #[cfg(feature = "avian")]
        ModelId::Avian,
        #[cfg(feature = "mujoco")]
        ModelId::Mujoco,
    ];

    pub fn info(self) -> ModelInfo {
        match self {
            ModelId::Map => ModelInfo {
                name: "map",
                summary: "the iterated per-cycle map (Eqs. 1-12): the reference",
                tolerance_block: None,
            },
            ModelId::ClosedForm => ModelInfo {
                name: "closed-form",
                summary:
                    "the closed forms: terminal-state criterion and steady split (Sect. 2.3), Eqs. 23-24",
                tolerance_block: Some("closed_form"),
            },
            ModelId::Rapier => ModelInfo {
                name: "rapier",
                summary: "the rig in rapier3d-f64 with an Archard wear hook",
                tolerance_block: Some("rapier"),
            },
            ModelId::RapierF32 => ModelInfo {
                name: "rapier-f32",
                summary: "the same rig in rapier3d (f32)",
                tolerance_block: Some("rapier_f32"),
            },
            #[cfg(feature = "avian")]
            ModelId::Avian => ModelInfo {
                name: "avian",
                summary: "the same rig in avian3d (f64)",
                tolerance_block: Some("avian"),
            },
            #[cfg(feature = "mujoco")]
            ModelId::Mujoco => ModelInfo {
                name: "mujoco",
                summary: "the same rig in MuJoCo 3.17 (soft contacts)",
                tolerance_block: Some("mujoco"),
            },
        }
    }

    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The models a scenario's `tolerances:` can override, with their block names.
    pub fn with_tolerance_blocks() -> impl Iterator<Item = (ModelId, &'static str)> {
        ModelId::ALL.iter().copied().filter_map(|id| Some((id, id.info().tolerance_block?)))
    }
}

impl fmt::Display for ModelId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::ModelId;

    #[test]
    fn reports_and_the_command_line_spell_every_model_by_its_name() {
        for &id in ModelId::ALL {
            assert_eq!(serde_json::to_value(id).unwrap(), id.name(), "serde");
            assert_eq!(<ModelId as clap::ValueEnum>::from_str(id.name(), false), Ok(id), "clap");
        }
    }
}
