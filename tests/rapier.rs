//! The rapier rig: cycle jumping against simulating every stroke, and blow-ups reported as such.

mod common;

use common::run;
use janus::outcome::ModelId;

fn fixture(name: &str) -> janus::scenario::Scenario {
    common::scenario(&format!("tests/fixtures/{name}")).scenario
}

#[test]
fn a_jumped_run_matches_an_unjumped_run_within_its_error_estimate() {
    let jumped_scenario = fixture("fast_wear.ron");
    let mut every_stroke = jumped_scenario.clone();
    every_stroke.simulation.jump_error_budget = Some(0.0); // every stroke simulated

    // The two runs side by side: the unjumped one alone is 601 strokes.
    let (jumped, unjumped) = std::thread::scope(|threads| {
        let unjumped = threads.spawn(|| run(ModelId::Rapier, &every_stroke));
        (run(ModelId::Rapier, &jumped_scenario), unjumped.join().unwrap())
    });
    let (js, us) = (jumped.outcome.statistics.unwrap(), unjumped.outcome.statistics.unwrap());
    assert_eq!(
        us.strokes_simulated,
        every_stroke.cycles.count() + janus::rig::FINAL_STATE_STROKES,
        "one stroke per cycle, plus the last state's, which measure the scatter"
    );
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
    // that relative size, so dH must agree to 1e-3 relative (ten times that). This is where the
    // rig's stated dH error, RAPIER_RELATIVE_HEIGHT_DIFFERENCE_ERROR, comes from, in both
    // precisions.
    let mut s = fixture("fast_wear.ron");
    s.cycles = 200.into();
    s.simulation.jump_error_budget = Some(0.0);
    let map = run(ModelId::Map, &s).trajectory.unwrap();
    let bound = janus::rapier_model::RAPIER_RELATIVE_HEIGHT_DIFFERENCE_ERROR;
    let (f64_rig, f32_rig) = std::thread::scope(|threads| {
        let f32_rig = threads.spawn(|| run(ModelId::RapierF32, &s));
        (run(ModelId::Rapier, &s), f32_rig.join().unwrap())
    });
    for rig in [f64_rig, f32_rig] {
        let trajectory = rig.trajectory.unwrap();
        let mut worst: f64 = 0.0;
        for m in map.samples() {
            let r = trajectory.samples().iter().find(|r| r.cycle == m.cycle).unwrap();
            let relative =
                (r.height_difference - m.height_difference).abs() / m.height_difference.abs().max(1e-12);
            worst = worst.max(relative);
            assert!(
                relative <= bound,
                "{}: cycle {}: rig {} vs map {}",
                rig.model,
                m.cycle,
                r.height_difference,
                m.height_difference
            );
        }
        eprintln!("{}: worst relative dH error {worst:.2e} (stated bound {bound:e})", rig.model);
    }
}

#[test]
fn a_blow_up_is_reported_with_its_cycle_and_exit_status_3() {
    let out = common::janus(&["validate", "tests/fixtures/unstable_timestep.ron", "--models", "map,rapier"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(3), "{stdout}");
    assert!(stdout.contains("SIMULATION FAILED: rapier failed at cycle"), "{stdout}");
    assert!(!stdout.contains("rapier       zero_wear"), "a failed run is never classified: {stdout}");
}

#[test]
fn the_rig_runs_away_from_the_unstable_symmetric_state_as_the_map_does() {
    // Identical blocks, mu = 0.95: the symmetric steady state is unstable (growth 0.9 Xs per
    // cycle, tests/edge_cases.rs). A 1 um offset on a gives f0 = 0.50005; at Xs = 0.05 it grows
    // by e^(0.045 n), so within ~200 cycles one block takes the whole load.
    let mut s = fixture("fast_wear.ron");
    s.blocks[0].friction = 0.95;
    s.blocks[0].height_offset_mm = 1e-3;
    let (rig, map) = (run(ModelId::Rapier, &s).outcome, run(ModelId::Map, &s).outcome);
    assert_eq!(map.regime, janus::outcome::Regime::ZeroWear);
    assert_eq!(rig.regime, map.regime, "rig {rig:?}");
    let (r, m) = (rig.final_load_fraction_a.unwrap(), map.final_load_fraction_a.unwrap());
    assert!((r - m).abs() < 5e-3, "final FN_a/FT: rig {r} vs map {m}");
}

#[test]
fn a_rig_measured_before_it_settles_fails_its_own_load_split_self_check() {
    // The example: settle_steps 0 read 0 N / 500 N on the load split while every
    // comparison passed. The scenario's own self-checks now run with its own settings.
    let mut s = fixture("fast_wear.ron");
    s.cycles = 10.into();
    s.simulation.settle_steps = Some(0);
    let run = run(ModelId::Rapier, &s);
    let failed: Vec<&str> = run.self_checks.iter().filter(|c| !c.pass).map(|c| c.name.as_str()).collect();
    assert!(failed.contains(&"rapier.self_check.scenario.load_split_n_a_at_1mm"), "{failed:?}");
}

#[test]
fn the_scenario_self_checks_use_the_scenarios_own_blocks() {
    // mixed_blocks: kN 130/90, kL 8, offset 0.3 mm: Eq. 5 gives 521.77 N on a at 1 mm.
    let s = common::scenario("scenarios/mixed_blocks.ron").scenario;
    let mut short = s.clone();
    short.cycles = 1.into();
    let checks = run(ModelId::Rapier, &short).self_checks;
    let split = checks.iter().find(|c| c.name == "rapier.self_check.scenario.load_split_n_a_at_1mm").unwrap();
    assert!(split.pass, "{split:?}");
    let janus::outcome::CheckValue::Number(expected) = split.expected else { panic!("{split:?}") };
    assert!((expected - 521.772727).abs() < 1e-5, "{expected}");
}

#[test]
fn a_constrained_block_is_held_by_the_rig_and_worn_by_its_measured_slip() {
    // Sect. 2.4: block b moves with the slider. The rig holds it with a joint and the wear hook
    // treats it like any block, so its wear is its measured slip's, which must stay below
    // 1e-3 L in every stroke (the check), while block a slips and wears as the map says.
    let mut s = fixture("fast_wear.ron");
    s.blocks[1].constrained = true;
    s.cycles = 20.into();
    s.simulation.jump_error_budget = Some(0.0);
    let rig = run(ModelId::Rapier, &s);
    let held = rig.self_checks.iter().find(|c| c.name == "rapier.self_check.held_block_slip_mm_b");
    assert!(held.is_some_and(|c| c.pass), "{held:?}");
    assert!(!rig.self_checks.iter().any(|c| c.name.contains("held_block_slip_mm_a")), "a is free");
    let samples = rig.trajectory.unwrap();
    let map = run(ModelId::Map, &s).trajectory.unwrap();
    for (r, m) in samples.samples().iter().zip(map.samples()) {
        assert!(
            r.blocks[1].slip_fraction.abs() <= 1e-3,
            "cycle {}: held slip fraction {}",
            r.cycle,
            r.blocks[1].slip_fraction
        );
        assert!(
            r.blocks[0].slip_fraction > 0.05,
            "cycle {}: block a slips ({})",
            r.cycle,
            r.blocks[0].slip_fraction
        );
        assert!(
            r.blocks[1].wear_per_cycle <= 1e-3 * r.blocks[0].wear_per_cycle,
            "cycle {}: {:?}",
            r.cycle,
            r.blocks
        );
        assert_eq!(m.blocks[1].wear_per_cycle, 0.0, "the map never wears a constrained block");
    }
}

#[test]
fn the_f32_rig_agrees_with_the_map_through_the_whole_bifurcation() {
    let s = common::scenario("tests/fixtures/fast_wear.ron");
    let models = [ModelId::Map, ModelId::RapierF32].map(janus::cli::models::model);
    let runs = janus::execute::run_models(
        &s.scenario,
        &models,
        &mut janus::observe::Unobserved,
        &janus::execute::StopFlag::new(),
    );
    let result = janus::compare::judge(&s, runs);
    let failed: Vec<_> = result.checks.iter().filter(|c| !c.pass).map(|c| &c.name).collect();
    assert!(failed.is_empty(), "{failed:?}");
    assert!(result.checks.iter().any(|c| c.name == "rapier-f32.trajectory_height_difference"));
    assert!(result.checks.iter().any(|c| c.name == "rapier-f32.self_check.scenario.load_split_n_a_at_1mm"));
}

#[test]
fn a_block_that_sticks_in_f32_does_not_creep_after_hundreds_of_strokes() {
    // Found with the f32 rig: without moving the rig back to x = 0 before each stroke, the slider
    // reached ~1e4 mm after 200 strokes, where f32 resolves ~1e-3 mm, and a sticking block
    // crept by rounding (table1 ended with FN_a/FT = 1e-3, not 0). Block a lifted clear, block
    // b under the whole load (mu FT = 950 N > kL L = 500 N) must stay stuck stroke after stroke.
    use janus::rapier_model::engine_f32::RapierRig;
    use janus::rig::contract::EngineRig;
    let p = janus::scenario::Scenario::table1().params();
    let array = janus::analytic::array::BlockArray::of_pair(&p);
    let mut rig =
        RapierRig::new(&array, &janus::rig::settings::RigSettings::default(), &Default::default()).unwrap();
    rig.set_worn_heights(&[p.height_scale_mm() + 2.0, 0.0]).unwrap();
    let limit_mm = janus::rig::self_check::CREEP_TOLERANCE * p.stroke_mm;
    for stroke in 1..=250 {
        let slip = rig.stroke(None).unwrap().slip_mm[1];
        assert!(slip.abs() <= limit_mm, "stroke {stroke}: block b crept {slip:e} mm");
    }
    assert!(rig.frame().slider_x_mm > 12_000.0, "the slider's travel is still reported in full");
}

/// A clean rig with each measured load scaled by a seeded factor 1 + 0.02 z on every stroke: the
/// scatter of an engine with soft contacts (MuJoCo, finding 4), in an engine without it. Table 1
/// over 5000 cycles, against the clean rig simulated stroke by stroke (5000 strokes, hence
/// ignored: `.ci/run` runs it). The budget is the largest the dH tolerance allows (half of it):
/// averaging a 2 % scatter down costs strokes as (scatter x wear over the run / budget)^2 (the
/// Monte Carlo rate, `rig::jump`), about 200 here.
#[test]
#[ignore]
fn cycle_jumping_finishes_through_a_seeded_per_stroke_load_scatter() {
    let mut s = common::scenario("scenarios/table1.ron");
    s.scenario.cycles = 5_000.into();
    s.scenario.simulation.jump_error_budget = Some(5e-3);
    let mut every_stroke = s.scenario.clone();
    every_stroke.simulation.jump_error_budget = Some(0.0);
    let scattered = janus::rig::faults::EngineFaults {
        load_scatter: 0.02,
        load_scatter_seed: 7,
        ..janus::rig::faults::EngineFaults::default()
    };
    let noisy_model = janus::cli::models::with_faults(ModelId::Rapier, scattered).unwrap();
    let (clean, reference, noisy) = std::thread::scope(|threads| {
        let reference = threads.spawn(|| run(ModelId::Rapier, &every_stroke));
        let noisy = threads.spawn(|| common::run_model(noisy_model.as_ref(), &s.scenario));
        (run(ModelId::Rapier, &s.scenario), reference.join().unwrap(), noisy.join().unwrap())
    });
    let (cs, ns) = (clean.outcome.statistics.unwrap(), noisy.outcome.statistics.unwrap());
    assert!(
        ns.strokes_simulated <= 10 * cs.strokes_simulated,
        "{} strokes with the scatter, {} without",
        ns.strokes_simulated,
        cs.strokes_simulated
    );
    // The scatter measured is the one injected (the largest block's wear scatters as its load),
    // and the clean rig's is roundoff.
    assert!(
        (0.015..0.025).contains(&ns.relative_wear_scatter),
        "scatter {}: {ns:?}",
        ns.relative_wear_scatter
    );
    assert!(cs.relative_wear_scatter < 1e-6, "clean scatter {}", cs.relative_wear_scatter);

    let reference = reference.trajectory.unwrap();
    let mut worst: f64 = 0.0;
    for n in noisy.trajectory.as_ref().unwrap().samples() {
        let r = reference.samples().iter().find(|r| r.cycle == n.cycle).unwrap();
        worst = worst.max((n.height_difference - r.height_difference).abs());
    }
    assert!(
        worst <= ns.estimated_jump_error,
        "largest dH difference {worst:.3e} from the clean trajectory exceeds the estimate {:.3e} \
         ({:.1e} systematic, {:.1e} statistical)",
        ns.estimated_jump_error,
        ns.systematic_jump_error,
        ns.statistical_jump_error
    );
    // The verdict against the map, with the scatter and without.
    let verdict = |rig: Box<dyn janus::execute::Model>| {
        let models = [janus::cli::models::model(ModelId::Map), rig];
        let runs = janus::execute::run_models(
            &s.scenario,
            &models,
            &mut janus::observe::Unobserved,
            &janus::execute::StopFlag::new(),
        );
        janus::compare::judge(&s, runs).verdict
    };
    assert_eq!(
        verdict(janus::cli::models::with_faults(ModelId::Rapier, scattered).unwrap()),
        verdict(janus::cli::models::model(ModelId::Rapier))
    );
}
