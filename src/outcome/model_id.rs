use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeSet;
use std::fmt;
use std::sync::Mutex;

/// The models janus knows, each with one spelling (`name`): on the command line, in tables, as
/// the key in JSON reports and recordings, and as the prefix of its check names. What each is:
/// [`ModelId::info`]. The built-in models are variants; an engine outside janus, reached over the
/// engine protocol (`process_model`), is [`ModelId::External`] with its registered name, so the
/// set is open and every model stays a `Copy` key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ModelId {
    Map,
    ClosedForm,
    Rapier,
    RapierF32,
    #[cfg(feature = "avian")]
    Avian,
    #[cfg(feature = "mujoco")]
    Mujoco,
    /// An engine behind the engine protocol, by the name it is registered under
    /// (`adapters/registry/NAME.ron` or `--engine NAME=COMMAND`); after the built-in models in
    /// report order.
    External(ExternalName),
}

/// An external engine's name, interned: each distinct name is stored once for the life of the
/// process (a handful per run), which keeps [`ModelId`] `Copy`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExternalName(&'static str);

impl ExternalName {
    pub fn intern(name: &str) -> ExternalName {
        static NAMES: Mutex<BTreeSet<&'static str>> = Mutex::new(BTreeSet::new());
        let mut names = NAMES.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(&known) = names.get(name) {
            return ExternalName(known);
        }
        let leaked: &'static str = Box::leak(name.to_owned().into_boxed_str());
        names.insert(leaked);
        ExternalName(leaked)
    }

    pub fn as_str(self) -> &'static str {
        self.0
    }
}

/// Why `name` cannot name a model: empty, or a character outside `a-z 0-9 . _ -` (names are
/// JSON keys, file names and check-name prefixes, so they stay plain).
pub fn invalid_name(name: &str) -> Option<String> {
    if name.is_empty() {
        return Some("a model's name is empty".into());
    }
    let bad = name.chars().find(|c| !(c.is_ascii_lowercase() || c.is_ascii_digit() || "._-".contains(*c)))?;
    Some(format!("{name:?} has {bad:?}: a model's name uses a-z, 0-9, '.', '_' and '-' only"))
}

impl std::str::FromStr for ModelId {
    type Err = String;

    /// A built-in model by its name, else an external engine of that name (whether one is
    /// registered is checked where the models are built, `cli::models`, which lists them).
    fn from_str(name: &str) -> Result<ModelId, String> {
        if let Some(&id) = ModelId::ALL.iter().find(|id| id.name() == name) {
            return Ok(id);
        }
        match invalid_name(name) {
            Some(why) => Err(why),
            None => Ok(ModelId::External(ExternalName::intern(name))),
        }
    }
}

impl Serialize for ModelId {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for ModelId {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<ModelId, D::Error> {
        let name = std::borrow::Cow::<str>::deserialize(deserializer)?;
        name.parse().map_err(serde::de::Error::custom)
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
    /// `None` for the map, the reference, and for external engines, which are held to the rig's
    /// default tolerances (`compare::tolerance::RAPIER`) with nothing to override them.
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
            ModelId::External(name) => ModelInfo {
                name: name.as_str(),
                summary: "an engine over the engine protocol (docs/engine-protocol.md)",
                tolerance_block: None,
            },
        }
    }

    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The model's colour in every plot, recording and page ([`model_rgb`] of its name).
    pub fn rgb(self) -> [u8; 3] {
        model_rgb(self.name())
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

/// The map's colour: grey, drawn wide under the engines' lines (an engine that agrees lies on it,
/// and would hide a line as thin as its own).
const MAP_RGB: [u8; 3] = [150, 150, 150];
/// The closed forms' colour (they draw no trajectory; their rig-free checks are tabled).
const CLOSED_FORM_RGB: [u8; 3] = [97, 97, 97];
/// Each shipped engine's colour: Tableau 10's hues (told apart on screen and in print), the tenth
/// (a grey near the map's) swapped for Category 10's cyan.
const ENGINE_RGB: [(&str, [u8; 3]); 10] = [
    ("rapier", [78, 121, 167]),
    ("rapier-f32", [242, 142, 43]),
    ("avian", [225, 87, 89]),
    ("mujoco", [118, 183, 178]),
    ("pybullet", [89, 161, 79]),
    ("mujoco-py-3.17", [237, 201, 72]),
    ("mujoco-py-4.2", [176, 122, 161]),
    ("drake-lagged", [255, 157, 167]),
    ("drake-sap", [156, 117, 95]),
    ("drake-similar", [23, 190, 207]),
];

/// The colour of the model named `name` in every plot, recording and page, whichever models a run
/// has (issue 32: one colour per model, the same in every view): the map's, the closed forms', a
/// shipped engine's own, and for any other engine one of the engines' hues chosen by its name
/// (FNV-1a), so a user's engine keeps its colour from run to run.
pub fn model_rgb(name: &str) -> [u8; 3] {
    match name {
        "map" => MAP_RGB,
        "closed-form" => CLOSED_FORM_RGB,
        _ => ENGINE_RGB.iter().find(|(engine, _)| *engine == name).map_or_else(
            || {
                let hash = name.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
                    (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
                });
                ENGINE_RGB[(hash % ENGINE_RGB.len() as u64) as usize].1
            },
            |(_, rgb)| *rgb,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::{model_rgb, ModelId, ENGINE_RGB, MAP_RGB};

    #[test]
    fn each_shipped_model_has_a_colour_of_its_own_and_any_other_engine_keeps_one_by_name() {
        let mut colours: Vec<[u8; 3]> = ENGINE_RGB.iter().map(|(name, _)| model_rgb(name)).collect();
        colours.extend([model_rgb("map"), model_rgb("closed-form")]);
        let distinct: std::collections::BTreeSet<[u8; 3]> = colours.iter().copied().collect();
        assert_eq!(distinct.len(), colours.len(), "{colours:?}");
        assert_eq!(ModelId::Map.rgb(), MAP_RGB);
        let users = model_rgb("my-engine-2.0");
        assert_eq!(users, model_rgb("my-engine-2.0"), "the same every run");
        assert!(ENGINE_RGB.iter().any(|(_, rgb)| *rgb == users), "one of the engines' hues");
    }

    #[test]
    fn reports_and_the_command_line_spell_every_model_by_its_name() {
        for &id in ModelId::ALL {
            assert_eq!(serde_json::to_value(id).unwrap(), id.name(), "serde");
            assert_eq!(serde_json::from_value::<ModelId>(id.name().into()).unwrap(), id, "serde back");
            assert_eq!(id.name().parse::<ModelId>(), Ok(id), "the command line");
        }
    }

    #[test]
    fn an_unknown_plain_name_is_an_external_engine_kept_by_name_and_a_malformed_one_is_refused() {
        let id: ModelId = "pybullet-3.2".parse().unwrap();
        assert!(matches!(id, ModelId::External(_)));
        assert_eq!(id.name(), "pybullet-3.2");
        assert_eq!(serde_json::from_value::<ModelId>(serde_json::json!("pybullet-3.2")).unwrap(), id);
        assert_eq!(serde_json::to_value(id).unwrap(), "pybullet-3.2");
        assert!(ModelId::ALL.iter().all(|&builtin| builtin < id), "externals come last in report order");
        let err = "py bullet".parse::<ModelId>().unwrap_err();
        assert!(err.contains("' '"), "{err}");
        assert!("".parse::<ModelId>().is_err());
    }
}
