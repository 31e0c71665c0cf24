//! The Janus rig in rapier3d as a model, in two precisions from one source: the engine code
//! (`engine.rs`, compiled for f64 in `engine_f64` and for f32 in `engine_f32`) and rapier's own
//! settings (`settings`). The rig contract, the wear hook, cycle jumping, the runner and the
//! self-checks are engine-neutral (`crate::rig`); each precision's rig runs as a model by
//! `rig::model::RigModel`.

pub mod engine_f32;
pub mod engine_f64;
pub mod settings;

/// The rig's dH error without cycle jumping, relative to the largest |dH - dH(0)| of the run: its
/// loads carry ~1e-5 relative error (contact compliance in series with kN), about 1e-4 of the wear
/// imbalance, and the height difference keeps that relative size as it grows. Measured on every
/// stroke of a bifurcating run (fast_wear, 200 strokes): 3.9e-5 in f64, 5.3e-5 in f32
/// (tests/rapier.rs, `the_unjumped_rig_reproduces_the_map`, which holds the rig to this bound).
pub const RAPIER_RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = 1e-3;
