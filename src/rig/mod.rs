//! The engine-neutral rig layer: everything about a simulated Janus rig that is not one engine's.
//! - [`contract`]: the rig contract every engine implements ([`EngineRig`]), what a stroke
//!   measures, why a simulation stops;
//! - [`settings`]: the settings in physical terms every engine reads; [`springs`]: the forces
//!   janus's springs put on the bodies, and the slider's stroke profile;
//! - [`wear`]: the Archard wear hook; `jump`: cycle jumping with its error budget;
//! - [`self_check`]: the engine self-checks against the quasi-static formulas; [`conformance`]:
//!   the one suite of named cases every engine must pass;
//! - [`faults`]: engine faults injected on purpose (`janus sensitivity`);
//! - [`start`] and the runner below: a rig's strokes turned into samples for the executor;
//!   [`model`]: the one model over the contract, which every engine runs as.
//!
//! Each sample is one simulated stroke: the rig measures every block's load and slip, the wear
//! hook turns them into wear per cycle, and cycle jumping carries the worn heights over the batch
//! of cycles that stroke stands for before the next stroke is simulated. An engine's folder
//! (`rapier_model/`) holds its rig and picks it; it imports this layer, never the reverse.

pub mod conformance;
pub mod contract;
pub mod faults;
mod jump;
pub mod model;
pub mod self_check;
pub mod settings;
pub mod springs;
pub mod wear;

use crate::analytic::array::BlockArray;
use crate::analytic::dimensionless::DimensionlessMap;
use crate::execute::{Finished, RigWatch, Start, Stepper};
use crate::observe::RigFrame;
use crate::outcome::{Check, ModelFailure, ModelId, Outcome, RunStatistics, ToleranceSpec};
use crate::scenario::Scenario;
use crate::trajectory::{block_samples, spread, Sample, Trajectory};
use contract::{EngineRig, RigFailure, StrokeMeasurement};
use jump::CycleJumper;
use self_check::HeldBlockSlip;
use settings::RigSettings;
use wear::{Archard, WearHook};

/// The rig measures slips to ~0.2 % and loads to ~0.1 % (the self-checks' targets), so a wear
/// imbalance below 0.2 % of the run's largest wear per cycle cannot be told from zero (a
/// sticking block's creep, for one, sits far below it).
const RIG_RATE_RESOLUTION: f64 = 2e-3;

/// The strokes at a run's end: the last sample's, and single-cycle strokes on from it that
/// measure the per-stroke scatter for the report (`CycleJumper::measure_scatter`): 13 degrees of
/// freedom.
pub const FINAL_STATE_STROKES: u64 = 16;

/// Starts engine rig `R` on `scenario` as model `model`: the self-checks on Table 1's rig and on
/// the scenario's, then the unworn rig, ready to be driven stroke by stroke.
pub fn start<R: EngineRig + 'static>(
    model: ModelId,
    scenario: &Scenario,
    settings: &RigSettings,
    extras: &R::Extras,
) -> Result<Start, ModelFailure> {
    let failure = |e| failure(model, 0, e);
    let array = BlockArray::from_scenario(scenario);
    let mut self_checks = self_check::run::<R>(model, settings, extras).map_err(failure)?;
    self_checks.extend(self_check::run_on_scenario::<R>(model, scenario, settings, extras).map_err(failure)?);
    let mut rig = R::new(&array, settings, extras).map_err(failure)?;
    rig.set_worn_heights(&vec![0.0; array.len()]).map_err(failure)?;
    Ok(Start::Iterating(Box::new(RigRun {
        model,
        hook: Archard::new(&array, &settings.faults),
        jumper: CycleJumper::new(settings.jump_error_budget, scenario.cycles.count()),
        map: scenario.is_paper_pair().then(|| DimensionlessMap::new(&scenario.params())),
        worn_mm: vec![0.0; array.len()],
        array,
        rig,
        engine_version: R::engine_version(extras),
        self_checks,
        held_slip: HeldBlockSlip::new(scenario),
        cycle: 0,
        last_cycle: scenario.cycles.count(),
        pending_jump: None,
        last_jump: None,
        strokes: 0,
        done: false,
        load_scatter: LoadScatter::new(settings.faults.load_scatter, settings.faults.load_scatter_seed),
    })))
}

fn failure(model: ModelId, cycle: u64, e: RigFailure) -> ModelFailure {
    ModelFailure { model, cycle, reason: e.to_string() }
}

struct RigRun<R> {
    model: ModelId,
    array: BlockArray,
    rig: R,
    /// The engine release, as reports name it ([`EngineRig::engine_version`]).
    engine_version: String,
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
    /// The injected per-stroke load scatter, if any (`EngineFaults::load_scatter`).
    load_scatter: Option<LoadScatter>,
}

/// Seeded normal factors 1 + s z on each measured load (a fault).
struct LoadScatter {
    normal: rand_distr::Normal<f64>,
    rng: rand_chacha::ChaCha8Rng,
}

impl LoadScatter {
    fn new(relative: f64, seed: u64) -> Option<LoadScatter> {
        use rand_chacha::rand_core::SeedableRng;
        let normal = rand_distr::Normal::new(0.0, relative).ok().filter(|_| relative > 0.0)?;
        Some(LoadScatter { normal, rng: rand_chacha::ChaCha8Rng::seed_from_u64(seed) })
    }

    fn apply(&mut self, stroke: &mut StrokeMeasurement) {
        use rand_distr::Distribution as _;
        for load in &mut stroke.load_n {
            *load *= 1.0 + self.normal.sample(&mut self.rng);
        }
    }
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

impl<R: EngineRig> RigRun<R> {
    /// One stroke's wear per cycle of each block [mm], the injected load scatter applied first;
    /// counts the stroke.
    fn measured_wear(&mut self, stroke: &mut StrokeMeasurement) -> Vec<f64> {
        if let Some(scatter) = &mut self.load_scatter {
            scatter.apply(stroke);
        }
        self.strokes += 1;
        (0..self.array.len()).map(|i| self.hook.wear_per_cycle_mm(i, stroke)).collect()
    }

    /// The per-stroke scatter for the report (`CycleJumper::measure_scatter`): single-cycle
    /// strokes on from the final state (its first, `final_wear_mm`, measured already), each worn
    /// by the one before as a run without jumps takes them; where nothing wears there (a
    /// zero-wear end), on from the unworn state instead. Not strokes repeated at one state:
    /// MuJoCo repeats a stroke at the same heights to 3e-8 of its load while its rate scatters
    /// from one cycle's heights to the next (engine findings, MuJoCo 4).
    fn measure_scatter(&mut self, cycle: u64, final_wear_mm: Vec<f64>) -> Result<(), ModelFailure> {
        let largest = final_wear_mm.iter().copied().fold(0.0, f64::max);
        let mut worn_mm = self.worn_mm.clone();
        let mut strokes = vec![final_wear_mm];
        if largest <= 1e-3 * self.jumper.largest_wear_mm() {
            worn_mm = vec![0.0; self.array.len()];
            self.rig.set_worn_heights(&worn_mm).map_err(|e| failure(self.model, cycle, e))?;
            strokes.clear();
        }
        while (strokes.len() as u64) < FINAL_STATE_STROKES {
            if let Some(wear_mm) = strokes.last() {
                worn_mm.iter_mut().zip(wear_mm).for_each(|(h, w)| *h += w);
                self.rig.set_worn_heights(&worn_mm).map_err(|e| failure(self.model, cycle, e))?;
            }
            let mut stroke = self.rig.stroke(None).map_err(|e| failure(self.model, cycle, e))?;
            strokes.push(self.measured_wear(&mut stroke));
        }
        self.jumper.measure_scatter(cycle, &strokes, self.array.height_scale_mm());
        Ok(())
    }
}

impl<R: EngineRig> Stepper for RigRun<R> {
    fn relative_rate_resolution(&self) -> f64 {
        RIG_RATE_RESOLUTION
    }

    /// Cycle jumping's estimated error, plus the rig's own, which grows with the signal.
    fn height_difference_resolution(&self, trajectory: &Trajectory) -> f64 {
        let start = trajectory.first().map_or(0.0, |s| s.height_difference);
        let largest_change =
            trajectory.samples().iter().map(|s| (s.height_difference - start).abs()).fold(0.0, f64::max);
        self.jumper.estimated_error() + R::RELATIVE_HEIGHT_DIFFERENCE_ERROR * largest_change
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
            let mut stroke = if watch.watch_stroke(cycle) {
                self.rig.stroke(Some(&mut |frame: &RigFrame| watch.frame(cycle, frame)))
            } else {
                self.rig.stroke(None)
            }
            .map_err(|e| failure(self.model, cycle, e))?;
            let wear_mm = self.measured_wear(&mut stroke);
            self.held_slip.observe(&self.array, &stroke.slip_mm);
            watch.frame(cycle, &self.rig.frame());
            // A batch over its share of the error budget is taken again, shorter, before its
            // end state becomes a sample.
            if let Some(jump) = self.last_jump.take() {
                if !self.jumper.batch_within_share(cycle, &wear_mm, scale) {
                    self.jumper = jump.jumper_before.clone();
                    let shorter = (jump.cycles / 2).max(1);
                    let (cycles, worn_mm) = self.jumper.advance(
                        jump.start_cycle,
                        &jump.worn_before,
                        &jump.wear_before,
                        scale,
                        shorter,
                    );
                    self.pending_jump = Some(Jump { cycles, worn_mm, ..jump });
                    continue;
                }
            }
            let sample = sample_of(&self.array, self.map.is_some(), cycle, &self.worn_mm, &stroke, &wear_mm);
            if cycle >= self.last_cycle {
                self.jumper.finish(cycle, &wear_mm, scale);
                self.measure_scatter(cycle, wear_mm)?;
                self.done = true;
            } else {
                let jumper_before = self.jumper.clone();
                let (cycles, worn_mm) =
                    self.jumper.advance(cycle, &self.worn_mm, &wear_mm, scale, self.last_cycle - cycle);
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
                systematic_jump_error: self.jumper.systematic_error(),
                statistical_jump_error: self.jumper.statistical_error(),
                relative_wear_scatter: self.jumper.relative_scatter(),
            }),
            engine_version: Some(self.engine_version.clone()),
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
