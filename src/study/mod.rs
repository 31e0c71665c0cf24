//! Studies on top of the models and checks: parameter sweeps over grids or random samples
//! (`definition`, `parameters`), run in parallel and in shards across machines (`run`), their
//! reports and CSV (`report`), and shard reports merged back into one (`merge`).

pub mod definition;
pub mod merge;
pub mod parameters;
pub mod report;
pub mod run;

pub use definition::{load, Sweep, SweepError};
pub use run::Shard;
