//! The executor: a stop request ends a run at its next sample as `interrupted` (not a failure),
//! keeping what was sampled; later models do not start; every model gets the same observer calls.

mod common;

use janus::cli::models::model;
use janus::execute::{execute, run_models, StopFlag};
use janus::observe::Observe;
use janus::outcome::{ModelId, Termination};
use janus::scenario::Scenario;
use janus::trajectory::{ModelRun, Sample};

/// Requests a stop once it has seen `after` samples, and counts the calls it gets.
struct StopAfter {
    stop: StopFlag,
    after: usize,
    samples: usize,
    last_cycle: u64,
    inits: usize,
    finishes: usize,
}

impl Observe for StopAfter {
    fn init(&mut self, _: ModelId, _: &Scenario) {
        self.inits += 1;
    }
    fn sample(&mut self, _: ModelId, sample: &Sample) {
        self.samples += 1;
        self.last_cycle = sample.cycle;
        if self.samples == self.after {
            self.stop.request();
        }
    }
    fn finish(&mut self, _: &ModelRun) {
        self.finishes += 1;
    }
}

#[test]
fn a_stop_request_ends_the_run_at_the_next_sample_and_keeps_the_samples() {
    let s = common::table1(0.90, 0.95, 100_000);
    let stop = StopFlag::new();
    let mut observer =
        StopAfter { stop: stop.clone(), after: 150, samples: 0, last_cycle: 0, inits: 0, finishes: 0 };
    let run = execute(model(ModelId::Map).as_ref(), &s, &mut observer, &stop).unwrap();
    assert_eq!(run.outcome.termination, Termination::Interrupted);
    assert_eq!(observer.samples, 150, "no sample after the stop");
    // The run ends at the 150th sample (the map may add refining samples before it).
    let trajectory = run.trajectory.unwrap();
    assert_eq!(trajectory.last().unwrap().cycle, observer.last_cycle);
    assert_eq!(run.outcome.cycles, Some(observer.last_cycle));
    assert!(observer.last_cycle < 100_000);
    assert_eq!((observer.inits, observer.finishes), (1, 1));
}

#[test]
fn after_a_stop_no_further_model_starts_and_the_scenario_counts_as_stopped() {
    let s = common::table1(0.90, 0.95, 100_000);
    let stop = StopFlag::new();
    let mut observer =
        StopAfter { stop: stop.clone(), after: 10, samples: 0, last_cycle: 0, inits: 0, finishes: 0 };
    let models = vec![model(ModelId::Map), model(ModelId::ClosedForm)];
    let runs = run_models(&s, &models, &mut observer, &stop);
    assert!(runs.stopped);
    assert_eq!(runs.runs.len(), 1, "the closed form did not start");
    assert_eq!(observer.inits, 1);
}

#[test]
fn an_unstopped_run_completes_with_its_last_sample_at_the_final_cycle() {
    let s = common::table1(0.90, 0.95, 100_000);
    let stop = StopFlag::new();
    let mut observer =
        StopAfter { stop: stop.clone(), after: usize::MAX, samples: 0, last_cycle: 0, inits: 0, finishes: 0 };
    let runs = run_models(&s, &[model(ModelId::Map), model(ModelId::ClosedForm)], &mut observer, &stop);
    assert!(!runs.stopped);
    assert_eq!(runs.runs.len(), 2);
    assert_eq!(runs.runs[0].outcome.termination, Termination::Completed);
    assert_eq!(runs.runs[0].outcome.cycles, Some(100_000));
    assert_eq!((observer.inits, observer.finishes), (2, 2), "closed forms are observed too");
}

#[test]
fn a_settling_run_stops_once_the_map_has_decided_and_the_other_models_run_as_long() {
    // Table 1 settles in zero wear after a few 1e4 cycles; the limit is a billion.
    let mut s = common::table1(0.90, 0.95, 1);
    s.cycles = janus::scenario::Cycles::Settle(janus::scenario::Settle { max: 1_000_000_000 });
    let models = [model(ModelId::Map), model(ModelId::ClosedForm)];
    let runs = run_models(&s, &models, &mut janus::observe::Unobserved, &StopFlag::new());
    let map = &runs.runs[0].outcome;
    assert_eq!(map.regime, janus::outcome::Regime::ZeroWear);
    let needed = map.cycles.unwrap();
    // The same scenario with a fixed count: settled there, and not settled at a tenth of it.
    let fixed = |cycles: u64| {
        let mut f = s.clone();
        f.cycles = cycles.into();
        common::run(ModelId::Map, &f).outcome.regime
    };
    assert_eq!(fixed(needed), janus::outcome::Regime::ZeroWear);
    assert_eq!(fixed(needed / 10), janus::outcome::Regime::Undecided);
    assert!(needed < 200_000, "it stops within twice what deciding needs: {needed}");
    assert_eq!(runs.runs[1].outcome.regime, janus::outcome::Regime::ZeroWear);
    assert!(map.macro_steps.is_some(), "a settling map takes macro steps");

    // On the criterion nothing settles: the map runs to the limit and stays undecided.
    let mut on = common::table1(0.49, 0.50, 1);
    on.cycles = janus::scenario::Cycles::Settle(janus::scenario::Settle { max: 3_000_000 });
    let run = common::run(ModelId::Map, &on);
    assert_eq!(
        (run.outcome.regime, run.outcome.cycles),
        (janus::outcome::Regime::Undecided, Some(3_000_000))
    );
}
