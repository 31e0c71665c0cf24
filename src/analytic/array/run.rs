//! The N-block map and closed forms as models: what `map` and `closed-form` run for a scenario
//! that is not the paper's pair (N blocks, a tilting platen or a lateral chain). The map samples
//! on the same schedule as the pair's and resolves its time-constant crossing cycle by cycle; the
//! closed forms are the rigid platen's steady split and sticking bound, and the free-hinged
//! pair's fixed split (docs/couplings.md).

use super::macro_steps::ArrayMacroStepper;
use super::{steady, BlockArray, Platen, Stroke};
use crate::analytic::macro_steps;
use crate::analytic::map_model::{first_stretch, rounding_bound, MAP_RATE_RESOLUTION};
use crate::execute::{Finished, RigWatch, Stepper};
use crate::outcome::{Approach, BlockOutcome, ModelFailure, Outcome, Regime};
use crate::scenario::Scenario;
use crate::trajectory::{self, block_samples, spread, Sample, SampleSchedule, Trajectory};

/// The N-block map's run: exact cycles ([`BlockArray::run_to`]), or macro steps where they
/// apply ([`takes_macro_steps`]), sampled on the [`SampleSchedule`].
pub struct ArrayMapRun {
    array: BlockArray,
    state: super::map::ArrayState,
    schedule: SampleSchedule,
    last_cycle: u64,
    settle_max: Option<u64>,
    /// With `exact: false` and uncoupled slip: how the run steps between samples.
    macro_steps: Option<ArrayMacroStepper>,
    /// The state at every sample so far, to replay the time-constant crossing from.
    sampled: Vec<super::map::ArrayState>,
}

impl ArrayMapRun {
    pub fn new(scenario: &Scenario) -> ArrayMapRun {
        let array = BlockArray::from_scenario(scenario);
        let (last_cycle, settle_max) = first_stretch(scenario.cycles);
        ArrayMapRun {
            macro_steps: takes_macro_steps(scenario)
                .then(|| ArrayMacroStepper::new(&array, scenario.cycles.count())),
            state: array.start(),
            array,
            schedule: SampleSchedule::default(),
            last_cycle,
            settle_max,
            sampled: Vec::new(),
        }
    }

    fn sample(&self, state: &super::map::ArrayState) -> Sample {
        sample_of(&self.array, state)
    }

    /// Inserts the two samples either side of the spread's time-constant crossing, replayed
    /// cycle by cycle from the sample before it.
    fn resolve_crossing(&self, trajectory: &mut Trajectory) {
        let Some(threshold) = trajectory::time_constant_threshold(trajectory) else { return };
        let start = trajectory.samples()[0].height_difference;
        let reached = |s: &Sample| (s.height_difference - start).abs() >= threshold;
        let Some(k) = trajectory.samples().iter().position(reached).filter(|&k| k > 0) else { return };
        let mut state = self.sampled[k - 1].clone();
        let mut previous = self.sample(&state);
        loop {
            self.array.step(&mut state);
            let now = self.sample(&state);
            if reached(&now) {
                trajectory.insert(previous);
                trajectory.insert(now);
                break;
            }
            previous = now;
        }
    }
}

/// Whether the N-block map of `scenario` takes macro steps: `exact: false` with uncoupled slip,
/// on either platen (`array::macro_steps`); a chained run is exact.
pub fn takes_macro_steps(scenario: &Scenario) -> bool {
    !scenario.exact && !BlockArray::from_scenario(scenario).is_chained()
}

/// The sample of a state: heights as iterated, the stroke from them (the coupling's load and
/// slip solves, Archard wear). Its height coordinate is the spread.
fn sample_of(array: &BlockArray, state: &super::map::ArrayState) -> Sample {
    let stroke = array.stroke(&state.worn_mm);
    let blocks = block_samples(
        array.sample_scales(),
        &state.worn_mm,
        &stroke.load_n,
        &stroke.slip_mm,
        &stroke.wear_mm,
    );
    Sample { cycle: state.cycle, height_difference: spread(&blocks), blocks }
}

impl Stepper for ArrayMapRun {
    fn relative_rate_resolution(&self) -> f64 {
        MAP_RATE_RESOLUTION
    }

    /// One rounding per cycle of the largest height (heights grow without bound in steady and
    /// unbounded wear, and their spread is a difference of two of them), plus the macro steps'
    /// summed error estimates where they ran.
    fn height_difference_resolution(&self, trajectory: &Trajectory) -> f64 {
        let largest =
            trajectory.last().map_or(0.0, |s| s.blocks.iter().map(|b| b.height.abs()).fold(1.0, f64::max));
        let macro_step_error = self.macro_steps.as_ref().map_or(0.0, |m| m.statistics.estimated_error);
        2.0 * largest * rounding_bound(self.state.cycle) + macro_step_error
    }

    fn next_sample(&mut self, _rig: &mut dyn RigWatch) -> Result<Option<Sample>, ModelFailure> {
        if !self.sampled.is_empty() {
            if self.state.cycle >= self.last_cycle {
                return Ok(None);
            }
            let next = self.schedule.next_after(self.state.cycle).min(self.last_cycle);
            match &mut self.macro_steps {
                Some(stepper) => stepper.run_to(&self.array, &mut self.state, next),
                None => self.array.run_to(&mut self.state, next),
            }
        }
        self.sampled.push(self.state.clone());
        Ok(Some(self.sample(&self.state)))
    }

    /// The exact cycle of the spread's time-constant crossing, replayed from the sample before it;
    /// with macro steps, their statistics and `map.macro_step_error`.
    fn finish(&mut self, trajectory: &mut Trajectory) -> Result<Finished, ModelFailure> {
        self.resolve_crossing(trajectory);
        Ok(match &self.macro_steps {
            Some(stepper) => Finished {
                macro_steps: Some(stepper.statistics),
                self_checks: vec![macro_steps::error_check(&stepper.statistics)],
                ..Finished::default()
            },
            None => Finished::default(),
        })
    }

    fn fixed_point_growth_rate(&self, outcome: &Outcome) -> Option<f64> {
        growth_rate_at_end(&self.array, outcome)
    }

    /// A settling N-block run goes on for as many cycles again each time it has not settled, up
    /// to its limit.
    fn extend(&mut self, trajectory: &Trajectory) -> bool {
        let Some(max) = self.settle_max else { return false };
        let ran = self.state.cycle;
        if ran >= max || trajectory::outcome(trajectory).regime != Regime::Undecided {
            return false;
        }
        self.last_cycle = max.min(ran.saturating_mul(2));
        true
    }
}

/// For a steady-wear end on the rigid platen with uncoupled slip: the largest of the N - 1
/// growth rates at the split the run ended on (docs/couplings.md); `None` otherwise.
pub fn growth_rate_at_end(array: &BlockArray, outcome: &Outcome) -> Option<f64> {
    if outcome.regime != Regime::SteadyWear || !array.is_rigid_and_uncoupled() {
        return None;
    }
    let load_n: Vec<f64> =
        outcome.blocks.iter().map(|b| b.final_load_fraction.unwrap_or(0.0) * array.total_load_n).collect();
    steady::growth_rates(array, &load_n).first().copied()
}

/// A steady split's largest growth rate counts as zero (the split sits on the criterion, the top
/// of every block's wear parabola for identical blocks: mu FT / N = kL L / 2) within this fraction
/// of the largest kN K L / A, the scale of every rate: at the top the split depends on the
/// bisected common wear c through a square root, so c found to 1e-16 places the loads, and the
/// rate, to about 1e-8 of it (6.7e-12 of 5e-4 on three Table 1 blocks at mu 0.75).
pub const CRITICAL_RELATIVE_RATE: f64 = 1e-6;

/// Whether `growth_rate` (per cycle) is zero to within [`CRITICAL_RELATIVE_RATE`]: the approach
/// to the split is then algebraic (docs/couplings.md, "On the criterion").
fn on_the_criterion(array: &BlockArray, growth_rate: f64) -> bool {
    let scale = array
        .blocks
        .iter()
        .map(|b| {
            b.normal_stiffness_n_per_mm * b.wear_rate_mm3_per_n_mm * array.stroke_mm / array.contact_area_mm2
        })
        .fold(0.0, f64::max);
    growth_rate.abs() <= CRITICAL_RELATIVE_RATE * scale
}

/// Why the closed forms have nothing to say about `scenario`, if so.
pub fn no_closed_form(scenario: &Scenario) -> Option<String> {
    closed_form(scenario).err()
}

/// The closed-form outcome of an N-block scenario:
/// - rigid platen, uncoupled slip: the steady split on the rising branch if it exists (steady
///   wear; it attracts, docs/couplings.md), else zero wear with the most blocks that can stick
///   together as `carrying_bound` (which set the wear picks is not a closed form);
/// - a free-hinged pair, uncoupled slip: the fixed split FN_a d_a + FN_b d_b = 0 and each
///   block's own wear under it: unbounded wear (steady wear if the two rates are equal);
/// - anything else: `Err(why)`.
pub fn closed_form(scenario: &Scenario) -> Result<Outcome, String> {
    let array = BlockArray::from_scenario(scenario);
    let names: Vec<String> = (0..array.len()).map(|i| scenario.block_name(i)).collect();
    let scale = array.height_scale_mm();
    let block = |i: usize, load_n: f64, wear_mm: Option<f64>, sticking: bool| BlockOutcome {
        name: names[i].clone(),
        final_load_fraction: Some(load_n / array.total_load_n),
        final_height: None,
        final_wear_per_cycle: wear_mm.map(|w| w / scale),
        sticking: Some(sticking),
        lift_off_cycle: None,
    };
    match array.platen {
        Platen::Rigid if !array.is_chained() => match steady::steady_split(&array) {
            Ok(split) if split.branch == steady::Branch::Rising => {
                let blocks = (0..array.len())
                    .map(|i| block(i, split.load_n[i], Some(split.wear_mm_per_cycle), false))
                    .collect();
                let mut outcome = Outcome {
                    blocks,
                    carrying_blocks: Some(array.len()),
                    wearing_blocks: Some(array.len()),
                    ..Outcome::new(Regime::SteadyWear)
                };
                outcome.set_fixed_point_growth_rate(split.growth_rates_per_cycle.first().copied());
                if split.growth_rates_per_cycle.first().is_some_and(|&g| on_the_criterion(&array, g)) {
                    outcome.approach = Some(Approach::Algebraic);
                }
                Ok(outcome)
            }
            Ok(_) | Err(steady::NoClosedForm::NoSingleBranchSplit) => Ok(Outcome {
                carrying_bound: Some(steady::largest_sticking_set(&array).len()),
                ..Outcome::new(Regime::ZeroWear)
            }),
            Err(steady::NoClosedForm::SpecialBlock) => Err("no closed form for N blocks with a constrained \
                 block, or one with no wear rate or no friction (docs/couplings.md)"
                .into()),
            Err(steady::NoClosedForm::Coupling) => {
                unreachable!("the rigid uncoupled platen has closed forms")
            }
        },
        Platen::Tilting { rotational_stiffness_n_mm_per_rad }
            if rotational_stiffness_n_mm_per_rad == 0.0 && array.len() == 2 && !array.is_chained() =>
        {
            // The split does not depend on the heights: the unworn stroke is every stroke.
            let Stroke { load_n, slip_mm, wear_mm: wear } = array.stroke(&[0.0, 0.0]);
            let regime = if wear[0] == wear[1] { Regime::SteadyWear } else { Regime::UnboundedWear };
            Ok(Outcome {
                blocks: (0..2).map(|i| block(i, load_n[i], Some(wear[i]), slip_mm[i] == 0.0)).collect(),
                carrying_blocks: Some(load_n.iter().filter(|&&f| f > 0.0).count()),
                wearing_blocks: Some(wear.iter().filter(|&&w| w > 0.0).count()),
                // Each block wears at its own fixed rate: the spread grows by their difference.
                spread_growth_per_cycle: (regime == Regime::UnboundedWear)
                    .then(|| (wear[0] - wear[1]).abs() / scale),
                ..Outcome::new(regime)
            })
        }
        _ => Err(format!(
            "no closed form for {} blocks on a {}{}: only the rigid platen with uncoupled slip and the \
             free-hinged pair have one (docs/couplings.md)",
            array.len(),
            match array.platen {
                Platen::Rigid => "rigid platen".to_string(),
                Platen::Tilting { rotational_stiffness_n_mm_per_rad: k } => {
                    format!("tilting platen (k_theta {k} N mm/rad)")
                }
            },
            if array.is_chained() { " in a lateral chain" } else { "" }
        )),
    }
}
