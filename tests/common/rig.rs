//! Rig measurements shared by the engines' finding tests: Table 1's pair built on any engine,
//! and one stroke's contact losses and stroke-mean load.

use janus::analytic::array::BlockArray;
use janus::outcome::{Check, CheckValue};
use janus::rig::contract::EngineRig;
use janus::rig::settings::RigSettings;
use janus::rig::springs::slider_target_mm;
use janus::scenario::Scenario;

/// Table 1's unworn pair on engine `R`, at the rig's default settings.
pub fn table1_rig<R: EngineRig>(extras: &R::Extras) -> R {
    R::new(&BlockArray::of_pair(&Scenario::table1().params()), &RigSettings::default(), extras)
        .expect("the rig builds")
}
/// The stroke of Table 1's pair worn `difference_mm` apart (block a the shorter, and the one that
/// slips), after a first stroke: the steps on which block a lost its contact with the slider and
/// its stroke-mean load [N].
pub fn contact_losses<R: EngineRig>(extras: &R::Extras, difference_mm: f64) -> (usize, f64) {
    contact_losses_on(table1_rig::<R>(extras), difference_mm)
}

/// [`contact_losses`] on a rig built already.
pub fn contact_losses_on<R: EngineRig>(mut rig: R, difference_mm: f64) -> (usize, f64) {
    rig.set_worn_heights(&[difference_mm, 0.0]).unwrap();
    rig.stroke(None).unwrap();
    rig.recentre();
    let start = rig.block_x_mm();
    rig.set_lateral_anchors(&start);
    let steps = rig.settings().stroke_steps();
    let stroke_mm = rig.array().stroke_mm;
    let (mut lost, mut load_sum) = (0, 0.0);
    for k in 1..=steps {
        rig.step_slider_to(slider_target_mm(stroke_mm, k, steps)).unwrap();
        let load = rig.contact_load_n()[0];
        lost += usize::from(load == 0.0);
        load_sum += load;
    }
    (lost, load_sum / steps as f64)
}

/// The value of the check whose name ends in `.<what>`.
pub fn value<'a>(checks: impl IntoIterator<Item = &'a Check>, what: &str) -> f64 {
    let suffix = format!(".{what}");
    let check =
        checks.into_iter().find(|k| k.name.ends_with(&suffix)).unwrap_or_else(|| panic!("no check {what}"));
    match check.actual {
        CheckValue::Number(v) => v,
        ref other => panic!("{what} is {other:?}"),
    }
}
