//! janus: checks a rigid-body engine's model of the "Janus blocks" wear rig against the paper's
//! reduced model. Data flows one way, one module per step (README, "Data flows one way"):
//! scenario -> models (run by `execute`) -> trajectories -> comparison -> report, with `observe`
//! (progress, `record`) watching the runs and `cli` wiring it together. `study` (sweeps, shards,
//! sensitivity) and `figures` build on the whole pipeline. `outcome` is the shared vocabulary
//! and imports nothing of the crate.

pub mod analytic;
#[cfg(feature = "avian")]
pub mod avian_model;
pub mod cli;
pub mod compare;
pub mod execute;
pub mod figures;
#[cfg(feature = "mujoco")]
pub mod mujoco_model;
pub mod observe;
pub mod outcome;
pub mod page;
pub mod process_model;
pub mod rapier_model;
pub mod record;
pub mod report;
pub mod rig;
pub mod scenario;
pub mod study;
pub mod trajectory;
