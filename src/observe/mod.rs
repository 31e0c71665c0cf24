//! Watching model runs as they happen (argmin's observer pattern): the progress bar and, later,
//! the recorder plug in here. A model calls `init` once, `sample` for each recorded sample, and
//! `finish` with its result.

mod progress;

pub use progress::Progress;

use crate::models::{ModelId, ModelRun};
use crate::scenario::Scenario;
use crate::trajectory::Sample;

pub trait Observe {
    fn init(&mut self, _model: ModelId, _scenario: &Scenario) {}
    fn sample(&mut self, _model: ModelId, _sample: &Sample) {}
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
    fn finish(&mut self, run: &ModelRun) {
        self.0.iter_mut().for_each(|o| o.finish(run));
    }
}
