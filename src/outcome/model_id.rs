use serde::{Deserialize, Serialize};
use std::fmt;

/// The models janus knows, each with one spelling (`name`): on the command line, in tables, as
/// the key in JSON reports and recordings, and as the prefix of its check names.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, clap::ValueEnum, Serialize, Deserialize,
)]
// clap spells variants in kebab-case by default, as serde does here.
#[serde(rename_all = "kebab-case")]
pub enum ModelId {
    /// The iterated per-cycle map (Eqs. 1–12): the reference every other model is checked against.
    Map,
    /// The closed forms: terminal-state criterion and steady split (Sect. 2.3), Eqs. 23–24.
    ClosedForm,
    /// The rig built in rapier3d-f64 with an Archard wear hook.
    Rapier,
    /// The same rig in rapier3d (f32).
    RapierF32,
}

impl ModelId {
    pub const ALL: [ModelId; 4] = [ModelId::Map, ModelId::ClosedForm, ModelId::Rapier, ModelId::RapierF32];

    pub fn name(self) -> &'static str {
        match self {
            ModelId::Map => "map",
            ModelId::ClosedForm => "closed-form",
            ModelId::Rapier => "rapier",
            ModelId::RapierF32 => "rapier-f32",
        }
    }
}

impl fmt::Display for ModelId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
