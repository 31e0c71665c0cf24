//! Studies on top of the models and checks: parameter sweeps over grids or random samples
//! (`definition`, `parameters`), run in parallel and in shards across machines (`run`), their
//! reports and CSV (`report`), the journal that lets a cut-off run resume (`journal`), shard reports merged back into one (`merge`), and the gate's
//! sensitivity to engine faults (`sensitivity`).

pub mod definition;
pub mod journal;
pub mod merge;
pub mod parameters;
pub mod report;
pub mod run;
pub mod sensitivity;

pub use definition::{load, Sweep, SweepError};
pub use run::Shard;
