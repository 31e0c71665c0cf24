//! The rig in rapier3d (f32): `engine.rs` compiled against this crate and float type.

pub use rapier3d as rapier;
pub type Real = f32;
/// The crate and version this precision's rig runs (`EngineRig::engine_version`).
const ENGINE_VERSION: &str = concat!("rapier3d ", env!("JANUS_VERSION_RAPIER3D"));

// The same source as the other precision's on purpose: one rig, two float types.
#[allow(clippy::duplicate_mod)]
#[path = "engine.rs"]
mod engine;
pub use engine::{apply_settings, RapierRig};
