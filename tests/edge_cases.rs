//! Edge cases reported as they are: an unstable fixed point is called unstable, a change below
//! the model's resolution has no time constant, and a comparison outside the closed forms'
//! small-wear assumption says so.

mod common;

use common::{run, table1};
use janus::cli::models::model;
use janus::compare::judge;
use janus::execute::{run_models, StopFlag};
use janus::observe::Unobserved;
use janus::outcome::{ModelId, Regime, Stability};
use janus::scenario::LoadedScenario;

#[test]
fn identical_blocks_above_the_criterion_sit_on_an_unstable_fixed_point() {
    // mu = 0.95 both: r = mu FT/(kL L) = 1.9. At f = 1/2 the wear imbalance psi has
    // d psi/d y = Xs (r - 1) (from dH_a = Xs f (1 - r f), dH_b likewise, f = (1 - y)/2),
    // so a perturbation grows by 0.9 Xs = 4.5e-4 per cycle.
    let s = table1(0.95, 0.95, 10_000);
    for model in [ModelId::Map, ModelId::ClosedForm] {
        let o = run(model, &s).outcome;
        assert_eq!(o.regime, Regime::SteadyWear, "{model}");
        assert_eq!(o.stability, Some(Stability::Unstable), "{model}");
        let growth = o.growth_rate_per_cycle.unwrap();
        assert!((growth / 4.5e-4 - 1.0).abs() < 1e-9, "{model}: {growth}");
    }
}

#[test]
fn steady_wear_below_the_criterion_is_stable() {
    let s = common::scenario("scenarios/steady_wear.ron").scenario;
    for model in [ModelId::Map, ModelId::ClosedForm] {
        let o = run(model, &s).outcome;
        assert_eq!((o.regime, o.stability), (Regime::SteadyWear, Some(Stability::Stable)), "{model}");
        assert!(o.growth_rate_per_cycle.unwrap() < 0.0);
    }
}

#[test]
fn a_tiny_load_gives_no_time_constant_for_a_change_below_resolution() {
    // FT = 1e-6 N: r ~ 2e-9, so both blocks slip fully and wear alike; dH moves by ~1e-13,
    // far below the map's resolution over the run (1e-10 x 2.5e-4 x 1e5 = 2.5e-9).
    let mut s = table1(0.90, 0.95, 100_000);
    s.rig.total_load_n = 1e-6;
    let o = run(ModelId::Map, &s).outcome;
    assert_eq!(o.regime, Regime::SteadyWear);
    assert_eq!(o.time_constant_cycles, None);
}

#[test]
fn a_large_wear_per_cycle_is_named_in_the_report() {
    let mut s = table1(0.90, 0.95, 1000);
    s.rig.wear_rate_mm3_per_n_mm = 1.0; // Xs = 50
    let loaded = LoadedScenario { origin: "large_xs".into(), scenario: s };
    let models = vec![model(ModelId::Map), model(ModelId::ClosedForm)];
    let result = judge(&loaded, run_models(&loaded.scenario, &models, &mut Unobserved, &StopFlag::new()));
    assert!(
        result.notes.iter().any(|n| n.contains("Xs = 5.000e1") && n.contains("not small")),
        "{:?}",
        result.notes
    );
    // And the Table 1 rig (Xs = 5e-4) carries no such note.
    let table1 = LoadedScenario { origin: "t".into(), scenario: table1(0.90, 0.95, 100_000) };
    let result = judge(&table1, run_models(&table1.scenario, &models, &mut Unobserved, &StopFlag::new()));
    assert!(result.notes.is_empty(), "{:?}", result.notes);
}

#[test]
fn a_vanishing_wear_rate_still_gives_the_terminal_state() {
    // Found by tests/fuzz.rs: with K = 1.3e-308 the wear weights were subnormal, the quadratic
    // of the steady split lost its roots and the closed form panicked. Only K_a/K_b matters.
    let mut s = table1(0.85, 0.95, 1000);
    s.rig.lateral_stiffness_n_per_mm = 20.0; // soft_lateral: mu_b FT < kL L, steady wear
    let reference = run(ModelId::ClosedForm, &s).outcome;
    s.rig.wear_rate_mm3_per_n_mm = 1.315838589851171e-308;
    let tiny = run(ModelId::ClosedForm, &s).outcome;
    assert_eq!(tiny.regime, Regime::SteadyWear);
    assert_eq!(tiny.final_load_fraction_a, reference.final_load_fraction_a);
}

#[test]
fn a_vanishing_wear_potential_is_refused_naming_xs() {
    // Found by tests/fuzz.rs: contact_area 1e308 makes Xs = 5e-310 (subnormal); Eq. 24 then gave
    // an infinite time constant and the map met a NaN. Xs below 1e-100 (but not 0) is refused.
    let text = std::fs::read_to_string("scenarios/constrained.ron").unwrap();
    let tiny = text.replace("contact_area: 100.0,", "contact_area: 1e308,");
    let error = janus::scenario::Scenario::from_ron(&tiny, "tiny_xs").unwrap_err().to_string();
    assert!(error.contains("Xs of block a") && error.contains("1e-100"), "{error}");
    let no_wear = text.replace("wear_rate: 1.0e-5,", "wear_rate: 0.0,");
    let s = janus::scenario::Scenario::from_ron(&no_wear, "no_wear").expect("Xs = 0 is allowed");
    for model in [ModelId::Map, ModelId::ClosedForm] {
        let o = run(model, &s).outcome;
        let values = [
            o.final_height_difference,
            o.final_load_fraction_a,
            o.time_constant_cycles,
            o.growth_rate_per_cycle,
        ];
        assert!(values.into_iter().flatten().all(f64::is_finite), "{model}: {o:?}");
    }
}
