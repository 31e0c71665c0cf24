//! Checks that the engine is configured well enough to be compared at all, against the
//! quasi-static formulas (Eqs. 1, 2, 5, 7), with the scenario's rig settings: on the paper's
//! Table 1 rig ([`run`]) and on the scenario's own rig ([`run_on_scenario`], its own mu, kN, kL
//! and offsets). They go into the report and fail the verdict when violated.

use super::contract::{EngineRig, RigFailure};
use super::settings::RigSettings;
use crate::analytic::array::{load, slip, BlockArray};
use crate::outcome::{Check, ModelId, ToleranceSpec};
use crate::scenario::Scenario;

/// First-stroke slip, relative to Eq. 7's So.
pub const SLIP_TOLERANCE: f64 = 2e-3;
/// Load split with a 1 mm height difference, relative to Eq. 5.
pub const LOAD_SPLIT_TOLERANCE: f64 = 1e-3;
/// Creep of a block that should stick for the whole stroke, as a fraction of the stroke.
pub const CREEP_TOLERANCE: f64 = 1e-4;
/// Slip of a constrained (held) block in any stroke, as a fraction of the stroke: a held block
/// that slipped this much would wear at 1e-3 of a free block's rate under the same load, and the
/// map wears it not at all.
pub const HELD_SLIP_TOLERANCE: f64 = 1e-3;

fn check(model: ModelId, name: &str, expected: f64, actual: f64, tolerance: ToleranceSpec) -> Check {
    Check::number(format!("{model}.self_check.{name}"), expected, actual, tolerance)
}

pub fn run<R: EngineRig>(
    model: ModelId,
    settings: &RigSettings,
    extras: &R::Extras,
) -> Result<Vec<Check>, RigFailure> {
    let check = |name: &str, expected, actual, tolerance| check(model, name, expected, actual, tolerance);
    let mut checks = Vec::new();
    let table1 = Scenario::table1();
    let first_stroke = |mu_a: f64, mu_b: f64, checks: &mut Vec<Check>| -> Result<R, RigFailure> {
        let mut s = table1.clone();
        (s.blocks[0].friction, s.blocks[1].friction) = (mu_a, mu_b);
        let p = s.params();
        let mut rig = R::new(&BlockArray::of_pair(&p), settings, extras)?;
        rig.set_worn_heights(&[0.0, 0.0])?;
        let stroke = rig.stroke(None)?;
        for (mu, slip) in [(mu_a, stroke.slip_mm[0]), (mu_b, stroke.slip_mm[1])] {
            // Eq. 7: So = L - mu FT / (2 kL)
            let expected = p.stroke_mm - mu * p.total_load_n / (2.0 * p.blocks[0].lateral_stiffness_n_per_mm);
            let name = format!("first_stroke_slip_mm_mu_{mu:.2}");
            if !checks.iter().any(|c| c.name.ends_with(&name)) {
                checks.push(check(&name, expected, slip, ToleranceSpec::Relative(SLIP_TOLERANCE)));
            }
        }
        Ok(rig)
    };
    let mut rig = first_stroke(0.4, 0.9, &mut checks)?;
    first_stroke(0.95, 0.9, &mut checks)?;

    // Eq. 5 with h_a - h_b = 1 mm: 450 / 550 N.
    let p = table1.params();
    rig.set_worn_heights(&[1.0, 0.0])?;
    let load = rig.contact_load_n();
    let expected_a = 0.5 * (p.total_load_n - p.reference_normal_stiffness_n_per_mm * 1.0);
    checks.push(check(
        "load_split_n_a_at_1mm",
        expected_a,
        load[0],
        ToleranceSpec::Relative(LOAD_SPLIT_TOLERANCE),
    ));
    checks.push(check(
        "load_split_n_b_at_1mm",
        p.total_load_n - expected_a,
        load[1],
        ToleranceSpec::Relative(LOAD_SPLIT_TOLERANCE),
    ));

    // Block a lifted off, block b under the whole load with mu FT = 900 N > kL L = 500 N.
    rig.set_worn_heights(&[p.height_scale_mm() + 2.0, 0.0])?;
    let stroke = rig.stroke(None)?;
    checks.push(check(
        "sticking_block_creep_mm",
        0.0,
        stroke.slip_mm[1],
        ToleranceSpec::Absolute(CREEP_TOLERANCE * p.stroke_mm),
    ));
    Ok(checks)
}

/// The same checks on the scenario's own rig (`rapier.self_check.scenario.*`), against the
/// coupling's own load and slip solves (`analytic::array`, used alike by the map): each free
/// block's first-stroke slip from the unworn rig; the load split at known height offsets (the
/// pair: block a worn 1 mm, Eq. 5, each load within 1e-3 of its own; N blocks or another
/// coupling: blocks worn 0, 0.5 and 1 mm in turn, every load within 1e-3 FT); and on the rigid
/// platen without a chain the creep of each block that can stick under the whole load
/// (mu FT >= kL L), the others lifted clear. A constrained block is checked over the whole run
/// instead ([`HeldBlockSlip`]).
pub fn run_on_scenario<R: EngineRig>(
    model: ModelId,
    scenario: &Scenario,
    settings: &RigSettings,
    extras: &R::Extras,
) -> Result<Vec<Check>, RigFailure> {
    let check = |name: &str, expected, actual, tolerance| check(model, name, expected, actual, tolerance);
    let array = BlockArray::from_scenario(scenario);
    let pair = scenario.is_paper_pair();
    let n = array.len();
    let mut checks = Vec::new();
    let name = |what: &str| format!("scenario.{what}");
    let creep = ToleranceSpec::Absolute(CREEP_TOLERANCE * array.stroke_mm);
    let mut rig = R::new(&array, settings, extras)?;
    let unworn = vec![0.0; n];
    rig.set_worn_heights(&unworn)?;
    let stroke = rig.stroke(None)?;
    let expected_slip = slip::slips(&array, &load::split(&array, &unworn).load_n);
    for (i, b) in array.blocks.iter().enumerate() {
        if b.constrained {
            continue;
        }
        let tolerance = if expected_slip[i] > 0.0 { ToleranceSpec::Relative(SLIP_TOLERANCE) } else { creep };
        checks.push(check(
            &name(&format!("first_stroke_slip_mm_{}", scenario.block_name(i))),
            expected_slip[i],
            stroke.slip_mm[i],
            tolerance,
        ));
    }

    let (worn, at): (Vec<f64>, &str) = if pair {
        (vec![1.0, 0.0], "at_1mm")
    } else {
        ((0..n).map(|i| 0.5 * (i % 3) as f64).collect(), "at_offsets")
    };
    rig.set_worn_heights(&worn)?;
    let measured = rig.contact_load_n();
    let expected = load::split(&array, &worn).load_n;
    for i in 0..n {
        let tolerance = if pair && expected[i] > 0.0 {
            ToleranceSpec::Relative(LOAD_SPLIT_TOLERANCE)
        } else {
            ToleranceSpec::Absolute(LOAD_SPLIT_TOLERANCE * array.total_load_n)
        };
        checks.push(check(
            &name(&format!("load_split_n_{}_{at}", scenario.block_name(i))),
            expected[i],
            measured[i],
            tolerance,
        ));
    }

    // The others lifted well clear: twice the height difference that moves the whole load.
    if !array.is_rigid_and_uncoupled() {
        return Ok(checks);
    }
    let k_min = array.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).fold(f64::INFINITY, f64::min);
    let offsets = array.blocks.iter().map(|b| b.height_offset_mm);
    let offset_range =
        offsets.clone().fold(f64::NEG_INFINITY, f64::max) - offsets.fold(f64::INFINITY, f64::min);
    let clear_mm = 2.0 * (array.total_load_n / k_min + offset_range);
    for (i, b) in array.blocks.iter().enumerate() {
        if b.constrained || b.friction * array.total_load_n < b.lateral_stiffness_n_per_mm * array.stroke_mm {
            continue;
        }
        let worn: Vec<f64> = (0..n).map(|j| if j == i { 0.0 } else { clear_mm }).collect();
        rig.set_worn_heights(&worn)?;
        let stroke = rig.stroke(None)?;
        checks.push(check(
            &name(&format!("sticking_block_creep_mm_{}", scenario.block_name(i))),
            0.0,
            stroke.slip_mm[i],
            creep,
        ));
    }
    Ok(checks)
}

/// The largest slip of each constrained block over a run's strokes, checked against zero
/// (`rapier.self_check.held_block_slip_mm_*`): the joint that holds it to the slider must carry
/// it through every stroke.
#[derive(Debug, Clone)]
pub struct HeldBlockSlip {
    names: Vec<String>,
    worst_mm: Vec<Option<f64>>,
}

impl HeldBlockSlip {
    pub fn new(scenario: &Scenario) -> HeldBlockSlip {
        let n = scenario.blocks.len();
        HeldBlockSlip { names: (0..n).map(|i| scenario.block_name(i)).collect(), worst_mm: vec![None; n] }
    }

    /// Notes one stroke's measured slips.
    pub fn observe(&mut self, array: &BlockArray, slip_mm: &[f64]) {
        for (i, b) in array.blocks.iter().enumerate() {
            if b.constrained && self.worst_mm[i].is_none_or(|w| slip_mm[i].abs() > w.abs()) {
                self.worst_mm[i] = Some(slip_mm[i]);
            }
        }
    }

    pub fn checks(&self, model: ModelId, array: &BlockArray) -> Vec<Check> {
        (0..self.worst_mm.len())
            .filter_map(|i| {
                let worst = self.worst_mm[i]?;
                Some(check(
                    model,
                    &format!("held_block_slip_mm_{}", self.names[i]),
                    0.0,
                    worst,
                    ToleranceSpec::Absolute(HELD_SLIP_TOLERANCE * array.stroke_mm),
                ))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_block_that_slips_more_than_a_thousandth_of_the_stroke_fails() {
        let mut s = Scenario::table1();
        s.blocks[1].constrained = true;
        let p = BlockArray::from_scenario(&s); // L = 50 mm: the limit is 0.05 mm
        let mut held = HeldBlockSlip::new(&s);
        held.observe(&p, &[30.0, 0.04]);
        assert!(held.checks(ModelId::Rapier, &p).iter().all(|c| c.pass));
        held.observe(&p, &[30.0, -0.06]);
        held.observe(&p, &[30.0, 0.01]);
        let checks = held.checks(ModelId::Rapier, &p);
        assert_eq!(checks.len(), 1, "only the constrained block is checked");
        assert!(!checks[0].pass, "{:?}", checks[0]);
        assert_eq!(checks[0].actual, crate::outcome::CheckValue::Number(-0.06), "the worst stroke is kept");
    }
}
