//! The Janus rig in MuJoCo as a model: the engine code (`engine.rs`) and MuJoCo's own settings
//! (`settings`), on the engine-neutral rig layer (`crate::rig`), run as a model by
//! `rig::model::RigModel`.

pub mod engine;
pub mod settings;

/// The rig's dH error without cycle jumping, relative to the largest |dH - dH(0)| of the run
/// (part of the run's dH error bound); taken as rapier's.
pub const MUJOCO_RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = 1e-3;
