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
use janus::rig::faults::EngineFaults;
use janus::rig::model::RigModel;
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
        let mut rig =
            AvianRig::new(&array, &settings, &AvianExtras { substeps, ..AvianExtras::default() }).unwrap();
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

/// A block that slips through a stroke ends it at the friction limit (kL x = mu FN); once it
/// stands some hundred mm from the slider's origin, avian's friction lets it slide back by 0.1 to
/// 0.6 mm on some strokes after the slider stops. The rig puts every block back at the origin
/// before each stroke; with the `blocks_left_behind` fault it leaves them where they slipped, as
/// it did before, and on `above_criterion.ron` (both blocks slip, ~25 mm a stroke) avian's dH
/// after 2000 cycles falls more than 5 % short of the map's (14 % measured), where the rig as
/// shipped is within 0.1 %.
#[test]
fn a_block_left_far_behind_the_sliders_origin_slides_back_at_the_friction_limit() {
    let mut s = common::scenario("scenarios/above_criterion.ron").scenario;
    s.cycles = 2000.into();
    let dh = |model: &dyn janus::execute::Model| {
        common::run_model(model, &s).outcome.final_height_difference.expect("a pair has a dH")
    };
    let map = common::run(ModelId::Map, &s).outcome.final_height_difference.unwrap();
    let avian = |faults| RigModel::<AvianRig>::new(ModelId::Avian, faults);
    let shipped = dh(&avian(EngineFaults::default()));
    assert!(
        ((shipped - map) / map).abs() < 1e-3,
        "the rig as shipped: avian {shipped} against the map's {map}"
    );
    let left_behind = dh(&avian(EngineFaults { blocks_left_behind: true, ..EngineFaults::default() }));
    let shortfall = (map - left_behind) / map;
    assert!(
        shortfall > 0.05,
        "with the blocks left where they slipped, avian's dH after 2000 cycles is {left_behind} \
         against the map's {map} ({:.2} % short): the back-slide is gone, and the rig need not move \
         each block back to the origin",
        100.0 * shortfall
    );
}

/// Sixteen blocks on one rigid platen blow up in avian at the defaults: the first block runs away
/// while the rig first settles (at 416986 mm/s, whatever the spacing: 10, 20 or 40 mm). Eight,
/// ten and twelve settle and stroke; rapier runs 16 (`benches/rig.rs`) and 64 (`tests/arrays.rs`).
/// It lies in the platen's loop of N critically damped normal springs: a 10 kg platen instead of
/// the 1 kg default settles and strokes all sixteen (a 0.1 kg platen or 1 kg blocks blow up
/// sooner). That is no workaround: a platen that heavy needs more than the default 150 settle
/// steps (Table 1's 1 mm split then read 452.2 N for 450 in rapier and 451.1 N in avian).
#[test]
fn sixteen_blocks_on_one_platen_blow_up_unless_the_platen_is_heavier() {
    let mut scenario = Scenario::table1();
    let settled = |scenario: &Scenario, settings: &RigSettings| {
        let array = BlockArray::from_scenario(scenario);
        let mut rig = AvianRig::new(&array, settings, &AvianExtras::default())?;
        rig.set_worn_heights(&vec![0.0; array.len()]).map(|()| rig)
    };
    scenario.blocks.resize(16, scenario.blocks[0].clone());
    let result = settled(&scenario, &RigSettings::default()).map(|_| ());
    assert!(
        matches!(result, Err(janus::rig::contract::RigFailure::RunawayVelocity(..))),
        "sixteen blocks settle in avian ({result:?}): the blow-up is gone; measure N = 16 in benches/rig.rs"
    );
    let heavy_platen = RigSettings { platen_mass_t: 1e-2, ..RigSettings::default() };
    settled(&scenario, &heavy_platen)
        .expect("sixteen blocks settle under a 10 kg platen")
        .stroke(None)
        .expect("and make a stroke");
    scenario.blocks.truncate(8);
    settled(&scenario, &RigSettings::default())
        .expect("eight blocks settle")
        .stroke(None)
        .expect("eight blocks make a stroke");
}
