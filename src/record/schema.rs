//! What a janus recording holds and where (its on-disk schema): shared by the writer and the
//! reader, so the two cannot drift apart.

use crate::outcome::{Check, ModelFailure, ModelId, Outcome, RunStatistics, Termination};
use crate::trajectory::{BlockSample, ModelRun, Sample};
use serde::{Deserialize, Serialize};

/// Rerun application id of every janus recording.
pub const APPLICATION_ID: &str = "janus";
/// Sequence timeline of cycles (strokes) for every series.
pub const CYCLE_TIMELINE: &str = "cycle";
/// Sequence timeline of cycles on a log scale, [`LOG_CYCLE_TICKS_PER_DECADE`] log10(cycle + 1):
/// every series is on it too, so a billion-cycle run reads like the paper's Fig. 4 (log cycles)
/// in the viewer. Recordings open on it.
pub const LOG_CYCLE_TIMELINE: &str = "log_cycle";

/// Ticks of [`LOG_CYCLE_TIMELINE`] per decade of cycles. A billion cycles is 1800 ticks: the stock
/// viewer (0.36) opens a time-series view on the whole run only if its data spans at most 2000
/// ticks, and on the 2000 ticks around the time cursor otherwise (its `TimeAxis` view-range
/// default), so on this timeline the first look shows every run up to 1e10 cycles whole.
pub const LOG_CYCLE_TICKS_PER_DECADE: f64 = 200.0;

/// [`LOG_CYCLE_TIMELINE`]'s value at `cycle`.
pub fn log_cycle(cycle: u64) -> i64 {
    (LOG_CYCLE_TICKS_PER_DECADE * (cycle as f64 + 1.0).log10()).round() as i64
}

/// Sequence timeline of physics steps, for the rig at step resolution.
pub const STEP_TIMELINE: &str = "step";
/// Format tag inside [`RECORDED`]; a reader refuses any other.
pub const FORMAT: &str = "janus-recording-2";

/// The scenario as RON (re-parsed on replay).
pub const SCENARIO: &str = "janus/scenario";
/// RON: what cannot be re-derived from the series (see `replay::Recorded`).
pub const RECORDED: &str = "janus/recorded";
/// The verdict table as printed, as a Markdown code block: monospace and unwrapped in the viewer.
pub const VERDICT_TABLE: &str = "janus/verdict";
/// One text document per check, `checks/<check name>`.
pub const CHECKS: &str = "checks";
/// The rig in 3D.
pub const RIG: &str = "rig";

/// One plotted series per sample field: its name under `plots/` and how to read it off a sample.
pub struct Series {
    pub name: &'static str,
    pub get: fn(&Sample) -> f64,
}

/// Every sample field, so a trajectory can be rebuilt exactly from the plots.
pub const SERIES: [Series; 8] = [
    Series { name: "height_a", get: |s| s.blocks[0].height },
    Series { name: "height_b", get: |s| s.blocks[1].height },
    Series { name: "height_difference", get: |s| s.height_difference },
    Series { name: "load_fraction_a", get: |s| s.blocks[0].load_fraction },
    Series { name: "slip_fraction_a", get: |s| s.blocks[0].slip_fraction },
    Series { name: "slip_fraction_b", get: |s| s.blocks[1].slip_fraction },
    Series { name: "wear_per_cycle_a", get: |s| s.blocks[0].wear_per_cycle },
    Series { name: "wear_per_cycle_b", get: |s| s.blocks[1].wear_per_cycle },
];

/// `plots/<series>/<model>`: the models of one series overlay in one view.
pub fn series_path(series: &str, model: ModelId) -> String {
    format!("plots/{series}/{model}")
}

/// What a recording keeps besides the plots: what cannot be re-derived from them. Stored as RON
/// (whose floats read back exactly) in the [`RECORDED`] document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recorded {
    pub format: String,
    /// Where the scenario came from when it was validated.
    pub origin: String,
    pub models: Vec<RecordedModel>,
    pub failure: Option<ModelFailure>,
    /// A stop request cut the scenario short (see `execute::Runs::stopped`).
    pub stopped: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordedModel {
    pub model: ModelId,
    /// For models with a trajectory: the resolution its outcome is read with.
    pub relative_rate_resolution: Option<f64>,
    /// For models with a trajectory: its dH error bound over the run (absent in recordings made
    /// before it existed: then 0, every change counts as resolved).
    #[serde(default)]
    pub height_difference_resolution: Option<f64>,
    pub statistics: Option<RunStatistics>,
    pub termination: Termination,
    pub self_checks: Vec<Check>,
    /// Only for models without a trajectory (the closed forms): their outcome as computed.
    pub outcome: Option<Outcome>,
}

impl Recorded {
    pub fn new(origin: &str) -> Recorded {
        Recorded {
            format: FORMAT.into(),
            origin: origin.into(),
            models: Vec::new(),
            failure: None,
            stopped: false,
        }
    }
}

impl RecordedModel {
    pub fn of(run: &ModelRun) -> RecordedModel {
        RecordedModel {
            model: run.model,
            relative_rate_resolution: run.trajectory.as_ref().map(|t| t.relative_rate_resolution),
            height_difference_resolution: run.trajectory.as_ref().map(|t| t.height_difference_resolution),
            statistics: run.outcome.statistics,
            termination: run.outcome.termination,
            self_checks: run.self_checks.clone(),
            outcome: run.trajectory.is_none().then(|| run.outcome.clone()),
        }
    }
}

/// The sample whose fields are `values` in [`SERIES`] order.
pub fn sample_from(cycle: u64, v: [f64; 8]) -> Sample {
    // A pair's recording holds FN_a/FT only; FN_b/FT is read back as the rest of the load.
    let block = |height, load_fraction, slip_fraction, wear_per_cycle| BlockSample {
        height,
        load_fraction,
        slip_fraction,
        wear_per_cycle,
    };
    Sample {
        cycle,
        height_difference: v[2],
        blocks: vec![block(v[0], v[3], v[4], v[6]), block(v[1], 1.0 - v[3], v[5], v[7])],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stock viewer opens a time-series view on the whole run only while its data spans at
    /// most 2000 ticks of the timeline (rerun 0.36, `TimeAxis` view-range default).
    #[test]
    fn runs_up_to_ten_billion_cycles_fit_the_viewers_whole_run_view_on_the_log_timeline() {
        assert_eq!(log_cycle(0), 0);
        assert_eq!(log_cycle(1_000_000_000), 1800);
        assert!(log_cycle(10_000_000_000) <= 2000);
    }
}
