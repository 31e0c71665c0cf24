//! Watching model runs as they happen (argmin's observer pattern): the progress bar and the
//! recorder plug in here. A model calls `init` once, `sample` for each recorded sample, and
//! `finish` with its result. A model that simulates a rig also offers it frame by frame: after
//! every stroke, and after every step of the strokes the observer asks to watch (its mode).

mod interrupt;
mod progress;

pub use interrupt::{install_interrupt_handler, interrupted};
pub use progress::Progress;

use crate::models::{ModelId, ModelRun};
use crate::rapier_model::rig::RigFrame;
use crate::scenario::Scenario;
use crate::trajectory::Sample;

pub trait Observe {
    fn init(&mut self, _model: ModelId, _scenario: &Scenario) {}
    fn sample(&mut self, _model: ModelId, _sample: &Sample) {}
    /// Whether to see every step of the stroke that starts at `cycle` (of `total_cycles`).
    fn watch_stroke(&mut self, _model: ModelId, _cycle: u64, _total_cycles: u64) -> bool {
        false
    }
    /// The rig during a watched stroke, or at rest after any stroke (`cycle` is the stroke's).
    fn rig_frame(&mut self, _model: ModelId, _cycle: u64, _frame: &RigFrame) {}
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
