//! Checks each model's finished run against the map, the reference: regime equal, final load
//! fraction and height difference within absolute tolerances, time constant within a relative
//! one. The verdict is `agree` only if every check passes. Running the models is the executor's
//! job (`crate::execute`); this step only compares.

mod against_map;
mod blocks;
pub mod expected;
pub mod tolerance;

use crate::analytic::dimensionless::DimensionlessMap;
use crate::analytic::terminal;
use crate::execute::Runs;
use crate::outcome::{Check, ModelFailure, ModelId, Outcome, Regime};
use crate::scenario::{LoadedScenario, Scenario, Side};
use crate::trajectory::ModelRun;
use crate::trajectory::SETTLE_HEIGHT_DIFFERENCE;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Agree,
    Disagree,
    /// A model's simulation failed; nothing was classified.
    SimulationFailed,
    /// The user stopped the run.
    Interrupted,
    /// The reference (the map) had not settled when the run ended, so there was nothing yet to
    /// agree or disagree with; [`ScenarioResult::unsettled`] estimates the cycles it would need.
    /// Not a pass: the exit status is 1, as for a disagreement.
    Unsettled,
    /// Every failing check is of an engine whose disagreement on this scenario is a named finding
    /// (`compare/expected_failures.ron`, keyed by engine, engine version and scenario); the notes
    /// name it. Passes the gate.
    ExpectedFailure,
}

/// How long the map would have needed to settle, for a [`Verdict::Unsettled`] result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Unsettled {
    /// The cycles the map ran.
    pub cycles_run: u64,
    /// The cycles it would need in all, estimated; `None` when no estimate can be made.
    pub cycles_needed: Option<u64>,
    /// How `cycles_needed` was estimated.
    pub estimate: SettleEstimate,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SettleEstimate {
    /// From the decay of the map's own wear imbalance over the last tenth of its run.
    ObservedDecay,
    /// From the map's linearised rate at the terminal state the closed forms name (a lower bound:
    /// the time still needed to leave the start is not counted).
    LinearisedAtTerminalState,
    /// Neither applies (the approach is not yet decaying and the terminal state does not attract).
    None,
}

/// Everything known about one scenario after the comparison.
#[derive(Debug, Clone)]
pub struct ScenarioResult {
    pub scenario: LoadedScenario,
    pub runs: Vec<ModelRun>,
    pub checks: Vec<Check>,
    pub failure: Option<ModelFailure>,
    pub verdict: Verdict,
    /// For [`Verdict::Unsettled`]: the cycles the map ran and would need.
    pub unsettled: Option<Unsettled>,
    /// What a reader needs to know to read the checks (for example a comparison outside the
    /// assumptions of one of the models).
    pub notes: Vec<String>,
}

/// The checks and the verdict for finished runs (also used to re-check a recording), with the
/// shipped expected failures ([`expected::EXPECTED_FAILURES`]).
pub fn judge(scenario: &LoadedScenario, runs: Runs) -> ScenarioResult {
    judge_expecting(scenario, runs, &expected::EXPECTED_FAILURES)
}

/// [`judge`] with the expected failures `expected`.
pub fn judge_expecting(
    scenario: &LoadedScenario,
    runs: Runs,
    expected: &[expected::ExpectedFailure],
) -> ScenarioResult {
    let Runs { runs, failure, stopped, not_applicable } = runs;
    let tolerances = &scenario.scenario.tolerances;
    let mut checks: Vec<Check> = runs.iter().flat_map(|r| r.self_checks.iter().cloned()).collect();
    let self_check_count = checks.len();
    let mut notes: Vec<String> =
        not_applicable.iter().map(|(model, reason)| format!("{model} does not apply: {reason}")).collect();
    let s = &scenario.scenario;
    if !s.exact && !s.is_paper_pair() && !crate::analytic::array::run::takes_macro_steps(s) {
        notes.push(
            "exact: false has no effect here: macro steps need uncoupled slip, and under a lateral \
             chain the N-block map ran every cycle (docs/couplings.md)"
                .into(),
        );
    }
    if let Some(reference) = runs.iter().find(|r| r.model == ModelId::Map) {
        for run in &runs {
            if let Some(tolerance) = tolerance::for_model(run.model, tolerances) {
                let why_loosened = |field: &str| tolerance::loosened(run.model, field, tolerances);
                if !scenario.scenario.is_paper_pair() {
                    checks.extend(blocks::checks(
                        &scenario.scenario,
                        reference,
                        run,
                        tolerance,
                        &why_loosened,
                    ));
                    continue;
                }
                checks.extend(against_map::checks(reference, run, tolerance, &why_loosened));
                let params = scenario.scenario.params();
                checks.extend(against_map::trajectory_checks(
                    &params,
                    reference,
                    run,
                    tolerance,
                    &why_loosened,
                ));
            }
        }
    }
    notes.extend(runs.iter().find(|r| r.model == ModelId::Map).and_then(unresolved_time_constant_note));
    if runs.iter().any(|r| r.model == ModelId::ClosedForm) {
        notes.extend(large_wear_per_cycle_note(
            scenario,
            tolerance::for_model(ModelId::ClosedForm, tolerances),
        ));
    }
    let unsettled = runs
        .iter()
        .find(|r| r.model == ModelId::Map && r.outcome.regime == Regime::Undecided)
        .map(|map| settle_estimate(&scenario.scenario, &map.outcome));
    let verdict = match &failure {
        _ if stopped => Verdict::Interrupted,
        Some(_) => Verdict::SimulationFailed,
        None if unsettled.is_some() => Verdict::Unsettled,
        None if !checks.is_empty() && checks.iter().all(|c| c.pass) => Verdict::Agree,
        None => Verdict::Disagree,
    };
    let engines_run: Vec<expected::EngineRun> =
        runs.iter().map(|r| (r.model, r.outcome.engine_version.as_deref())).collect();
    let verdict = match expected::expectation(expected, &s.name, &engines_run, &checks) {
        expected::Expectation::Met(findings) if verdict == Verdict::Disagree => {
            notes.extend(findings);
            Verdict::ExpectedFailure
        }
        expected::Expectation::Outdated(entries) if verdict == Verdict::Agree => {
            notes.extend(entries);
            Verdict::Disagree
        }
        expected::Expectation::OtherRelease(entries) | expected::Expectation::OtherCheck(entries) => {
            notes.extend(entries);
            verdict
        }
        _ => verdict,
    };
    let unsettled = unsettled.filter(|_| verdict == Verdict::Unsettled);
    if unsettled.is_some() {
        // Every check after the models' self-checks compares against the unfinished map.
        for check in &mut checks[self_check_count..] {
            check.reference_unsettled = true;
        }
    }
    ScenarioResult { scenario: scenario.clone(), runs, checks, failure, verdict, unsettled, notes }
}

/// The cycles an undecided map run would need: the observed decay of its imbalance if it has one,
/// else the linearised rate g at the terminal state the closed forms name (taken one settling
/// threshold from it): the distance still to go, |dH - dH_terminal|, shrinks by (1 + g) per cycle, so it falls to the settling threshold
/// after ln(distance / threshold) / -ln(1 + g) cycles. N blocks have the observed decay only (the
/// pair's terminal state and linearisation do not apply).
fn settle_estimate(scenario: &Scenario, map: &Outcome) -> Unsettled {
    let cycles_run = map.cycles.unwrap_or(0);
    if let Some(more) = map.more_cycles_needed {
        return Unsettled {
            cycles_run,
            cycles_needed: Some(cycles_run.saturating_add(more)),
            estimate: SettleEstimate::ObservedDecay,
        };
    }
    if !scenario.is_paper_pair() {
        return Unsettled { cycles_run, cycles_needed: None, estimate: SettleEstimate::None };
    }
    let params = &scenario.params();
    let terminal = terminal::terminal_state(params).height_difference;
    let now = map.final_height_difference.unwrap_or(f64::NAN);
    let distance = (now - terminal).abs();
    // Linearised where the run would count as settled, on the side it comes from: at a zero-wear
    // state itself the clamped map is flat.
    let near = terminal + (now - terminal).signum() * SETTLE_HEIGHT_DIFFERENCE;
    let growth = DimensionlessMap::new(params).growth_rate_per_cycle(near);
    if !(growth < 0.0 && growth > -1.0 && distance.is_finite()) {
        return Unsettled { cycles_run, cycles_needed: None, estimate: SettleEstimate::None };
    }
    let more =
        (distance.max(SETTLE_HEIGHT_DIFFERENCE) / SETTLE_HEIGHT_DIFFERENCE).ln() / -(1.0 + growth).ln();
    Unsettled {
        cycles_run,
        cycles_needed: Some(cycles_run.saturating_add(more.ceil() as u64)),
        estimate: SettleEstimate::LinearisedAtTerminalState,
    }
}

/// Why a settled map run has no time constant, when its whole change is within what it resolves
/// (a tiny load: FT = 1e-6 N moves dH by 2.5e-11).
fn unresolved_time_constant_note(map: &ModelRun) -> Option<String> {
    let trajectory = map.trajectory.as_ref()?;
    let o = &map.outcome;
    let change = crate::trajectory::height_difference_change(trajectory)?;
    let resolved = crate::trajectory::resolved_change(trajectory);
    let settled = matches!(o.regime, Regime::SteadyWear | Regime::ZeroWear);
    (settled && o.time_constant_cycles.is_none() && change <= resolved).then(|| {
        format!(
            "the map's dH changed by {change:.3e} in all, within {}x its dH error bound ({:.3e}):              the change is below what the map resolves, so it reports no time constant",
            crate::trajectory::RESOLVED_CHANGE_FACTOR,
            trajectory.height_difference_resolution
        )
    })
}

/// The closed forms are continuous in n (Eq. 20 onwards) while the map steps whole cycles; they
/// differ by O(Xs/2) relative, the explicit-Euler error of one cycle. When that exceeds the
/// time-constant tolerance, a failing closed-form check says more about that assumption than
/// about either model, and the report says so.
fn large_wear_per_cycle_note(
    scenario: &LoadedScenario,
    tolerance: Option<tolerance::PairTolerance>,
) -> Option<String> {
    let p = scenario.scenario.params();
    let (side, xs) = Side::BOTH
        .map(|side| (side, p.wear_potential(side)))
        .into_iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let tolerance = tolerance?.time_constant;
    (0.5 * xs > tolerance).then(|| {
        format!(
            "Xs = {xs:.3e} (block {}) is not small: the closed forms treat wear per cycle as \
             infinitesimal (Eqs. 20-24), the map takes whole cycles, so they differ by about \
             Xs/2 = {:.1e} relative, more than the {:.1e} closed-form tolerance",
            side.label(),
            0.5 * xs,
            tolerance
        )
    })
}
