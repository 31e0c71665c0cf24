//! Default tolerances of each comparison against the map, and why each value.

use crate::outcome::ModelId;
use crate::scenario::{rapier_defaults, Problem, Scenario, ScenarioError, ToleranceOverrides, Tolerances};
use serde::Serialize;

/// How close a model must come to the map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairTolerance {
    /// Absolute, on FN_a/FT.
    pub load_fraction: f64,
    /// Absolute, on H_a - H_b (dimensionless, Eq. 9).
    pub height_difference: f64,
    /// Relative to the map's time constant; also relative to its spread growth per cycle under
    /// unbounded wear, the rate that takes the time constant's place there (the same per-stroke
    /// wear errors set both).
    pub time_constant: f64,
    /// Absolute, on |dH_model(n) - dH_map(n)| at every sample of a model with a trajectory.
    pub trajectory_height_difference: f64,
    /// Relative, on each block's wear per cycle in the first stroke.
    pub first_stroke_wear: f64,
    /// Relative, on the first cycle with max(FN_a, FN_b)/FT >= 0.9.
    pub runaway_cycles: f64,
    /// For a model with a trajectory, the dH checks (final and along the way) allow at most this
    /// fraction of the signal, the map's largest |dH(n) - dH(0)|, though never less than the run's
    /// own dH error bound: an absolute tolerance alone would let a run whose dH moves by 0.045
    /// be 20 % off.
    pub height_difference_signal_fraction: f64,
}

impl PairTolerance {
    /// Every tolerance as (field name, value), named and ordered by `ToleranceOverrides::FIELDS`.
    pub fn values(&self) -> [(&'static str, f64); 7] {
        let values = [
            self.load_fraction,
            self.height_difference,
            self.time_constant,
            self.trajectory_height_difference,
            self.first_stroke_wear,
            self.runaway_cycles,
            self.height_difference_signal_fraction,
        ];
        std::array::from_fn(|i| (ToleranceOverrides::FIELDS[i], values[i]))
    }

    /// The absolute dH tolerance for a run of a model with a trajectory: the smaller of the
    /// absolute tolerance and the signal fraction, but at least the run's dH error bound.
    pub fn height_difference_for(&self, absolute: f64, signal: f64, run_error_bound: f64) -> f64 {
        absolute.min(self.height_difference_signal_fraction * signal).max(run_error_bound)
    }
}

/// Closed forms vs the map.
/// - load fraction and height difference, 1e-3 absolute: the map's fixed points are exactly the
///   closed-form roots (the map's increment is the wear imbalance itself), so the only difference
///   is how far a run has still to go, and a run counts as settled only within 1e-4
///   (`trajectory::SETTLE_HEIGHT_DIFFERENCE`). With Eq. 23 at finite n the difference is the
///   explicit-Euler error of the map against the ODE of Eq. 20, O(lambda) = O(Xs).
/// - time constant, 0.5 % relative: Eq. 24 is the continuous solution; the map counts whole
///   cycles (1/Ns, below 1e-3 for Ns > 1000) and steps the ODE with explicit Euler, which shifts
///   the crossing by O(lambda Ns) cycles, i.e. O(lambda) = O(Xs/2) relative.
/// - The closed forms have no trajectory, so the trajectory, first-stroke, runaway and signal
///   tolerances are never used for them (their dH differs from the map's only by the settling
///   remainder, below 1e-4 whatever the signal).
pub const CLOSED_FORM: PairTolerance = PairTolerance {
    load_fraction: 1e-3,
    height_difference: 1e-3,
    time_constant: 5e-3,
    trajectory_height_difference: 1e-3,
    first_stroke_wear: 5e-3,
    runaway_cycles: 5e-3,
    height_difference_signal_fraction: 1.0,
};

/// The rapier rig vs the map.
/// - load fraction 0.005, height difference 0.01 absolute: the rig measures slips to 0.2 % and
///   loads to 0.1 % (its self-checks), errors that shift the wear balance and so the terminal
///   split; cycle jumping adds at most its error budget (2e-3 in dH by default).
/// - time constant 2 % relative: the same per-stroke errors change the growth rate of the
///   height difference by the same order, and the time constant is its inverse.
/// - trajectory 0.01 absolute in dH at every simulated stroke: the end-state tolerance, held along
///   the way (in zero-wear runs the end state is fixed by geometry, so only the path tests the
///   wear dynamics).
/// - first-stroke wear 0.5 % relative per block: Archard wear is FN S K / A, with FN to 0.1 % and
///   S to 0.2 % (the self-check tolerances), so 0.3 % in the worst case, 0.5 % with margin.
/// - runaway 2 % relative: the runaway cycle is a crossing time like the time constant.
/// - dH within 5 % of the signal (the map's largest dH change), at least the run's dH error bound
///   (its jump estimate plus 1e-3 of the signal, `rapier_model`): near the criterion dH = 1 - 2 f
///   amplifies load-split errors, and 5 % is what the 5e-3 load-fraction tolerance allows there
///   (f = 0.477: 5e-3 in f is 1e-2 in dH, 22 % of dH = 0.045) cut to a quarter. Measured on a
///   near-critical steady run (mu 0.44/0.45, 3e5 cycles): 0.03 % final, 0.25 % along the way (f32).
pub const RAPIER: PairTolerance = PairTolerance {
    load_fraction: 5e-3,
    height_difference: 1e-2,
    time_constant: 2e-2,
    trajectory_height_difference: 1e-2,
    first_stroke_wear: 5e-3,
    runaway_cycles: 2e-2,
    height_difference_signal_fraction: 5e-2,
};

/// The rapier rig in f32 vs the map: the same rig and the same reasons as [`RAPIER`]. Measured on
/// every shipped scenario, f32 uses at most 5 % of any of these (docs/rapier-settings.md), so it
/// needs no looser tolerance of its own.
pub const RAPIER_F32: PairTolerance = RAPIER;

/// The avian rig vs the map: the same rig, wear hook and cycle jumping as rapier's, held to the
/// same tolerances for the same reasons as [`RAPIER`]; where avian cannot meet one, that is a
/// finding (docs/engine-findings.md), not a looser value here.
#[cfg(feature = "avian")]
pub const AVIAN: PairTolerance = RAPIER;

/// The MuJoCo rig vs the map: the same rig, wear hook and cycle jumping, held to the same
/// tolerances as [`RAPIER`] for the same reasons; where MuJoCo cannot meet one, that is a finding
/// (docs/engine-findings.md), not a looser value here.
#[cfg(feature = "mujoco")]
pub const MUJOCO: PairTolerance = RAPIER;

/// An engine over the engine protocol vs the map: the same rig, springs, wear and cycle jumping as
/// rapier's (janus keeps them; the adapter only steps its engine), so the same tolerances for the
/// same reasons as [`RAPIER`]; an engine that cannot meet one has a finding, not a looser value.
pub const EXTERNAL: PairTolerance = RAPIER;

/// The default tolerances of `model` against the map (the reasons are on each constant); `None`
/// for the map itself.
pub fn default_for(model: ModelId) -> Option<PairTolerance> {
    match model {
        ModelId::Map => None,
        ModelId::ClosedForm => Some(CLOSED_FORM),
        ModelId::Rapier => Some(RAPIER),
        ModelId::RapierF32 => Some(RAPIER_F32),
        #[cfg(feature = "avian")]
        ModelId::Avian => Some(AVIAN),
        #[cfg(feature = "mujoco")]
        ModelId::Mujoco => Some(MUJOCO),
        ModelId::External(_) => Some(EXTERNAL),
    }
}

/// The tolerance for comparing `model` with the map, with the scenario's overrides applied.
pub fn for_model(model: ModelId, overrides: &Tolerances) -> Option<PairTolerance> {
    let (default, o) = defaults_and_overrides(model, overrides)?;
    Some(apply(default, o))
}

fn defaults_and_overrides(
    model: ModelId,
    overrides: &Tolerances,
) -> Option<(PairTolerance, &ToleranceOverrides)> {
    Some((default_for(model)?, overrides.block(model)?))
}

/// Each overridable tolerance: its field name, its default, and the scenario's value if set.
fn fields(default: PairTolerance, o: &ToleranceOverrides) -> [(&'static str, f64, Option<f64>); 7] {
    let (defaults, values) = (default.values(), o.values());
    std::array::from_fn(|i| (values[i].0, defaults[i].1, values[i].1))
}

/// Why `model`'s check of `quantity` runs with a looser tolerance than its default, if it does:
/// the scenario's reason.
pub fn loosened(model: ModelId, quantity: &str, overrides: &Tolerances) -> Option<String> {
    let (default, o) = defaults_and_overrides(model, overrides)?;
    fields(default, o)
        .into_iter()
        .any(|(name, d, v)| name == quantity && v.is_some_and(|v| v > d))
        .then(|| o.reason.clone().unwrap_or_default())
}

/// The rule for overrides: tightening is free; loosening needs a `reason` in the same block.
/// The scenario if its tolerances keep that rule, else the scenario error naming each field.
///
/// And cycle jumping may use at most half the rig's dH tolerance: its estimate is part of what
/// the final height difference is checked against.
pub fn admit(scenario: Scenario, origin: &str) -> Result<Scenario, ScenarioError> {
    let mut problems = unexplained_loosening(&scenario.tolerances);
    let budget =
        scenario.simulation_settings().jump_error_budget.unwrap_or(rapier_defaults::JUMP_ERROR_BUDGET);
    // Both precisions run with the same `rapier` settings, so the tighter tolerance rules.
    let (block, allowed) = [ModelId::Rapier, ModelId::RapierF32]
        .map(|model| {
            let block = model.info().tolerance_block.expect("a rig model has a tolerance block");
            (block, 0.5 * for_model(model, &scenario.tolerances).expect("a rig model").height_difference)
        })
        .into_iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("two rig models");
    if budget > allowed {
        problems.push(Problem {
            field: if scenario.rapier.jump_error_budget.is_some() { "rapier" } else { "simulation" }
                .to_string()
                + ".jump_error_budget",
            rule: format!(
                "must be at most half the {block} dH tolerance, {allowed:e} (lower the budget, or loosen \
                 tolerances.{block}.height_difference with a reason)"
            ),
            got: budget.to_string(),
        });
    }
    if problems.is_empty() {
        Ok(scenario)
    } else {
        Err(ScenarioError::Invalid { origin: origin.to_string(), problems })
    }
}

/// Each loosened tolerance without a reason.
fn unexplained_loosening(overrides: &Tolerances) -> Vec<Problem> {
    let mut out = Vec::new();
    for (model, block) in ModelId::with_tolerance_blocks() {
        let Some((default, o)) = defaults_and_overrides(model, overrides) else { continue };
        if o.reason.as_deref().is_some_and(|r| !r.trim().is_empty()) {
            continue;
        }
        for (name, d, v) in fields(default, o) {
            if let Some(v) = v.filter(|&v| v > d) {
                out.push(Problem {
                    field: format!("tolerances.{block}.{name}"),
                    rule: format!(
                        "is looser than its default {d:e}: give the reason in the same block \
                         (tolerances: Tolerances({block}: ({name}: {v:e}, reason: \"...\"))) or keep it <= {d:e}"
                    ),
                    got: v.to_string(),
                });
            }
        }
    }
    out
}

fn apply(default: PairTolerance, o: &ToleranceOverrides) -> PairTolerance {
    PairTolerance {
        load_fraction: o.load_fraction.unwrap_or(default.load_fraction),
        height_difference: o.height_difference.unwrap_or(default.height_difference),
        time_constant: o.time_constant.unwrap_or(default.time_constant),
        trajectory_height_difference: o
            .trajectory_height_difference
            .unwrap_or(default.trajectory_height_difference),
        first_stroke_wear: o.first_stroke_wear.unwrap_or(default.first_stroke_wear),
        runaway_cycles: o.runaway_cycles.unwrap_or(default.runaway_cycles),
        height_difference_signal_fraction: o
            .height_difference_signal_fraction
            .unwrap_or(default.height_difference_signal_fraction),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_maps_settling_targets_are_a_tenth_of_the_tightest_default_tolerances() {
        // trajectory::analysis settles the map where what is still to come cannot decide a check:
        // a tenth of the tightest tolerance of each. Tightening a default here must move them.
        let defaults: Vec<PairTolerance> = ModelId::ALL.iter().filter_map(|&m| default_for(m)).collect();
        let tightest = |of: fn(&PairTolerance) -> f64| defaults.iter().map(of).fold(f64::INFINITY, f64::min);
        let final_values = tightest(|t| t.load_fraction).min(tightest(|t| t.height_difference));
        assert_eq!(crate::trajectory::SETTLE_HEIGHT_DIFFERENCE, 0.1 * final_values);
        assert_eq!(crate::trajectory::SETTLE_TIME_CONSTANT_ERROR, 0.1 * tightest(|t| t.time_constant));
    }

    #[test]
    fn an_override_set_by_its_name_changes_that_tolerance_and_no_other() {
        // Ties the field names (FIELDS), the file's keys (serde) and both positional lists.
        for (i, name) in ToleranceOverrides::FIELDS.iter().enumerate() {
            let o: ToleranceOverrides =
                crate::scenario::ron_options().from_str(&format!("({name}: 1e-9)")).unwrap();
            let applied = apply(RAPIER, &o).values();
            for (j, (field, value)) in applied.iter().enumerate() {
                let expected = if i == j { 1e-9 } else { RAPIER.values()[j].1 };
                assert_eq!((*field, *value), (ToleranceOverrides::FIELDS[j], expected), "setting {name}");
            }
        }
    }
}
