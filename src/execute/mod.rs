//! The executor: the one loop every model shares. A model supplies how to start a run and, if it
//! iterates cycles, how to get from one sample to the next ([`Stepper`]); the executor owns
//! everything around that: the observers, the stop flag, building the trajectory, reading the
//! outcome off it, and timing. A stop request ends a run as [`Termination::Interrupted`] with
//! the samples it has; it is not a failure.

pub mod pool;
mod stop;

pub use stop::StopFlag;

use crate::observe::{Observe, RigFrame};
use crate::outcome::{
    Check, MacroStepStatistics, ModelFailure, ModelId, Outcome, RunStatistics, Termination,
};
use crate::scenario::Scenario;
use crate::trajectory::{self, ModelRun, Sample, Trajectory};
use std::time::Instant;

/// A model of the Janus rig: turns a scenario into an outcome. Models are shared by the threads
/// of a sweep; each run builds its own state in `start`.
pub trait Model: Send + Sync {
    fn id(&self) -> ModelId;
    /// Prepares a run. A failure here (a rig that cannot be built) is reported at cycle 0.
    fn start(&self, scenario: &Scenario) -> Result<Start, ModelFailure>;
    /// Why the model has nothing to say about `scenario` (a coupling without a closed form), if
    /// so: the executor then leaves it out and the reason is reported as a note.
    fn not_applicable(&self, _scenario: &Scenario) -> Option<String> {
        None
    }
}

/// How a model runs.
pub enum Start {
    /// The outcome is known without iterating (closed forms).
    Closed(Box<Outcome>),
    /// The model iterates cycles; the executor drives it sample by sample.
    Iterating(Box<dyn Stepper>),
}

/// An iterating model's run in progress.
pub trait Stepper {
    /// The smallest wear imbalance the model resolves, relative to the run's largest wear per
    /// cycle (see `trajectory::outcome`).
    fn relative_rate_resolution(&self) -> f64;
    /// The model's error bound on dH over the run (absolute, dimensionless): a change of dH
    /// within it is not resolved. Asked once, after the last sample, with the samples so far.
    fn height_difference_resolution(&self, trajectory: &Trajectory) -> f64;
    /// The next sample: the state at cycle 0 on the first call, then at each later cycle the
    /// model chooses to sample, the last at the scenario's final cycle; `None` after that.
    fn next_sample(&mut self, rig: &mut dyn RigWatch) -> Result<Option<Sample>, ModelFailure>;
    /// Called once after the last sample (or after an interruption): the model may add samples
    /// to the trajectory (the map resolves its time-constant crossing) and reports its costs and
    /// self-checks.
    fn finish(&mut self, trajectory: &mut Trajectory) -> Result<Finished, ModelFailure>;
    /// For a steady-wear end: how a perturbation of the fixed point the run ended on grows per
    /// cycle (the pair: d(dH_{n+1})/d(dH_n) - 1 of the reduced map there; N blocks: the largest
    /// of the N - 1 growth rates, docs/couplings.md). `None` where there is no such rate.
    fn fixed_point_growth_rate(&self, outcome: &Outcome) -> Option<f64>;
    /// Asked when the last sample is in: whether the run goes on (a settling map that has not
    /// settled, `cycles: Settle(max)`); `next_sample` then continues from where it stopped.
    fn extend(&mut self, _trajectory: &Trajectory) -> bool {
        false
    }
}

/// What an iterating model adds to its outcome at the end.
#[derive(Debug, Clone, Default)]
pub struct Finished {
    pub statistics: Option<RunStatistics>,
    /// The engine release a rig ran (`rig::contract::EngineRig::engine_version`).
    pub engine_version: Option<String>,
    pub macro_steps: Option<MacroStepStatistics>,
    pub self_checks: Vec<Check>,
}

/// What a simulating model may show of its rig while it steps (the observers' `watch_stroke`
/// and `rig_frame`, bound to one model run).
pub trait RigWatch {
    /// Whether to send a frame after every physics step of the stroke starting at `cycle`.
    fn watch_stroke(&mut self, cycle: u64) -> bool;
    fn frame(&mut self, cycle: u64, frame: &RigFrame);
}

struct BoundWatch<'a> {
    observer: &'a mut dyn Observe,
    model: ModelId,
    total_cycles: u64,
}

impl RigWatch for BoundWatch<'_> {
    fn watch_stroke(&mut self, cycle: u64) -> bool {
        self.observer.watch_stroke(self.model, cycle, self.total_cycles)
    }
    fn frame(&mut self, cycle: u64, frame: &RigFrame) {
        self.observer.rig_frame(self.model, cycle, frame);
    }
}

/// Runs one model on one scenario.
pub fn execute(
    model: &dyn Model,
    scenario: &Scenario,
    observer: &mut dyn Observe,
    stop: &StopFlag,
) -> Result<ModelRun, ModelFailure> {
    let started = Instant::now();
    let id = model.id();
    observer.init(id, scenario);
    let mut run = match model.start(scenario)? {
        Start::Closed(outcome) => {
            let outcome = *outcome;
            ModelRun { model: id, outcome, trajectory: None, self_checks: Vec::new(), wall_time_s: None }
        }
        Start::Iterating(mut stepper) => {
            let mut trajectory = Trajectory::new(stepper.relative_rate_resolution());
            trajectory.block_names = scenario.block_names();
            let mut watch =
                BoundWatch { observer: &mut *observer, model: id, total_cycles: scenario.cycles.count() };
            let mut termination = Termination::Completed;
            // The first sample is always taken, so that even an interrupted run has a trajectory.
            loop {
                while let Some(sample) = stepper.next_sample(&mut watch)? {
                    watch.observer.sample(id, &sample);
                    trajectory.insert(sample);
                    if stop.requested() {
                        termination = Termination::Interrupted;
                        break;
                    }
                }
                trajectory.height_difference_resolution = stepper.height_difference_resolution(&trajectory);
                if termination == Termination::Interrupted || !stepper.extend(&trajectory) {
                    break;
                }
            }
            let finished = stepper.finish(&mut trajectory)?;
            let mut outcome = trajectory::outcome(&trajectory);
            outcome.statistics = finished.statistics;
            outcome.engine_version = finished.engine_version;
            outcome.macro_steps = finished.macro_steps;
            outcome.termination = termination;
            let growth = stepper.fixed_point_growth_rate(&outcome);
            outcome.set_fixed_point_growth_rate(growth);
            ModelRun {
                model: id,
                outcome,
                trajectory: Some(trajectory),
                self_checks: finished.self_checks,
                wall_time_s: None,
            }
        }
    };
    run.wall_time_s = Some(started.elapsed().as_secs_f64());
    observer.finish(&run);
    Ok(run)
}

/// Every model's run on one scenario, and the first failure if a simulation blew up.
#[derive(Debug, Clone)]
pub struct Runs {
    pub runs: Vec<ModelRun>,
    pub failure: Option<ModelFailure>,
    /// A stop request cut this scenario short: a run was interrupted or a model did not start.
    pub stopped: bool,
    /// The models that do not apply to the scenario, each with why ([`Start::NotApplicable`]).
    pub not_applicable: Vec<(ModelId, String)>,
}

/// Runs `models` one after another on the scenario. A failed model does not stop the others; a
/// stop request does (the interrupted run is kept, later models do not start; a model that fails
/// after the request counts as stopped). With `cycles:
/// Settle(max)` the map, which comes first, runs until it settles, and the models after it run
/// for the cycles it needed.
pub fn run_models<M: std::borrow::Borrow<dyn Model>>(
    scenario: &Scenario,
    models: &[M],
    observer: &mut dyn Observe,
    stop: &StopFlag,
) -> Runs {
    let mut runs = Vec::with_capacity(models.len());
    let mut failure = None;
    let mut settled: Option<Scenario> = None;
    let mut not_applicable = Vec::new();
    for model in models {
        if stop.requested() {
            break;
        }
        if let Some(reason) = model.borrow().not_applicable(scenario) {
            not_applicable.push((model.borrow().id(), reason));
            continue;
        }
        match execute(model.borrow(), settled.as_ref().unwrap_or(scenario), observer, stop) {
            Ok(run) => {
                if scenario.cycles.settles() && run.model == ModelId::Map {
                    let needed = run.outcome.cycles.unwrap_or(scenario.cycles.count());
                    settled = Some(Scenario { cycles: needed.into(), ..scenario.clone() });
                }
                runs.push(run);
            }
            Err(e) => failure = failure.or(Some(e)),
        }
    }
    // A model that failed once a stop was requested was most likely cut off by it (an external
    // engine's wait for its adapter ends a second after the signal: `protocol::STOP_GRACE`).
    let stopped = runs.len() + usize::from(failure.is_some()) + not_applicable.len() < models.len()
        || runs.iter().any(|r| r.outcome.termination == Termination::Interrupted)
        || (failure.is_some() && stop.requested());
    Runs { runs, failure, stopped, not_applicable }
}
