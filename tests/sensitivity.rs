//! The fault rows of docs/sensitivity.md for table1 stay true: four named engine faults are
//! caught, and `wear_through_set_shape` is inert, not missed: it moves no check by a thousandth of
//! its tolerance (it changes nothing on the rig's half-space slider); and every engine built in
//! takes its faults through the rig layer. The bisections are a user command (`janus
//! sensitivity`), not run here. The engine tests are ignored by plain `cargo test` (each takes
//! ~20 s of engine runs); `.ci/run` runs them.

mod common;

use janus::cli::models::model;
use janus::outcome::ModelId;
use janus::study::sensitivity;

#[test]
#[ignore = "five rapier runs of table1 (~20 s): .ci/run runs it with `cargo test -- --ignored`"]
fn the_documented_fault_rows_hold_on_table1() {
    let scenario = common::scenario("scenarios/table1.ron");
    let map_run = sensitivity::reference(&scenario, model(ModelId::Map).as_ref()).unwrap();
    let rapier = |faults| janus::cli::models::with_faults(ModelId::Rapier, faults).unwrap();
    let (_, clean) = sensitivity::baseline(&scenario, &map_run, &rapier);
    let rows = sensitivity::fault_rows(&scenario, &map_run, &rapier, Some(&clean), &|_| {});
    let caught: Vec<(&str, bool, bool)> =
        rows.iter().map(|r| (r.fault.as_str(), r.caught, r.inert)).collect();
    assert_eq!(
        caught,
        [
            ("default_contact_softness", true, false),
            ("friction_combined_by_average", true, false),
            ("friction_in_bias_pass_off", true, false),
            ("wear_through_set_shape", false, true),
            ("wear_from_the_other_blocks_load", true, false),
        ]
    );
    // Without the clean run to compare with, nothing can be called inert: a miss is a miss.
    let blind = sensitivity::fault_rows(&scenario, &map_run, &rapier, None, &|_| {});
    assert!(blind.iter().all(|r| !r.inert));
    let creep = &rows[2].failed_checks;
    assert!(creep.iter().any(|c| c == "rapier.self_check.sticking_block_creep_mm"), "{creep:?}");
    let other_load = &rows[4].failed_checks;
    assert!(other_load.iter().any(|c| c == "rapier.trajectory_height_difference"), "{other_load:?}");
}

/// A reference that cannot run: the study stops with a simulation failure (exit 3 in `janus
/// sensitivity`), not with "bad input".
struct FailingMap;

impl janus::execute::Model for FailingMap {
    fn id(&self) -> ModelId {
        ModelId::Map
    }
    fn start(
        &self,
        _: &janus::scenario::Scenario,
    ) -> Result<janus::execute::Start, janus::outcome::ModelFailure> {
        Err(janus::outcome::ModelFailure { model: ModelId::Map, cycle: 0, reason: "NaN on purpose".into() })
    }
}

#[test]
fn a_failing_reference_stops_the_study_as_a_simulation_failure() {
    let scenario = common::scenario("scenarios/table1.ron");
    let rapier = |faults| janus::cli::models::with_faults(ModelId::Rapier, faults).unwrap();
    let e = sensitivity::study(&scenario, &FailingMap, &rapier, &|_| {}).unwrap_err();
    assert_eq!((e.failure.model, e.failure.reason.as_str()), (ModelId::Map, "NaN on purpose"));
    assert!(e.to_string().contains("the map, the reference of the study, failed"), "{e}");
}

/// Every engine built in takes its faults through the rig layer: on a short fast-wear run each
/// agrees without a fault and the gate catches a wear hook fed the other block's load.
#[test]
#[ignore = "ten rig runs per engine (~20 s): .ci/run runs it with `cargo test -- --ignored`"]
fn every_engine_takes_its_faults_through_the_rig_layer() {
    let scenario = common::scenario("tests/fixtures/fast_wear.ron");
    let map_run = sensitivity::reference(&scenario, model(ModelId::Map).as_ref()).unwrap();
    for engine in janus::cli::models::engines() {
        let faulted = |faults| janus::cli::models::with_faults(engine, faults).unwrap();
        let (verdict, clean) = sensitivity::baseline(&scenario, &map_run, &faulted);
        assert_eq!(verdict, janus::compare::Verdict::Agree, "{engine}");
        let rows = sensitivity::fault_rows(&scenario, &map_run, &faulted, Some(&clean), &|_| {});
        let other_load = rows.iter().find(|r| r.fault == "wear_from_the_other_blocks_load").unwrap();
        assert!(other_load.caught, "{engine}: {other_load:?}");
        // Caught by the engine's own checks, or (avian: its rig blows up under this fault,
        // docs/engine-findings.md, avian 7) by that engine's simulation failure.
        let own = |c: &String| {
            c.starts_with(&format!("{engine}."))
                || c.starts_with(&format!("simulation failed: {engine} failed"))
        };
        assert!(other_load.failed_checks.iter().all(own), "{other_load:?}");
    }
}
