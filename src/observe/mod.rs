//! Watching model runs as they happen, in the shape of argmin's observers: the executor
//! (`crate::execute`) calls `init` once per model run, `sample` for every recorded sample and
//! `finish` with the result; the progress bar and the recorder plug in here. A model that
//! simulates a rig also offers its geometry: at rest after every stroke, and after every physics
//! step of the strokes an observer asks to watch (`watch_stroke` is its mode: how often it wants
//! step-level frames).

mod frame;
mod progress;

pub use frame::{BlockFrame, RigFrame};
pub use progress::Progress;

use crate::outcome::ModelId;
use crate::scenario::Scenario;
use crate::trajectory::{ModelRun, Sample};

/// An observer of model runs. Every method has an empty default, so an observer implements only
/// what it watches.
pub trait Observe {
    /// A model starts a run of `scenario`.
    fn init(&mut self, _model: ModelId, _scenario: &Scenario) {}
    /// A sample was recorded (samples arrive in increasing cycle order).
    fn sample(&mut self, _model: ModelId, _sample: &Sample) {}
    /// Whether to see every physics step of the stroke that starts at `cycle` (of `total_cycles`).
    fn watch_stroke(&mut self, _model: ModelId, _cycle: u64, _total_cycles: u64) -> bool {
        false
    }
    /// The rig during a watched stroke, or at rest after any stroke (`cycle` is the stroke's).
    fn rig_frame(&mut self, _model: ModelId, _cycle: u64, _frame: &RigFrame) {}
    /// The run ended (completed or interrupted); `run` is what it produced.
    fn finish(&mut self, _run: &ModelRun) {}
}

/// Watches nothing.
pub struct Unobserved;

impl Observe for Unobserved {}

/// Passes every call on to each observer in turn.
pub struct Observers<'a>(pub Vec<&'a mut dyn Observe>);

impl Observe for Observers<'_> {
    fn init(&mut self, model: ModelId, scenario: &Scenario) {
        self.0.iter_mut().for_each(|o| o.init(model, scenario));
    }
    fn sample(&mut self, model: ModelId, sample: &Sample) {
        self.0.iter_mut().for_each(|o| o.sample(model, sample));
    }
    fn watch_stroke(&mut self, model: ModelId, cycle: u64, total_cycles: u64) -> bool {
        // Every observer is asked, so each can keep its own schedule.
        self.0.iter_mut().fold(false, |any, o| o.watch_stroke(model, cycle, total_cycles) | any)
    }
    fn rig_frame(&mut self, model: ModelId, cycle: u64, frame: &RigFrame) {
        self.0.iter_mut().for_each(|o| o.rig_frame(model, cycle, frame));
    }
    fn finish(&mut self, run: &ModelRun) {
        self.0.iter_mut().for_each(|o| o.finish(run));
    }
}
