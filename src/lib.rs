//! janus: checks a rigid-body engine's model of the "Janus blocks" wear rig against the paper's
//! reduced model. Data flows scenario -> models -> trajectories -> comparison -> report.

pub mod analytic;
pub mod cli;
pub mod compare;
pub mod models;
pub mod observe;
pub mod rapier_model;
pub mod record;
pub mod report;
pub mod scenario;
pub mod trajectory;
