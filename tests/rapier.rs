//! The rapier rig: cycle jumping against simulating every stroke, and blow-ups reported as such.

use janus::models::{Model, ModelId};
use janus::observe::Unobserved;
use janus::rapier_model::RapierRig;
use janus::scenario::load;
use std::path::Path;
use std::process::Command;

fn fixture(name: &str) -> janus::scenario::Scenario {
    load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)).unwrap().scenario
}

#[test]
fn a_jumped_run_matches_an_unjumped_run_within_its_error_estimate() {
    let jumped_scenario = fixture("fast_wear.ron");
    let mut every_stroke = jumped_scenario.clone();
    every_stroke.rapier.jump_error_budget = Some(0.0); // every stroke simulated

    let jumped = RapierRig.run(&jumped_scenario, &mut Unobserved).unwrap();
    let unjumped = RapierRig.run(&every_stroke, &mut Unobserved).unwrap();
    let (js, us) = (jumped.outcome.statistics.unwrap(), unjumped.outcome.statistics.unwrap());
    assert_eq!(us.strokes_simulated, every_stroke.cycles + 1, "one stroke per cycle, plus the last state");
    assert_eq!(us.estimated_jump_error, 0.0);
    assert!(
        js.strokes_simulated < us.strokes_simulated / 3,
        "jumping saves strokes: {}",
        js.strokes_simulated
    );

    let reference = unjumped.trajectory.unwrap();
    let mut worst: f64 = 0.0;
    for s in jumped.trajectory.unwrap().samples() {
        let u = reference.samples().iter().find(|u| u.cycle == s.cycle).unwrap();
        worst = worst.max((s.height_difference - u.height_difference).abs());
    }
    assert!(
        worst <= js.estimated_jump_error,
        "largest dH difference {worst:.3e} exceeds the estimate {:.3e}",
        js.estimated_jump_error
    );
    let (tj, tu) =
        (jumped.outcome.time_constant_cycles.unwrap(), unjumped.outcome.time_constant_cycles.unwrap());
    assert!((tj / tu - 1.0).abs() < 0.02, "time constants {tj} vs {tu}");
}

#[test]
fn the_unjumped_rig_reproduces_the_map() {
    // One stroke per cycle is the map's own recursion (Eq. 4) with measured loads and slips.
    // The rig's loads carry ~1e-5 relative error (contact compliance in series with kN: the 1 mm
    // split reads 450.003 N), about 1e-4 of the initial wear imbalance; the unstable growth keeps
    // that relative size, so dH must agree to 1e-3 relative (ten times that).
    let mut s = fixture("fast_wear.ron");
    s.cycles = 200;
    s.rapier.jump_error_budget = Some(0.0);
    let rig = RapierRig.run(&s, &mut Unobserved).unwrap().trajectory.unwrap();
    let map = ModelId::Map.model().run(&s, &mut Unobserved).unwrap().trajectory.unwrap();
    for m in map.samples() {
        let r = rig.samples().iter().find(|r| r.cycle == m.cycle).unwrap();
        assert!(
            (r.height_difference - m.height_difference).abs() <= 1e-3 * m.height_difference.abs(),
            "cycle {}: rig {} vs map {}",
            m.cycle,
            r.height_difference,
            m.height_difference
        );
    }
}

#[test]
fn a_blow_up_is_reported_with_its_cycle_and_exit_status_3() {
    let out = Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(["validate", "tests/fixtures/unstable_timestep.ron", "--models", "map,rapier"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(3), "{stdout}");
    assert!(stdout.contains("SIMULATION FAILED: rapier failed at cycle"), "{stdout}");
    assert!(!stdout.contains("rapier       zero_wear"), "a failed run is never classified: {stdout}");
}
