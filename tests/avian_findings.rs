//! avian3d 0.7 defects the rig works around (docs/engine-findings.md, "avian3d 0.7.0"). Each test
//! shows the defect is still there; when one fails, avian has fixed it and the workaround can be
//! reconsidered.
#![cfg(feature = "avian")]

mod common;

use janus::analytic::array::BlockArray;
use janus::avian_model::engine::AvianRig;
use janus::avian_model::settings::AvianExtras;
use janus::outcome::ModelId;
use janus::rig::contract::EngineRig;
use janus::rig::settings::RigSettings;
use janus::scenario::Scenario;

/// `ContactPair::total_normal_impulse` adds each substep's accumulated impulse (not its
/// increment) in both the solve and the relax pass, so over dt it reads twice the contact force,
/// at any substep count. The rig reads the last substep's accumulated impulses instead
/// (`AvianRig::block_contact_load_n`), which the conformance routine holds to the spring solution.
#[test]
fn total_normal_impulse_over_dt_reads_twice_the_load() {
    let scenario = Scenario::from_ron(include_str!("../scenarios/table1.ron"), "table1").unwrap();
    let array = BlockArray::from_scenario(&scenario);
    let settings = RigSettings::default();
    for substeps in [1, 4, 12] {
        let mut rig = AvianRig::new(&array, &settings, &AvianExtras { substeps, ..AvianExtras::default() });
        // worn 1 mm apart: 450 / 550 N (Eq. 5)
        rig.set_worn_heights(&[1.0, 0.0]).unwrap();
        let loads = rig.contact_load_n();
        assert!((loads[0] - 450.0).abs() < 1.0 && (loads[1] - 550.0).abs() < 1.0, "{loads:?}");
        for (i, load) in loads.iter().enumerate() {
            let total = rig.slider_contact(i).unwrap().total_normal_impulse_magnitude() / settings.timestep_s;
            let ratio = total / load;
            assert!(
                (ratio - 2.0).abs() < 1e-3,
                "{substeps} substeps, block {i}: total_normal_impulse / dt reads {ratio:.4} x the load \
                 ({total:.3} N against {load:.3} N): the defect is fixed, and the rig could read it"
            );
        }
    }
}

/// A block that slips through every stroke ends it at the friction limit (kL x = mu FN), and
/// avian's velocity-level friction lets it slide back by 0.2-0.5 mm once the slider stops, on
/// some strokes and not others. On `above_criterion.ron` (both blocks slip) block b's slip runs
/// ~1 % long from the fifth stroke, its wear with it, and the wear difference that drives dH
/// ~10 % short: after 2000 cycles avian's dH is 14 % below the map's, rapier's within 0.1 %.
/// avian is therefore left out of the default runs (`ModelInfo::runs_by_default`).
#[test]
fn a_block_at_the_friction_limit_slides_back_and_avians_height_difference_falls_behind() {
    let mut s = common::scenario("scenarios/above_criterion.ron").scenario;
    s.cycles = 2000.into();
    let dh = |model| common::run(model, &s).outcome.final_height_difference.expect("a pair has a dH");
    let (map, rapier, avian) = (dh(ModelId::Map), dh(ModelId::Rapier), dh(ModelId::Avian));
    assert!(
        ((rapier - map) / map).abs() < 1e-3,
        "the reference rig: rapier {rapier} against the map's {map}"
    );
    let shortfall = (map - avian) / map;
    assert!(
        shortfall > 0.05,
        "avian's dH after 2000 cycles is {avian} against the map's {map} ({:.2} % short): the \
         back-slide is gone; run avian by default and put it in the gate",
        100.0 * shortfall
    );
}

/// Sixteen blocks on one rigid platen blow up in avian at the defaults: the outermost block runs
/// away while the rig first settles. Eight settle and stroke; rapier runs 16 (`benches/rig.rs`)
/// and 64 (`tests/arrays.rs`). Twelve settle and stroke here but blow up in `janus validate`'s
/// self-checks.
#[test]
fn sixteen_blocks_on_one_platen_blow_up() {
    let mut scenario = Scenario::table1();
    let settled = |scenario: &Scenario| {
        let array = BlockArray::from_scenario(scenario);
        let mut rig = AvianRig::new(&array, &RigSettings::default(), &AvianExtras::default());
        rig.set_worn_heights(&vec![0.0; array.len()]).map(|()| rig)
    };
    scenario.blocks.resize(16, scenario.blocks[0].clone());
    let result = settled(&scenario).map(|_| ());
    assert!(
        matches!(result, Err(janus::rig::contract::RigFailure::RunawayVelocity(..))),
        "sixteen blocks settle in avian ({result:?}): the blow-up is gone; measure N = 16 in benches/rig.rs"
    );
    scenario.blocks.truncate(8);
    settled(&scenario).expect("eight blocks settle").stroke(None).expect("eight blocks make a stroke");
}
