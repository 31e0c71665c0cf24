//! The Janus rig in rapier3d as a model, in two precisions from one source: the rig's interface
//! (`rig`) and its engine code (`engine.rs`, compiled for f64 in `engine_f64` and for f32 in
//! `engine_f32`), the wear hook (`wear`), cycle jumping (`jump`), the engine self-checks
//! (`self_check`) and the run settings (`settings`).
//!
//! Each sample is one simulated stroke: the rig measures every block's load and slip, the wear
//! hook turns them into wear per cycle, and cycle jumping carries the worn heights over the batch
//! of cycles that stroke stands for before the next stroke is simulated.

pub mod engine_f32;
pub mod engine_f64;
pub mod faults;
mod jump;
pub mod rig;
pub mod self_check;
pub mod settings;
pub mod wear;

use crate::analytic::array::BlockArray;
use crate::analytic::dimensionless::DimensionlessMap;
use crate::execute::{Finished, Model, RigWatch, Start, Stepper};
use crate::observe::RigFrame;
use crate::outcome::{Check, ModelFailure, ModelId, Outcome, RunStatistics, ToleranceSpec};
use crate::scenario::Scenario;
use crate::trajectory::{block_samples, spread, Sample, Trajectory};
use jump::CycleJumper;
use rig::{EngineRig, RigFailure, StrokeMeasurement};
use self_check::HeldBlockSlip;
use settings::RapierSettings;
use wear::{Archard, WearHook};

/// The rig measures slips to ~0.2 % and loads to ~0.1 % (the self-checks' targets), so a wear
/// imbalance below 0.2 % of the run's largest wear per cycle cannot be told from zero (a
/// sticking block's creep, for one, sits far below it).
const RAPIER_RATE_RESOLUTION: f64 = 2e-3;

/// The rig's dH error without cycle jumping, relative to the largest |dH - dH(0)| of the run: its
/// loads carry ~1e-5 relative error (contact compliance in series with kN), about 1e-4 of the wear
/// imbalance, and the height difference keeps that relative size as it grows. Measured on every
/// stroke of a bifurcating run (fast_wear, 200 strokes): 3.9e-5 in f64, 5.3e-5 in f32
/// (tests/rapier.rs, `the_unjumped_rig_reproduces_the_map`, which holds the rig to this bound).
pub const RAPIER_RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = 1e-3;

/// The engine's floating-point precision: rapier3d-f64 or rapier3d (f32).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Precision {
    #[default]
    F64,
    F32,
}

/// The rapier rig as a model; `faults` is empty except in `janus sensitivity`.
#[derive(Debug, Clone, Copy, Default)]
pub struct RapierModel {
    pub precision: Precision,
    pub faults: faults::EngineFaults,
}

impl Model for RapierModel {
    fn id(&self) -> ModelId {
        match self.precision {
            Precision::F64 => ModelId::Rapier,
            Precision::F32 => ModelId::RapierF32,
        }
    }

    fn start(&self, scenario: &Scenario) -> Result<Start, ModelFailure> {
        match self.precision {
            Precision::F64 => self.start_with::<engine_f64::RapierRig>(scenario),
            Precision::F32 => self.start_with::<engine_f32::RapierRig>(scenario),
        }
    }
}

impl RapierModel {
    fn start_with<R: EngineRig + 'static>(&self, scenario: &Scenario) -> Result<Start, ModelFailure> {
        let model = self.id();
        let failure = |e| failure(model, 0, e);
        let array = BlockArray::from_scenario(scenario);
        let settings =
            RapierSettings { faults: self.faults, ..RapierSettings::from_overrides(&scenario.rapier) };
        let mut self_checks = self_check::run::<R>(model, &settings).map_err(failure)?;
        self_checks.extend(self_check::run_on_scenario::<R>(model, scenario, &settings).map_err(failure)?);
        let mut rig = R::new(&array, &settings);
        rig.set_worn_heights(&vec![0.0; array.len()]).map_err(failure)?;
        Ok(Start::Iterating(Box::new(RapierRun {
            model,
            hook: Archard::new(&array, &settings.faults),
            jumper: CycleJumper::new(settings.jump_error_budget, scenario.cycles.count()),
            map: scenario.is_paper_pair().then(|| DimensionlessMap::new(&scenario.params())),
            worn_mm: vec![0.0; array.len()],
            array,
            rig,
            self_checks,
            held_slip: HeldBlockSlip::new(scenario),
            cycle: 0,
            last_cycle: scenario.cycles.count(),
            pending_jump: None,
            last_jump: None,
            strokes: 0,
            done: false,
        })))
    }
}

fn failure(model: ModelId, cycle: u64, e: RigFailure) -> ModelFailure {
    ModelFailure { model, cycle, reason: e.to_string() }
}

struct RapierRun<R> {
    model: ModelId,
    array: BlockArray,
    rig: R,
    hook: Archard,
    jumper: CycleJumper,
    /// The paper pair's reduced map, for the stability of a steady-wear end state (N blocks: the
    /// rigid platen's growth rates, `array::steady`).
    map: Option<DimensionlessMap>,
    self_checks: Vec<Check>,
    held_slip: HeldBlockSlip,
    /// The cycle the next stroke starts at.
    cycle: u64,
    last_cycle: u64,
    worn_mm: Vec<f64>,
    /// The batch the last stroke stands for, to be applied before the next stroke.
    pending_jump: Option<Jump>,
    /// The batch just applied, until the stroke at its end has accepted it.
    last_jump: Option<Jump>,
    /// Strokes simulated, those of batches taken again included.
    strokes: u64,
    done: bool,
}

/// One batch of cycles and what is needed to take it again, shorter.
#[derive(Debug, Clone)]
struct Jump {
    start_cycle: u64,
    cycles: u64,
    /// Worn heights at its end.
    worn_mm: Vec<f64>,
    jumper_before: CycleJumper,
    worn_before: Vec<f64>,
    wear_before: Vec<f64>,
}

impl<R: EngineRig> Stepper for RapierRun<R> {
    fn relative_rate_resolution(&self) -> f64 {
        RAPIER_RATE_RESOLUTION
    }

    /// Cycle jumping's estimated error, plus the rig's own, which grows with the signal.
    fn height_difference_resolution(&self, trajectory: &Trajectory) -> f64 {
        let start = trajectory.first().map_or(0.0, |s| s.height_difference);
        let largest_change =
            trajectory.samples().iter().map(|s| (s.height_difference - start).abs()).fold(0.0, f64::max);
        self.jumper.estimated_error() + RAPIER_RELATIVE_HEIGHT_DIFFERENCE_ERROR * largest_change
    }

    fn next_sample(&mut self, watch: &mut dyn RigWatch) -> Result<Option<Sample>, ModelFailure> {
        if self.done {
            return Ok(None);
        }
        let scale = self.array.height_scale_mm();
        loop {
            if let Some(jump) = self.pending_jump.take() {
                self.cycle = jump.start_cycle + jump.cycles;
                self.worn_mm.clone_from(&jump.worn_mm);
                self.rig.set_worn_heights(&jump.worn_mm).map_err(|e| failure(self.model, self.cycle, e))?;
                self.last_jump = Some(jump);
            }
            let cycle = self.cycle;
            let stroke = if watch.watch_stroke(cycle) {
                self.rig.stroke(Some(&mut |frame: &RigFrame| watch.frame(cycle, frame)))
            } else {
                self.rig.stroke(None)
            }
            .map_err(|e| failure(self.model, cycle, e))?;
            self.strokes += 1;
            self.held_slip.observe(&self.array, &stroke.slip_mm);
            watch.frame(cycle, &self.rig.frame());
            let wear_mm: Vec<f64> =
                (0..self.array.len()).map(|i| self.hook.wear_per_cycle_mm(i, &stroke)).collect();
            // A batch over its share of the error budget is taken again, shorter, before its
            // end state becomes a sample.
            if let Some(jump) = self.last_jump.take() {
                if !self.jumper.batch_within_share(&wear_mm, scale) {
                    self.jumper = jump.jumper_before.clone();
                    let shorter = (jump.cycles / 2).max(1);
                    let (cycles, worn_mm) =
                        self.jumper.advance(&jump.worn_before, &jump.wear_before, scale, shorter);
                    self.pending_jump = Some(Jump { cycles, worn_mm, ..jump });
                    continue;
                }
            }
            let sample = sample_of(&self.array, self.map.is_some(), cycle, &self.worn_mm, &stroke, &wear_mm);
            if cycle >= self.last_cycle {
                self.jumper.finish(&wear_mm, scale);
                self.done = true;
            } else {
                let jumper_before = self.jumper.clone();
                let (cycles, worn_mm) =
                    self.jumper.advance(&self.worn_mm, &wear_mm, scale, self.last_cycle - cycle);
                self.pending_jump = Some(Jump {
                    start_cycle: cycle,
                    cycles,
                    worn_mm,
                    jumper_before,
                    worn_before: self.worn_mm.clone(),
                    wear_before: wear_mm,
                });
            }
            return Ok(Some(sample));
        }
    }

    fn finish(&mut self, _trajectory: &mut Trajectory) -> Result<Finished, ModelFailure> {
        Ok(Finished {
            statistics: Some(RunStatistics {
                strokes_simulated: self.strokes,
                physics_steps: self.rig.steps(),
                estimated_jump_error: self.jumper.estimated_error(),
            }),
            self_checks: {
                // Cycle jumping's total estimated dH error against its budget.
                let budget = ToleranceSpec::Absolute(self.jumper.budget());
                let mut checks = std::mem::take(&mut self.self_checks);
                checks.extend(self.held_slip.checks(self.model, &self.array));
                checks.push(Check::number(
                    format!("{}.jump_error", self.model),
                    0.0,
                    self.jumper.estimated_error(),
                    budget,
                ));
                checks
            },
            macro_steps: None,
        })
    }

    fn fixed_point_growth_rate(&self, outcome: &Outcome) -> Option<f64> {
        crate::analytic::fixed_point_growth_rate(self.map.as_ref(), &self.array, outcome)
    }
}

/// The sample of one stroke; its height coordinate is dH for the paper's pair, else the spread.
fn sample_of(
    array: &BlockArray,
    pair: bool,
    cycle: u64,
    worn_mm: &[f64],
    s: &StrokeMeasurement,
    wear_mm: &[f64],
) -> Sample {
    let blocks = block_samples(array.sample_scales(), worn_mm, &s.load_n, &s.slip_mm, wear_mm);
    let height_difference =
        if pair { (worn_mm[0] - worn_mm[1]) / array.height_scale_mm() } else { spread(&blocks) };
    Sample { cycle, height_difference, blocks }
}
