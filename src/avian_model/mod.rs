//! The Janus rig in avian3d (f64) as a model: the engine code (`engine.rs`) and avian's own
//! settings (`settings`), on the engine-neutral rig layer (`crate::rig`), run as a model by
//! `rig::model::RigModel`.

pub mod engine;
pub mod settings;

/// The rig's dH error without cycle jumping, relative to the largest |dH - dH(0)| of the run
/// (part of the run's dH error bound); taken as rapier's. Measured: after 2000 cycles of
/// `above_criterion.ron`, avian's dH is 6e-5 of its change away from the map's
/// (tests/avian_findings.rs), and every shipped scenario agrees (docs/conformance.md).
pub const AVIAN_RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = 1e-3;
