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
/// The models' colour key: a labelled point per model in its plot colour (`ModelId::rgb`).
pub const MODEL_KEY: &str = "janus/models";

/// What a plotted series reads off a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Field {
    Height(usize),
    LoadFraction(usize),
    SlipFraction(usize),
    WearPerCycle(usize),
    /// The sample's height coordinate: dH for the paper's pair, the spread for N blocks.
    HeightDifference,
}

impl Field {
    /// The block it belongs to, if one.
    pub fn block(self) -> Option<usize> {
        match self {
            Field::Height(i) | Field::LoadFraction(i) | Field::SlipFraction(i) | Field::WearPerCycle(i) => {
                Some(i)
            }
            Field::HeightDifference => None,
        }
    }

    pub fn get(self, s: &Sample) -> f64 {
        match self {
            Field::Height(i) => s.blocks[i].height,
            Field::LoadFraction(i) => s.blocks[i].load_fraction,
            Field::SlipFraction(i) => s.blocks[i].slip_fraction,
            Field::WearPerCycle(i) => s.blocks[i].wear_per_cycle,
            Field::HeightDifference => s.height_difference,
        }
    }
}

/// One plotted series: its name under `plots/` and the sample field it plots.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    pub field: Field,
}

impl Series {
    /// The time-series view it is drawn in: its name's first part (`load_fraction/p1` is in
    /// `load_fraction`, with every other block's).
    pub fn view(&self) -> &str {
        self.name.split('/').next().unwrap_or(&self.name)
    }
}

/// The plotted series of a trajectory, enough to rebuild it exactly.
/// - The paper's pair (`block_names` `None`): the eight series it has always had, `height_a`,
///   `height_b`, `height_difference`, `load_fraction_a`, `slip_fraction_a`/`_b`,
///   `wear_per_cycle_a`/`_b` (FN_b/FT is the rest of the load), one view each.
/// - N blocks: `load_fraction/<block>`, `height/<block>`, `slip_fraction/<block>`,
///   `wear_per_cycle/<block>` for every block and the spread `height_spread`: one view per
///   quantity, every block's and model's series overlaid in it.
pub fn series(block_names: Option<&[String]>) -> Vec<Series> {
    let one = |name: &str, field| Series { name: name.to_string(), field };
    let Some(names) = block_names else {
        return vec![
            one("height_a", Field::Height(0)),
            one("height_b", Field::Height(1)),
            one("height_difference", Field::HeightDifference),
            one("load_fraction_a", Field::LoadFraction(0)),
            one("slip_fraction_a", Field::SlipFraction(0)),
            one("slip_fraction_b", Field::SlipFraction(1)),
            one("wear_per_cycle_a", Field::WearPerCycle(0)),
            one("wear_per_cycle_b", Field::WearPerCycle(1)),
        ];
    };
    type PerBlock = fn(usize) -> Field;
    let per_block: [(&str, PerBlock); 4] = [
        ("load_fraction", Field::LoadFraction),
        ("height", Field::Height),
        ("slip_fraction", Field::SlipFraction),
        ("wear_per_cycle", Field::WearPerCycle),
    ];
    let mut series: Vec<Series> = per_block
        .iter()
        .flat_map(|(quantity, field)| {
            names.iter().enumerate().map(move |(i, name)| one(&format!("{quantity}/{name}"), field(i)))
        })
        .collect();
    series.insert(names.len() * 2, one("height_spread", Field::HeightDifference));
    series
}

/// The views of `series`, each once, in the order they first appear.
pub fn views<'a>(series: impl IntoIterator<Item = &'a Series>) -> Vec<String> {
    let mut views: Vec<String> = Vec::new();
    for s in series {
        if !views.iter().any(|v| v == s.view()) {
            views.push(s.view().to_string());
        }
    }
    views
}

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
    /// For a rig: the engine release it ran on (absent in recordings made before it existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_version: Option<String>,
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
            engine_version: run.outcome.engine_version.clone(),
            termination: run.outcome.termination,
            self_checks: run.self_checks.clone(),
            outcome: run.trajectory.is_none().then(|| run.outcome.clone()),
        }
    }
}

/// The sample of `blocks` blocks whose `series` have `values` (in the same order).
pub fn sample_from(series: &[Series], blocks: usize, cycle: u64, values: &[f64]) -> Sample {
    let zero = BlockSample { height: 0.0, load_fraction: 0.0, slip_fraction: 0.0, wear_per_cycle: 0.0 };
    let mut sample = Sample { cycle, height_difference: 0.0, blocks: vec![zero; blocks] };
    for (s, &v) in series.iter().zip(values) {
        match s.field {
            Field::Height(i) => sample.blocks[i].height = v,
            Field::LoadFraction(i) => sample.blocks[i].load_fraction = v,
            Field::SlipFraction(i) => sample.blocks[i].slip_fraction = v,
            Field::WearPerCycle(i) => sample.blocks[i].wear_per_cycle = v,
            Field::HeightDifference => sample.height_difference = v,
        }
    }
    // A pair's recording holds FN_a/FT only; FN_b/FT is read back as the rest of the load.
    if !series.iter().any(|s| s.field == Field::LoadFraction(1)) {
        sample.blocks[1].load_fraction = 1.0 - sample.blocks[0].load_fraction;
    }
    sample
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

    fn sample(blocks: usize) -> Sample {
        let block = |i: usize| BlockSample {
            height: 0.1 * i as f64 + 0.01,
            load_fraction: 1.0 / blocks as f64,
            slip_fraction: 0.5 + 0.1 * i as f64,
            wear_per_cycle: 1e-6 * (i + 1) as f64,
        };
        Sample { cycle: 7, height_difference: 0.3, blocks: (0..blocks).map(block).collect() }
    }

    /// Every field of a sample is on some plot and reads back exactly, for the pair and for N.
    #[test]
    fn samples_read_back_from_their_series_exactly() {
        let names: Vec<String> = ["p1", "p2", "p3"].map(String::from).to_vec();
        for (names, blocks) in [(None, 2), (Some(&names[..]), 3), (Some(&names[..2]), 2)] {
            let series = series(names);
            let original = sample(blocks);
            let values: Vec<f64> = series.iter().map(|s| s.field.get(&original)).collect();
            assert_eq!(sample_from(&series, blocks, 7, &values), original, "{names:?}");
        }
    }

    #[test]
    fn the_pair_keeps_its_eight_series_and_n_blocks_get_one_view_per_quantity() {
        let pair = series(None);
        assert_eq!(views(&pair), pair.iter().map(|s| s.name.clone()).collect::<Vec<_>>());
        let names: Vec<String> = ["p1", "p2", "p3", "p4"].map(String::from).to_vec();
        let four = series(Some(&names));
        assert_eq!(four.len(), 4 * 4 + 1);
        assert_eq!(
            views(&four),
            ["load_fraction", "height", "height_spread", "slip_fraction", "wear_per_cycle"]
        );
        assert!(four.iter().any(|s| s.name == "load_fraction/p4" && s.field == Field::LoadFraction(3)));
    }
}
