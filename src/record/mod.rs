//! Recordings of validation runs as Rerun `.rrd` files (`janus validate --rrd`), and reading them
//! back to re-check a run without re-simulating it (`janus replay`).
//!
//! A recording holds, per scenario: the scenario text, every model's samples as plots on the
//! `cycle` timeline, the rapier rig in 3D (at rest after every simulated stroke, and step by step
//! for a few representative strokes on the `step` timeline), the verdict table and each check.

pub mod replay;
pub mod schema;
mod sweep;
mod writer;

pub use replay::ReplayError;
pub use sweep::SweepRecorder;
pub use writer::{recording_path, Recorder, RecordingError, Sink};
