//! Per-cycle trajectories: what the iterating models record, decimated so that memory grows only
//! with the logarithm of the cycle count, and the outcomes read off them ([`outcome`]), the same
//! way for every model.

mod analysis;

pub use analysis::{
    has_run_away, height_difference_change, outcome, resolved_change, settle_target, time_constant_threshold,
    RESOLVED_CHANGE_FACTOR, RUNAWAY_LOAD_FRACTION, SETTLE_HEIGHT_DIFFERENCE, SETTLE_TIME_CONSTANT_ERROR,
};

use crate::outcome::{Check, ModelId, Outcome};

/// One model's result on one scenario: what it concluded and, if it iterates cycles, the
/// trajectory that was read from.
#[derive(Debug, Clone)]
pub struct ModelRun {
    pub model: ModelId,
    pub outcome: Outcome,
    pub trajectory: Option<Trajectory>,
    /// The model's checks of itself (the rapier rig's engine configuration), part of the verdict.
    pub self_checks: Vec<Check>,
    /// How long the run took [s], when it ran here (not on replay). Printed by `validate`, kept
    /// out of reports and recordings so that identical runs record identically.
    pub wall_time_s: Option<f64>,
}

/// One block's part of a [`Sample`]. Heights are dimensionless (H = kN h / FT, Eq. 9, the rig's
/// kN); per-cycle quantities belong to the stroke that starts from the sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockSample {
    pub height: f64,
    /// FN / FT.
    pub load_fraction: f64,
    /// S / L.
    pub slip_fraction: f64,
    /// dH in this stroke.
    pub wear_per_cycle: f64,
}

/// The state after `cycle` cycles and the stroke that starts from it, per block in the
/// scenario's order; a pair is the N = 2 case (block a first).
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub cycle: u64,
    /// The height coordinate the outcome is read from: for the paper's pair H_a - H_b as the
    /// model carries it (not recomputed from the two heights); for N blocks or another coupling
    /// the spread max H - min H ([`spread`]).
    pub height_difference: f64,
    pub blocks: Vec<BlockSample>,
}

impl Sample {
    /// The rate of change of [`Sample::height_difference`] in this stroke: d(H_a - H_b)/dn for a
    /// pair, for N blocks the wear of the highest block minus that of the lowest (the spread's
    /// rate, ties broken by the first in order).
    pub fn height_difference_rate(&self) -> f64 {
        if self.blocks.len() == 2 {
            return self.blocks[0].wear_per_cycle - self.blocks[1].wear_per_cycle;
        }
        let by_height = |a: &&BlockSample, b: &&BlockSample| a.height.total_cmp(&b.height);
        let (Some(high), Some(low)) =
            (self.blocks.iter().max_by(by_height), self.blocks.iter().min_by(by_height))
        else {
            return 0.0;
        };
        high.wear_per_cycle - low.wear_per_cycle
    }

    /// FN_a / FT: the first block's load fraction.
    pub fn load_fraction_a(&self) -> f64 {
        self.blocks[0].load_fraction
    }
}

/// The physical scales a stroke's values are divided by to make a [`BlockSample`].
#[derive(Debug, Clone, Copy)]
pub struct SampleScales {
    /// FT/kN [mm] (Eq. 9).
    pub height_scale_mm: f64,
    /// FT [N].
    pub total_load_n: f64,
    /// L [mm].
    pub stroke_mm: f64,
}

/// Every block's sample from one stroke in physical units: worn heights and wear [mm], loads
/// [N], slips [mm].
pub fn block_samples(
    scales: SampleScales,
    worn_mm: &[f64],
    load_n: &[f64],
    slip_mm: &[f64],
    wear_mm: &[f64],
) -> Vec<BlockSample> {
    (0..worn_mm.len())
        .map(|i| BlockSample {
            height: worn_mm[i] / scales.height_scale_mm,
            load_fraction: load_n[i] / scales.total_load_n,
            slip_fraction: slip_mm[i] / scales.stroke_mm,
            wear_per_cycle: wear_mm[i] / scales.height_scale_mm,
        })
        .collect()
}

/// max H - min H over the blocks: the N-block height coordinate (for two blocks |H_a - H_b|).
pub fn spread(blocks: &[BlockSample]) -> f64 {
    let heights = blocks.iter().map(|b| b.height);
    heights.clone().fold(f64::NEG_INFINITY, f64::max) - heights.fold(f64::INFINITY, f64::min)
}

/// Samples in increasing cycle order, the first at cycle 0 and the last at the end of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    samples: Vec<Sample>,
    /// The smallest wear imbalance the model resolves, relative to the largest wear per cycle
    /// of the run: below it, d(H_a - H_b)/dn counts as zero.
    pub relative_rate_resolution: f64,
    /// The model's error bound on dH over this run (absolute, dimensionless): a change of dH within
    /// it cannot be told from the model's own error. Set when the last sample is in
    /// (`execute::Stepper::height_difference_resolution`): a simulated run's error is known only then.
    pub height_difference_resolution: f64,
    /// The blocks' names for an N-block run (or a pair under another coupling than the paper's):
    /// its outcome is then read as one of N blocks ([`outcome`]); `None` for the paper's pair.
    pub block_names: Option<Vec<String>>,
}

impl Trajectory {
    pub fn new(relative_rate_resolution: f64) -> Trajectory {
        Trajectory {
            samples: Vec::new(),
            relative_rate_resolution,
            height_difference_resolution: 0.0,
            block_names: None,
        }
    }

    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// Adds a sample in cycle order (replacing one at the same cycle).
    pub fn insert(&mut self, sample: Sample) {
        match self.samples.binary_search_by_key(&sample.cycle, |s| s.cycle) {
            Ok(i) => self.samples[i] = sample,
            Err(i) => self.samples.insert(i, sample),
        }
    }

    pub fn first(&self) -> Option<&Sample> {
        self.samples.first()
    }

    pub fn last(&self) -> Option<&Sample> {
        self.samples.last()
    }
}

/// Which cycles to sample: every cycle up to `dense_until`, then geometrically spaced with
/// `ratio` between neighbours (about 230 samples per decade at the default 1 %).
#[derive(Debug, Clone, Copy)]
pub struct SampleSchedule {
    pub dense_until: u64,
    pub ratio: f64,
}

impl Default for SampleSchedule {
    fn default() -> Self {
        SampleSchedule { dense_until: 100, ratio: 1.01 }
    }
}

impl SampleSchedule {
    /// The next cycle to sample after `cycle`.
    pub fn next_after(&self, cycle: u64) -> u64 {
        if cycle < self.dense_until {
            cycle + 1
        } else {
            ((cycle as f64 * self.ratio).ceil() as u64).max(cycle + 1)
        }
    }
}
