//! What a janus recording holds and where: shared by the writer and the reader, so the two cannot
//! drift apart.

use crate::models::ModelId;
use crate::trajectory::Sample;

/// Rerun application id of every janus recording.
pub const APPLICATION_ID: &str = "janus";
/// Sequence timeline of cycles (strokes) for every series.
pub const CYCLE_TIMELINE: &str = "cycle";
/// Sequence timeline of physics steps, for the rig at step resolution.
pub const STEP_TIMELINE: &str = "step";
/// Format tag inside [`RECORDED`]; a reader refuses any other.
pub const FORMAT: &str = "janus-recording-1";

/// The scenario as RON (re-parsed on replay).
pub const SCENARIO: &str = "janus/scenario";
/// RON: what cannot be re-derived from the series (see `replay::Recorded`).
pub const RECORDED: &str = "janus/recorded";
/// The verdict table as printed.
pub const VERDICT_TABLE: &str = "janus/verdict";
/// One text document per check, `checks/<check name>`.
pub const CHECKS: &str = "checks";
/// The rig in 3D.
pub const RIG: &str = "rig";

/// One recorded quantity per sample: its name under `plots/` and how to read it off a sample.
pub struct Quantity {
    pub name: &'static str,
    pub get: fn(&Sample) -> f64,
}

/// Every sample field, so a trajectory can be rebuilt exactly from the plots.
pub const QUANTITIES: [Quantity; 8] = [
    Quantity { name: "height_a", get: |s| s.height_a },
    Quantity { name: "height_b", get: |s| s.height_b },
    Quantity { name: "height_difference", get: |s| s.height_difference },
    Quantity { name: "load_fraction_a", get: |s| s.load_fraction_a },
    Quantity { name: "slip_fraction_a", get: |s| s.slip_fraction[0] },
    Quantity { name: "slip_fraction_b", get: |s| s.slip_fraction[1] },
    Quantity { name: "wear_per_cycle_a", get: |s| s.wear_per_cycle[0] },
    Quantity { name: "wear_per_cycle_b", get: |s| s.wear_per_cycle[1] },
];

/// `plots/<quantity>/<model>`: the models of one quantity overlay in one view.
pub fn series_path(quantity: &str, model: ModelId) -> String {
    format!("plots/{quantity}/{}", model.key())
}

/// The sample whose fields are `values` in [`QUANTITIES`] order.
pub fn sample_from(cycle: u64, v: [f64; 8]) -> Sample {
    Sample {
        cycle,
        height_a: v[0],
        height_b: v[1],
        height_difference: v[2],
        load_fraction_a: v[3],
        slip_fraction: [v[4], v[5]],
        wear_per_cycle: [v[6], v[7]],
    }
}
