//! The iterated map as a model: runs [`DimensionlessMap`] for the scenario's cycles, sampling on
//! a [`SampleSchedule`] and at every clamp change, then replays the one stretch that holds the
//! time-constant crossing cycle by cycle so that the crossing is exact.

use crate::analytic::dimensional;
use crate::analytic::dimensionless::{DimensionlessMap, MapState};
use crate::models::{Model, ModelFailure, ModelId, ModelRun};
use crate::observe::Observe;
use crate::scenario::{Params, Scenario};
use crate::trajectory::{self, Sample, SampleSchedule, Trajectory};

/// The map's wear imbalance is a difference of two wear terms computed in f64 from heights that
/// grow without bound in steady wear; its rounding noise was measured at ~1e-12 of the wear per
/// cycle (steady_wear.ron after 2e5 cycles). 1e-10 leaves a factor of 100 above that floor.
const MAP_RATE_RESOLUTION: f64 = 1e-10;

pub struct IteratedMap;

impl Model for IteratedMap {
    fn id(&self) -> ModelId {
        ModelId::Map
    }

    fn run(&self, scenario: &Scenario, observer: &mut dyn Observe) -> Result<ModelRun, ModelFailure> {
        let params = scenario.params();
        let map = DimensionlessMap::new(&params);
        let schedule = SampleSchedule::default();
        observer.init(ModelId::Map, scenario);

        let mut trajectory = Trajectory::new(MAP_RATE_RESOLUTION);
        let mut state = map.start();
        let mut record = |state: &MapState, trajectory: &mut Trajectory| {
            let sample = sample_of(&params, state);
            observer.sample(ModelId::Map, &sample);
            trajectory.insert(sample);
        };
        record(&state, &mut trajectory);
        while state.cycle < scenario.cycles {
            if crate::observe::interrupted() {
                return Err(ModelFailure::interrupted(ModelId::Map, state.cycle));
            }
            let cycles = schedule.next_after(state.cycle).min(scenario.cycles) - state.cycle;
            map.advance(&mut state, cycles);
            record(&state, &mut trajectory);
        }
        resolve_time_constant_crossing(&map, &params, &mut trajectory);

        let run = ModelRun {
            model: ModelId::Map,
            outcome: trajectory::outcome(&trajectory),
            trajectory: Some(trajectory),
            self_checks: Vec::new(),
        };
        observer.finish(&run);
        Ok(run)
    }
}

/// The sample for a map state: heights as iterated, the stroke from Eqs. 1–5.
fn sample_of(p: &Params, state: &MapState) -> Sample {
    let scale_mm = p.height_scale_mm();
    let stroke = dimensional::stroke(p, state.heights.map(|h| h * scale_mm));
    Sample {
        cycle: state.cycle,
        height_a: state.heights[0],
        height_b: state.heights[1],
        height_difference: state.height_difference,
        load_fraction_a: stroke.load_n[0] / p.total_load_n,
        slip_fraction: stroke.slip_mm.map(|s| s / p.stroke_mm),
        wear_per_cycle: stroke.wear_mm.map(|w| w / scale_mm),
    }
}

/// Adds the samples just before and at the time-constant crossing, replayed from the last sample
/// below it (the map is deterministic, so the replay retraces the run exactly).
fn resolve_time_constant_crossing(map: &DimensionlessMap, p: &Params, trajectory: &mut Trajectory) {
    let Some(threshold) = trajectory::time_constant_threshold(trajectory) else {
        return;
    };
    let samples = trajectory.samples();
    let start = samples[0].height_difference;
    let reached = |y: f64| (y - start).abs() >= threshold;
    let Some(k) = samples.iter().position(|s| reached(s.height_difference)) else {
        return;
    };
    let below = samples[k - 1];
    let mut state = map.state_at(below.cycle, below.height_difference, [below.height_a, below.height_b]);
    let mut previous = state;
    while !reached(state.height_difference) {
        previous = state;
        map.step(&mut state);
    }
    trajectory.insert(sample_of(p, &previous));
    trajectory.insert(sample_of(p, &state));
}
