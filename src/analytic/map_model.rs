//! The iterated map as a model: runs [`DimensionlessMap`] for the scenario's cycles, sampling on
//! a [`SampleSchedule`] and at every clamp change, then replays the stretches that hold the
//! time-constant crossing and the runaway cycle by cycle so that both are exact.

use crate::analytic::array::run::ArrayMapRun;
use crate::analytic::dimensional;
use crate::analytic::dimensionless::{DimensionlessMap, MapState};
use crate::analytic::macro_steps::{self, MacroStepper};
use crate::execute::{Finished, Model, RigWatch, Start, Stepper};
use crate::outcome::{ModelFailure, ModelId, Outcome, Regime};
use crate::scenario::{Cycles, Params, Scenario, Settle};
use crate::trajectory::{self, BlockSample, Sample, SampleSchedule, Trajectory};

/// The map's wear imbalance is a difference of two wear terms computed in f64 from heights that
/// grow without bound in steady wear; its rounding noise was measured at ~1e-12 of the wear per
/// cycle (steady_wear.ron after 2e5 cycles). 1e-10 leaves a factor of 100 above that floor.
pub const MAP_RATE_RESOLUTION: f64 = 1e-10;

/// The map's dH error bound after `cycles` exact cycles: one rounding of at most an ulp of 1 per
/// cycle (|dH| stays below 2), all of the same sign. A worst case: measured against the same
/// recurrence in double-double, the error is 7e-17 after 1e6 cycles against this bound's 2.2e-10
/// (tests/analytic.rs, `the_maps_rounding_error_stays_at_the_level_of_one_rounding_per_cycle`).
pub fn rounding_bound(cycles: u64) -> f64 {
    cycles as f64 * f64::EPSILON
}

/// A settling run (`cycles: Settle(max)`) first runs this many cycles, then looks whether it has
/// settled; each extension runs the cycles its own estimate says it still needs, plus a tenth, but
/// at least a tenth and at most as many again as it ran, so it stops within twice the cycles the
/// regime needed to be decided.
const FIRST_SETTLE_CYCLES: u64 = 10_000;

/// Where a run of `cycles` first stops, and for `Settle(max)` the most it may run: the pair's
/// map and the N-block map settle alike.
pub fn first_stretch(cycles: Cycles) -> (u64, Option<u64>) {
    match cycles {
        Cycles::Fixed(cycles) => (cycles, None),
        Cycles::Settle(Settle { max }) => (max.min(FIRST_SETTLE_CYCLES), Some(max)),
    }
}

pub struct IteratedMap;

impl Model for IteratedMap {
    fn id(&self) -> ModelId {
        ModelId::Map
    }

    /// The paper's pair runs the two-block fast path; N blocks and other couplings the general
    /// one (`array::run`).
    fn start(&self, scenario: &Scenario) -> Result<Start, ModelFailure> {
        if !scenario.is_paper_pair() {
            return Ok(Start::Iterating(Box::new(ArrayMapRun::new(scenario))));
        }
        Ok(Start::Iterating(Box::new(MapRun::new(scenario, None))))
    }
}

/// The map of one scenario whose states at its sample cycles were already computed alongside
/// others (`lanes::run_group`, a sweep's members): the same run as [`IteratedMap`]'s, bit for bit
/// (the lanes are bit-identical to a run alone, `lanes` tests), with its crossings resolved and
/// its outcome read as there. Only for an exact run of a fixed number of cycles.
pub struct PrecomputedMap {
    pub states: Vec<MapState>,
}

impl Model for PrecomputedMap {
    fn id(&self) -> ModelId {
        ModelId::Map
    }

    fn start(&self, scenario: &Scenario) -> Result<Start, ModelFailure> {
        assert!(scenario.exact && !scenario.cycles.settles(), "lanes run exact fixed-length maps only");
        Ok(Start::Iterating(Box::new(MapRun::new(scenario, Some(self.states.clone())))))
    }
}

impl MapRun {
    fn new(scenario: &Scenario, precomputed: Option<Vec<MapState>>) -> MapRun {
        let params = scenario.params();
        let map = DimensionlessMap::new(&params);
        let (last_cycle, settle_max) = first_stretch(scenario.cycles);
        MapRun {
            params,
            state: map.start(),
            map,
            schedule: SampleSchedule::default(),
            last_cycle,
            settle_max,
            sampled: Vec::new(),
            // A settling run may go on to its limit, so it takes macro steps, as `exact: false`.
            macro_steps: (!scenario.exact || scenario.cycles.settles())
                .then(|| MacroStepper::new(scenario.cycles.count())),
            precomputed: precomputed.map(Vec::into_iter),
        }
    }
}

struct MapRun {
    params: Params,
    map: DimensionlessMap,
    state: MapState,
    schedule: SampleSchedule,
    /// Where the run stops (for now, when settling).
    last_cycle: u64,
    /// With `cycles: Settle(max)`: the most it may run.
    settle_max: Option<u64>,
    /// The state at every sample so far, to replay a stretch from (a sample's y and heights are
    /// rounded, the state is not).
    sampled: Vec<MapState>,
    /// With `exact: false`: how the run steps between samples.
    macro_steps: Option<MacroStepper>,
    /// The states at the sample cycles, computed already ([`PrecomputedMap`]).
    precomputed: Option<std::vec::IntoIter<MapState>>,
}

impl Stepper for MapRun {
    fn relative_rate_resolution(&self) -> f64 {
        MAP_RATE_RESOLUTION
    }

    /// Rounding, plus the macro steps' summed error estimates where they ran.
    fn height_difference_resolution(&self, _trajectory: &Trajectory) -> f64 {
        let macro_step_error = self.macro_steps.as_ref().map_or(0.0, |m| m.statistics.estimated_error);
        rounding_bound(self.state.cycle) + macro_step_error
    }

    fn next_sample(&mut self, _rig: &mut dyn RigWatch) -> Result<Option<Sample>, ModelFailure> {
        if let Some(states) = &mut self.precomputed {
            let Some(state) = states.next() else { return Ok(None) };
            self.state = state;
            self.sampled.push(state);
            return Ok(Some(sample_of(&self.params, &self.map, &state)));
        }
        // The first sample is the start.
        if !self.sampled.is_empty() {
            if self.state.cycle >= self.last_cycle {
                return Ok(None);
            }
            let cycles = self.schedule.next_after(self.state.cycle).min(self.last_cycle) - self.state.cycle;
            // Returns early at a clamp change, which is then sampled.
            match &mut self.macro_steps {
                Some(stepper) => stepper.advance(&self.map, &mut self.state, cycles),
                None => self.map.advance(&mut self.state, cycles),
            };
        }
        self.sampled.push(self.state);
        Ok(Some(sample_of(&self.params, &self.map, &self.state)))
    }

    fn finish(&mut self, trajectory: &mut Trajectory) -> Result<Finished, ModelFailure> {
        // The exact cycles of the time-constant crossing and of the runaway.
        if let Some(threshold) = trajectory::time_constant_threshold(trajectory) {
            let start = trajectory.samples()[0].height_difference;
            self.resolve_crossing(trajectory, |_, y| (y - start).abs() >= threshold);
        }
        self.resolve_crossing(trajectory, |map, y| trajectory::has_run_away(map.load_fraction_a(y)));
        let Some(stepper) = &self.macro_steps else {
            return Ok(Finished::default());
        };
        Ok(Finished {
            macro_steps: Some(stepper.statistics),
            self_checks: vec![macro_steps::error_check(&stepper.statistics)],
            ..Finished::default()
        })
    }

    fn fixed_point_growth_rate(&self, outcome: &Outcome) -> Option<f64> {
        Some(self.map.growth_rate_per_cycle(outcome.final_height_difference.unwrap_or(0.0)))
    }

    fn extend(&mut self, trajectory: &Trajectory) -> bool {
        let Some(max) = self.settle_max else { return false };
        let ran = self.state.cycle;
        let outcome = trajectory::outcome(trajectory);
        if ran >= max || outcome.regime != Regime::Undecided {
            return false;
        }
        // At most as many again (an estimate made early can be far off), at least a tenth more.
        let more = outcome.more_cycles_needed.map_or(ran, |more| more.saturating_add(more / 10 + 1));
        self.last_cycle = max.min(ran.saturating_add(more.clamp(ran / 10 + 1, ran.max(1))));
        true
    }
}

/// The sample for a map state: heights as iterated; the stroke (Eqs. 1–3) at the load split of
/// the carried height difference y (Eq. 5 through [`DimensionlessMap::load_fraction_a`]), not of
/// the two heights. The heights grow with the run, so a split recomputed from them carries their
/// rounding into the wear imbalance: 1e-16 of H ~ 94 after 8e9 cycles on the criterion, where
/// the imbalance itself is 6e-15 (issue 28). From y it is resolved over any run.
fn sample_of(p: &Params, map: &DimensionlessMap, state: &MapState) -> Sample {
    let scale_mm = p.height_scale_mm();
    let load_a_n = map.load_fraction_a(state.height_difference()) * p.total_load_n;
    let stroke = dimensional::stroke_at_loads(p, [load_a_n, p.total_load_n - load_a_n]);
    Sample {
        cycle: state.cycle,
        height_difference: state.height_difference(),
        blocks: (0..2)
            .map(|i| BlockSample {
                height: state.heights()[i],
                load_fraction: stroke.load_n[i] / p.total_load_n,
                slip_fraction: stroke.slip_mm[i] / p.stroke_mm,
                wear_per_cycle: stroke.wear_mm[i] / scale_mm,
            })
            .collect(),
    }
}

impl MapRun {
    /// Adds the samples just before and at the first cycle where `reached(map, dH)` holds, replayed
    /// from the last sampled state before it (the map is deterministic, so the replay retraces
    /// the run exactly).
    fn resolve_crossing(
        &mut self,
        trajectory: &mut Trajectory,
        reached: impl Fn(&DimensionlessMap, f64) -> bool,
    ) {
        let Some(k) = self.sampled.iter().position(|s| reached(&self.map, s.height_difference())) else {
            return;
        };
        if k == 0 {
            return;
        }
        let mut state = self.sampled[k - 1];
        let mut previous = state;
        while !reached(&self.map, state.height_difference()) {
            previous = state;
            self.map.step(&mut state);
        }
        for s in [previous, state] {
            let at = self.sampled.partition_point(|t| t.cycle < s.cycle);
            if self.sampled.get(at).is_none_or(|t| t.cycle != s.cycle) {
                self.sampled.insert(at, s);
            }
            trajectory.insert(sample_of(&self.params, &self.map, &s));
        }
    }
}
