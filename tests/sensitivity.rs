//! The fault rows of docs/sensitivity.md for table1 stay true: four named engine faults are
//! caught, and `wear_through_set_shape` is inert, not missed: it moves no check by a thousandth of
//! its tolerance (it changes nothing on the rig's half-space slider). The bisections are a user command (`janus sensitivity`), not run here. The test is
//! ignored by plain `cargo test` (it takes ~20 s of engine runs); `.ci/run` runs it.

mod common;

use janus::cli::models::model;
use janus::outcome::ModelId;
use janus::study::sensitivity;

#[test]
#[ignore = "five rapier runs of table1 (~20 s): .ci/run runs it with `cargo test -- --ignored`"]
fn the_documented_fault_rows_hold_on_table1() {
    let scenario = common::scenario("scenarios/table1.ron");
    let map_run = sensitivity::reference(&scenario, model(ModelId::Map).as_ref()).unwrap();
    let (_, clean) = sensitivity::baseline(&scenario, &map_run);
    let rows = sensitivity::fault_rows(&scenario, &map_run, Some(&clean), &|_| {});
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
    let blind = sensitivity::fault_rows(&scenario, &map_run, None, &|_| {});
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
    let e = sensitivity::study(&scenario, &FailingMap, &|_| {}).unwrap_err();
    assert_eq!((e.failure.model, e.failure.reason.as_str()), (ModelId::Map, "NaN on purpose"));
    assert!(e.to_string().contains("the map, the reference of the study, failed"), "{e}");
}
