use super::Observe;
use crate::outcome::ModelId;
use crate::scenario::Scenario;
use crate::trajectory::{ModelRun, Sample};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar per model run on stderr; hidden when stderr is not a terminal.
pub struct Progress {
    bar: Option<ProgressBar>,
}

impl Progress {
    pub fn new() -> Progress {
        Progress { bar: None }
    }
}

impl Default for Progress {
    fn default() -> Self {
        Progress::new()
    }
}

impl Observe for Progress {
    fn init(&mut self, model: ModelId, scenario: &Scenario) {
        let bar = ProgressBar::with_draw_target(Some(scenario.cycles.count()), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{prefix:>24} [{bar:30}] {pos}/{len} cycles ({elapsed})")
                .expect("the template is valid")
                .progress_chars("=> "),
        );
        bar.set_prefix(format!("{} {}", scenario.name, model.name()));
        self.bar = Some(bar);
    }

    fn sample(&mut self, _model: ModelId, sample: &Sample) {
        if let Some(bar) = &self.bar {
            bar.set_position(sample.cycle);
        }
    }

    fn finish(&mut self, _run: &ModelRun) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
