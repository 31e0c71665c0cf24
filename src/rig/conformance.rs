//! The conformance routine: one suite of named cases that every engine's rig must pass, run on
//! every engine built in (the shape of diffsol's `test_ode_solver`). Each case measures one thing
//! the mechanics fixes, on a shipped scenario, against the quasi-static solution of the same
//! coupling (`analytic::array`'s load and slip solves, which the map uses too):
//! - `first_stroke_slip`: Eq. 7's slip on Table 1's rig at mu 0.40, 0.90 and 0.95;
//! - `load_split_rigid`: the pair worn 1 mm (Eq. 5, 450/550 N) and four pads at known offsets
//!   (`array4.ron`), every load within 1e-3 FT;
//! - `load_split_tilting`: three blocks on a tilting platen at known offsets (`tilting_triple.ron`);
//! - `tilting_moment_balance`: there, the platen's tilt against the spring solution's, as the
//!   moment it leaves unbalanced, k_theta |theta - theta*|, within 1e-3 FT times the widest reach;
//! - `chain_forces`: four chained pads (`chain4.ron`): the first stroke's slips (the chain's
//!   event solution) and the split at offsets;
//! - `no_creep`: a block under the whole load with mu FT > kL L, the other lifted clear, slips at
//!   most 1e-4 L a stroke (Table 1's rig, and each such pad of `array4.ron`);
//! - `held_block`: a constrained block (`constrained.ron`) is carried: its slip over a stroke at
//!   most 1e-3 L;
//! - `height_change_in_full`: the pair worn 2 mm, then 1 mm (from the 1 mm split already checked,
//!   so a height change applied in part, rapier's `set_shape` finding, shows), every split within
//!   its tolerance;
//! - `stroke_load_balance`: Table 1's pair worn 0, 4 and 9 mm apart (the slipping block at 500,
//!   300 and 50 N), one stroke each: the blocks' stroke-mean loads sum to FT, within 1e-3 FT. Over
//!   a stroke from rest to rest the contacts' impulse balances the load's, so the mean load a rig
//!   reports can miss FT only by how it samples its engine's forces (janus's MuJoCo rig, which
//!   read the last of a rig step's two MuJoCo steps, missed up to 1.1 % of FT: docs/engine-findings.md,
//!   MuJoCo 3);
//! - `slip_over_worn_strokes`: `above_criterion.ron`'s pair, where both blocks slip, run
//!   [`WORN_STROKES`] strokes worn by Archard's law after each: every stroke's slips against the
//!   quasi-static slips (Eq. 7) at that stroke's measured loads. One stroke is not all strokes: a
//!   block that ends each stroke at the friction limit and slides back on some of them passes the
//!   first-stroke case and fails this one (docs/engine-findings.md, avian 5).
//!
//! Tolerances are the self-checks' (`self_check`), with their reasons there.

use super::contract::{EngineRig, RigFailure};
use super::self_check::{self, HeldBlockSlip, LOAD_SPLIT_TOLERANCE, SLIP_TOLERANCE};
use super::settings::RigSettings;
use super::wear::{Archard, WearHook};
use crate::analytic::array::{load, slip, BlockArray, Platen};
use crate::outcome::{Check, ModelId, ToleranceSpec};
use crate::scenario::Scenario;

const ARRAY4: &str = include_str!("../../scenarios/array4.ron");
const TILTING_TRIPLE: &str = include_str!("../../scenarios/tilting_triple.ron");
const CHAIN4: &str = include_str!("../../scenarios/chain4.ron");
const CONSTRAINED: &str = include_str!("../../scenarios/constrained.ron");
const ABOVE_CRITERION: &str = include_str!("../../scenarios/above_criterion.ron");

/// Strokes of `slip_over_worn_strokes`: without its workaround, avian's rig let a slipping block
/// slide back by 0.04 mm at stroke 18 and by 0.1 to 0.6 mm on a third of the strokes from the
/// 144th on (where the block had drifted 3.5 m behind the slider's origin).
pub const WORN_STROKES: u64 = 200;

/// The cases in report order: (name, what it measures).
pub const CASES: [(&str, &str); 10] = [
    ("first_stroke_slip", "Eq. 7's slip, Table 1's rig, mu 0.40 / 0.90 / 0.95"),
    ("load_split_rigid", "the pair at 1 mm (450/550 N) and four pads at offsets"),
    ("load_split_tilting", "three blocks on a tilting platen at offsets"),
    ("tilting_moment_balance", "the tilt against the spring solution's, as a moment"),
    ("chain_forces", "four chained pads: first-stroke slips and the split"),
    ("no_creep", "a block that should stick under the whole load"),
    ("held_block", "a constrained block is carried through a stroke"),
    ("height_change_in_full", "the pair worn 2 mm, then 1 mm"),
    ("stroke_load_balance", "the stroke-mean loads sum to FT, pair 0 / 4 / 9 mm apart"),
    ("slip_over_worn_strokes", "both blocks slip, 200 strokes worn by Archard's law"),
];

/// What running the routine on one engine gives: each case's checks, or why its rig stopped.
pub type Conformance = Result<Vec<CaseResult>, RigFailure>;

/// One case's checks on one engine.
#[derive(Debug, Clone)]
pub struct CaseResult {
    pub case: &'static str,
    pub checks: Vec<Check>,
    /// Why the engine could not build this case's rig, if it cannot (`RigFailure::Unsupported`):
    /// then it has no checks, and neither passes nor fails.
    pub unsupported: Option<String>,
}

impl CaseResult {
    pub fn passed(&self) -> bool {
        !self.checks.is_empty() && self.checks.iter().all(|c| c.pass)
    }

    /// Passed, or not run because the engine does not support it: nothing in it failed.
    pub fn passed_or_unsupported(&self) -> bool {
        self.unsupported.is_some() || self.passed()
    }

    /// The largest fraction of its tolerance any check used (above 1: failed).
    pub fn worst_fraction(&self) -> f64 {
        self.checks.iter().filter_map(Check::tolerance_used).fold(0.0, f64::max)
    }
}

fn shipped(text: &str, origin: &str) -> Scenario {
    Scenario::from_ron(text, origin).expect("a shipped scenario is valid")
}

/// Runs every case on engine rig `R` as model `model`; the checks are named
/// `<model>.conformance.<case>.<what>`.
/// A case whose rig needs what the engine does not support is `unsupported` (no checks); any other
/// rig failure ends the routine.
pub fn run<R: EngineRig>(model: ModelId, settings: &RigSettings, extras: &R::Extras) -> Conformance {
    let case = |case: &'static str, checks: Result<Vec<Check>, RigFailure>| match checks {
        Ok(checks) => Ok(CaseResult {
            case,
            checks: checks
                .into_iter()
                .map(|c| {
                    let what = c
                        .name
                        .rsplit(".self_check.")
                        .next()
                        .unwrap_or(&c.name)
                        .trim_start_matches("scenario.");
                    Check { name: format!("{model}.conformance.{case}.{what}"), ..c.clone() }
                })
                .collect(),
            unsupported: None,
        }),
        Err(RigFailure::Unsupported(why)) => {
            Ok(CaseResult { case, checks: Vec::new(), unsupported: Some(why) })
        }
        Err(failure) => Err(failure),
    };
    let pick = |checks: &[Check], part: &str| -> Vec<Check> {
        checks.iter().filter(|c| c.name.contains(part)).cloned().collect()
    };
    let table1 = self_check::run::<R>(model, settings, extras)?;
    let array4 = self_check::run_on_scenario::<R>(model, &shipped(ARRAY4, "array4.ron"), settings, extras)?;
    let tilting = shipped(TILTING_TRIPLE, "tilting_triple.ron");
    let mut no_creep = pick(&table1, "creep");
    no_creep.extend(pick(&array4, "creep"));
    let mut rigid_split = pick(&table1, "load_split");
    rigid_split.extend(pick(&array4, "load_split"));
    let chain = self_check::run_on_scenario::<R>(model, &shipped(CHAIN4, "chain4.ron"), settings, extras);
    let tilting_split = self_check::run_on_scenario::<R>(model, &tilting, settings, extras);
    Ok(vec![
        case("first_stroke_slip", Ok(pick(&table1, "first_stroke_slip")))?,
        case("load_split_rigid", Ok(rigid_split))?,
        case("load_split_tilting", tilting_split.map(|checks| pick(&checks, "load_split")))?,
        case(
            "tilting_moment_balance",
            moment_balance::<R>(model, &tilting, settings, extras).map(|c| vec![c]),
        )?,
        case(
            "chain_forces",
            chain.map(|checks| checks.into_iter().filter(|c| !c.name.contains("creep")).collect()),
        )?,
        case("no_creep", Ok(no_creep))?,
        case("held_block", held_block::<R>(model, settings, extras))?,
        case("height_change_in_full", height_change::<R>(model, settings, extras))?,
        case("stroke_load_balance", stroke_load_balance::<R>(model, settings, extras))?,
        case("slip_over_worn_strokes", slip_over_worn_strokes::<R>(model, settings, extras))?,
    ])
}

/// `tilting_moment_balance`: the tilting triple worn 0, 0.5 and 1 mm; the moment the platen's
/// tilt leaves against the spring solution's, k_theta |theta - theta*| [N mm], within 1e-3 FT
/// times the widest reach max |d_i| (the moment a 1e-3 FT load error there makes).
fn moment_balance<R: EngineRig>(
    model: ModelId,
    scenario: &Scenario,
    settings: &RigSettings,
    extras: &R::Extras,
) -> Result<Check, RigFailure> {
    let array = BlockArray::from_scenario(scenario);
    let Platen::Tilting { rotational_stiffness_n_mm_per_rad: k_theta } = array.platen else {
        unreachable!("tilting_triple.ron tilts")
    };
    let worn: Vec<f64> = (0..array.len()).map(|i| 0.5 * (i % 3) as f64).collect();
    let mut rig = R::new(&array, settings, extras)?;
    rig.set_worn_heights(&worn)?;
    let expected = load::split(&array, &worn).tilt_rad;
    let reach = array.positions_mm.iter().map(|d| d.abs()).fold(0.0, f64::max);
    Ok(Check::number(
        format!("{model}.self_check.moment_n_mm_at_offsets"),
        k_theta * expected,
        k_theta * rig.frame().platen_tilt_rad,
        ToleranceSpec::Absolute(LOAD_SPLIT_TOLERANCE * array.total_load_n * reach),
    ))
}

/// `held_block`: one stroke of `constrained.ron`, block b held to the slider.
fn held_block<R: EngineRig>(
    model: ModelId,
    settings: &RigSettings,
    extras: &R::Extras,
) -> Result<Vec<Check>, RigFailure> {
    let scenario = shipped(CONSTRAINED, "constrained.ron");
    let array = BlockArray::from_scenario(&scenario);
    let mut rig = R::new(&array, settings, extras)?;
    rig.set_worn_heights(&[0.0, 0.0])?;
    let mut held = HeldBlockSlip::new(&scenario);
    held.observe(&array, &rig.stroke(None)?.slip_mm);
    Ok(held.checks(model, &array))
}

/// `height_change_in_full`: Table 1's pair worn 1 mm, then 2 mm, then 1 mm again: each split
/// as Eq. 5 gives it.
fn height_change<R: EngineRig>(
    model: ModelId,
    settings: &RigSettings,
    extras: &R::Extras,
) -> Result<Vec<Check>, RigFailure> {
    let p = Scenario::table1().params();
    let array = BlockArray::of_pair(&p);
    let mut rig = R::new(&array, settings, extras)?;
    let mut checks = Vec::new();
    for (step, worn_a) in [1.0, 2.0, 1.0].into_iter().enumerate() {
        rig.set_worn_heights(&[worn_a, 0.0])?;
        let measured = rig.contact_load_n()[0];
        let expected = load::split(&array, &[worn_a, 0.0]).load_n[0];
        checks.push(Check::number(
            format!("{model}.self_check.load_n_a_at_{worn_a}mm_step_{step}"),
            expected,
            measured,
            ToleranceSpec::Relative(LOAD_SPLIT_TOLERANCE),
        ));
    }
    Ok(checks)
}

/// Height differences of `stroke_load_balance` [mm]: Table 1's pair whole, where its slipping
/// block carries 300 N, and where it carries 50 N (Eq. 5: 500 - 50 d N).
const BALANCE_DIFFERENCES_MM: [f64; 3] = [0.0, 4.0, 9.0];

/// `stroke_load_balance`: Table 1's pair worn each of [`BALANCE_DIFFERENCES_MM`] apart (block a
/// the shorter), one stroke: the sum of the blocks' stroke-mean loads against FT. The platen and
/// blocks start and end the stroke at rest, so the contacts' impulse over it is FT times its
/// duration up to their momentum (1e-4 t at 1 mm/s: 2e-4 N over 0.5 s); the tolerance is the
/// load split's, 1e-3 FT.
fn stroke_load_balance<R: EngineRig>(
    model: ModelId,
    settings: &RigSettings,
    extras: &R::Extras,
) -> Result<Vec<Check>, RigFailure> {
    let array = BlockArray::of_pair(&Scenario::table1().params());
    let mut checks = Vec::new();
    for difference_mm in BALANCE_DIFFERENCES_MM {
        let mut rig = R::new(&array, settings, extras)?;
        rig.set_worn_heights(&[difference_mm, 0.0])?;
        let stroke = rig.stroke(None)?;
        checks.push(Check::number(
            format!("{model}.self_check.stroke_mean_load_sum_n_at_{difference_mm}mm"),
            array.total_load_n,
            stroke.load_n.iter().sum(),
            ToleranceSpec::Relative(LOAD_SPLIT_TOLERANCE),
        ));
    }
    Ok(checks)
}

/// `slip_over_worn_strokes`: `above_criterion.ron`'s pair (mu 0.47 / 0.52, both slip) for
/// [`WORN_STROKES`] strokes, each block worn by Archard's law (the rig's own hook) after every
/// stroke, every stroke simulated; for each block the stroke whose slip is furthest from the
/// quasi-static slip at that stroke's measured loads (Eq. 7), within the first-stroke tolerance.
fn slip_over_worn_strokes<R: EngineRig>(
    model: ModelId,
    settings: &RigSettings,
    extras: &R::Extras,
) -> Result<Vec<Check>, RigFailure> {
    let scenario = shipped(ABOVE_CRITERION, "above_criterion.ron");
    let array = BlockArray::from_scenario(&scenario);
    let hook = Archard::new(&array, &settings.faults);
    let mut rig = R::new(&array, settings, extras)?;
    let mut worn_mm = vec![0.0; array.len()];
    rig.set_worn_heights(&worn_mm)?;
    // Per block: (expected, measured) of the worst stroke so far.
    let mut worst: Vec<Option<(f64, f64)>> = vec![None; array.len()];
    for _ in 0..WORN_STROKES {
        let stroke = rig.stroke(None)?;
        let expected = slip::slips(&array, &stroke.load_n);
        for (i, worst) in worst.iter_mut().enumerate() {
            let error = |(expected, measured): (f64, f64)| ((measured - expected) / expected).abs();
            let this = (expected[i], stroke.slip_mm[i]);
            if worst.is_none_or(|w| error(this) > error(w)) {
                *worst = Some(this);
            }
            worn_mm[i] += hook.wear_per_cycle_mm(i, &stroke);
        }
        rig.set_worn_heights(&worn_mm)?;
    }
    Ok(worst
        .into_iter()
        .enumerate()
        .filter_map(|(i, w)| w.map(|w| (i, w)))
        .map(|(i, (expected, measured))| {
            Check::number(
                format!("{model}.self_check.worst_slip_mm_{}", scenario.block_name(i)),
                expected,
                measured,
                ToleranceSpec::Relative(SLIP_TOLERANCE),
            )
        })
        .collect())
}
