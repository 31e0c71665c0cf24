//! Issue 20: honest verdicts at the degenerate points. On the criterion the approach is algebraic
//! (eps0 / (1 + G eps0 n), docs/errata.md "On the criterion"), unbounded wear has no time constant,
//! a small change is settled only relative to itself, and the pair written as a list is the pair.

mod common;

use common::{janus, scenario, table1, text};
use janus::analytic::critical::algebraic_law;
use janus::analytic::dimensionless::DimensionlessMap;
use janus::analytic::terminal::terminal_state;
use janus::compare::{judge, Verdict};
use janus::execute::{run_models, StopFlag};
use janus::observe::Unobserved;
use janus::outcome::{Approach, ModelId, Regime};
use janus::scenario::{Cycles, LoadedScenario, Scenario, Settle};

fn judged(s: Scenario) -> janus::compare::ScenarioResult {
    let models: Vec<_> = [ModelId::Map, ModelId::ClosedForm].map(janus::cli::models::model).into();
    let loaded = LoadedScenario { origin: "test".into(), scenario: s };
    judge(&loaded, run_models(&loaded.scenario, &models, &mut Unobserved, &StopFlag::new()))
}

fn settling(mut s: Scenario, max: u64) -> Scenario {
    s.cycles = Cycles::Settle(Settle { max });
    s
}

#[test]
fn the_pairs_law_on_the_criterion_is_the_one_derived_by_hand() {
    // mu_b FT = kL L: f = FN_a/FT falls as 1/(1/f0 + c n), c = kN K dmu FT / (2 kL A) = 2.5e-5 per
    // cycle for dmu = 0.05; in dH = 1 - 2f, G = c / 2 with eps0 = 1.
    let p = table1(0.45, 0.50, 1).params();
    let law = algebraic_law(&DimensionlessMap::new(&p), &terminal_state(&p)).expect("on the criterion");
    assert!((law.rate_per_cycle / 1.25e-5 - 1.0).abs() < 1e-9, "{law:?}");
    assert_eq!(law.initial_distance, 1.0);
    // Off the criterion there is no law.
    let p = table1(0.45, 0.51, 1).params();
    assert_eq!(algebraic_law(&DimensionlessMap::new(&p), &terminal_state(&p)), None);
}

#[test]
fn on_the_criterion_the_map_settles_algebraically_and_agrees_with_the_law() {
    let result = judged(settling(table1(0.45, 0.50, 1), 1_000_000_000));
    assert_eq!(result.verdict, Verdict::Agree, "{:#?}", result.checks);
    let map = &result.runs[0].outcome;
    assert_eq!((map.regime, map.approach), (Regime::ZeroWear, Some(Approach::Algebraic)));
    // Settled when 2f = 1e-4 is left: f = 5e-5, 1/f = 2 + 2.5e-5 n, n = 8.0e8.
    let cycles = map.cycles.unwrap() as f64;
    assert!((cycles / 8.0e8 - 1.0).abs() < 0.05, "{cycles}");
    let closed = &result.runs[1].outcome;
    assert_eq!(closed.approach, Some(Approach::Algebraic));
    // The law's time constant, (e - 1)/(G eps0), checked against the map's by the comparator.
    assert!(result.checks.iter().any(|c| c.name == "closed-form.time_constant_cycles" && c.pass));
}

#[test]
fn the_criterion_grid_has_no_disagreement_and_its_unsettled_member_names_its_cycles() {
    let out = janus(&[
        "sweep",
        "tests/fixtures/criterion_grid.ron",
        "--settle",
        "1000000000",
        "--models",
        "map,closed-form",
    ]);
    let stdout = text(&out.stdout);
    assert!(stdout.contains("agree 41, unsettled 1"), "{stdout}\n{}", text(&out.stderr));
    // The unsettled member (dmu = 0.01) needs 1/f = 2e4 at c = 5e-6: 4.0e9 cycles.
    let s = settling(table1(0.49, 0.50, 1), 1_000_000_000);
    let result = judged(s);
    assert_eq!(result.verdict, Verdict::Unsettled);
    let needed = result.unsettled.unwrap().cycles_needed.unwrap() as f64;
    assert!((needed / 4.0e9 - 1.0).abs() < 0.05, "{needed}");
    // Its checks say the reference is unfinished, not FAIL.
    assert!(result.checks.iter().filter(|c| !c.pass).all(|c| c.reference_unsettled));
}

#[test]
fn the_regime_maps_members_on_the_criterion_are_unsettled_with_the_laws_cycles() {
    // The law: 1/f = 2 + c n with c = 2.5e-5 dmu / 0.05; settled when 2f = 1e-4, the final-value
    // target (the time constant's, 5e-4 / e of the change so far, is looser: the change is above
    // 0.8 for each).
    for dmu in [0.01, 0.05, 0.10] {
        let result = judged(table1(0.5 - dmu, 0.50, 2_000_000));
        assert_eq!(result.verdict, Verdict::Unsettled, "dmu {dmu}");
        let c = 2.5e-5 * dmu / 0.05;
        let law_cycles = (2.0 / 1e-4 - 2.0) / c;
        let needed = result.unsettled.unwrap().cycles_needed.unwrap() as f64;
        assert!((needed / law_cycles - 1.0).abs() < 0.02, "dmu {dmu}: {needed} against {law_cycles}");
    }
}

#[test]
fn a_geometric_approach_is_settled_once_what_is_still_to_come_cannot_decide_a_check() {
    // steady_wear.ron: tau = 6938 cycles. Settled when the remainder R moves the time constant by
    // at most 5e-4 (a tenth of the tightest tolerance, 5e-3): (e - 1) R / C <= 5e-4, R / C =
    // exp(-n / tau), so n >= 8.1 tau = 56400. The rule before (R <= 1e-4 C) needed 9.2 tau,
    // 64915 cycles, and called a run of 9 tau unsettled.
    let run = |cycles| {
        let mut s = scenario("scenarios/steady_wear.ron").scenario;
        s.cycles = Cycles::Fixed(cycles);
        judged(s)
    };
    let nine = run(62_442);
    assert_eq!(nine.verdict, Verdict::Agree, "{:#?}", nine.checks);
    let map = &nine.runs[0].outcome;
    assert_eq!(map.regime, Regime::SteadyWear);
    // Its time constant is within the 5e-4 the rule allows of a run 29 tau long, where nothing
    // is left to come.
    let long = run(200_000).runs[0].outcome.time_constant_cycles.unwrap();
    let tau = map.time_constant_cycles.unwrap();
    assert!((tau / long - 1.0).abs() <= 5e-4, "{tau} against {long}");
    // At 7.9 tau it is not settled yet, and says it needs about 8.3 tau.
    let early = run(55_000);
    assert_eq!(early.verdict, Verdict::Unsettled);
    let needed = early.unsettled.unwrap().cycles_needed.unwrap() as f64;
    assert!((needed / (8.1 * long) - 1.0).abs() < 0.05, "{needed}");
}

#[test]
fn on_the_criterion_a_run_of_billions_of_cycles_resolves_its_own_approach() {
    // b.friction 0.50, dmu 0.01 with Settle(max: 1e10): 1/f = 2 + 5e-6 n, settled when 2f = 1e-4,
    // n = 4.0e9. Before issue 28 the map read its split off heights of H ~ 94, whose rounding
    // (1e-14) exceeds the wear imbalance there (6e-15): it ran to 8.3e9 cycles and called the end
    // steady wear, a DISAGREE with the closed forms' zero wear.
    let result = judged(settling(table1(0.49, 0.50, 1), 10_000_000_000));
    assert_eq!(result.verdict, Verdict::Agree, "{:#?}", result.checks);
    let map = &result.runs[0].outcome;
    assert_eq!((map.regime, map.approach), (Regime::ZeroWear, Some(Approach::Algebraic)));
    let cycles = map.cycles.unwrap() as f64;
    assert!((cycles / 4.0e9 - 1.0).abs() < 0.05, "{cycles}");
}

#[test]
fn n_identical_blocks_on_the_criterion_approach_their_split_algebraically() {
    // Three blocks at mu FT / N = kL L / 2 (every growth rate zero), one 1 mm lower: the map
    // recognises the algebraic approach and agrees with the closed forms, which say so too.
    let mut s = table1(0.75, 0.75, 1);
    s.blocks.push(s.blocks[0].clone());
    for (block, offset) in s.blocks.iter_mut().zip([-1.0, 0.5, 0.5]) {
        block.height_offset_mm = offset;
    }
    s.exact = false;
    let result = judged(settling(s, 1_000_000_000));
    assert_eq!(result.verdict, Verdict::Agree, "{:#?}", result.checks);
    assert!(result.runs.iter().all(|r| r.outcome.approach == Some(Approach::Algebraic)));
}

#[test]
fn a_tiny_load_is_unsettled_early_and_its_time_constant_is_about_2000_cycles_or_none() {
    // FT = 1e-6 N: dH moves by 2.5e-11 with growth rate -5e-4 per cycle (tau 2000 cycles).
    let tiny = |cycles| {
        let mut s = table1(0.90, 0.95, cycles);
        s.rig.total_load_n = 1e-6;
        s
    };
    assert_eq!(judged(tiny(1000)).verdict, Verdict::Unsettled);
    for cycles in [8000, 10_000, 12_000, 20_000, 100_000] {
        let result = judged(tiny(cycles));
        let map = &result.runs[0].outcome;
        assert_eq!((result.verdict, map.regime), (Verdict::Agree, Regime::SteadyWear), "{cycles}");
        match map.time_constant_cycles {
            Some(tau) => assert!((tau / 2000.0 - 1.0).abs() < 0.05, "{cycles}: {tau}"),
            None => {
                assert!(result.notes.iter().any(|n| n.contains("below what the map resolves")), "{cycles}")
            }
        }
    }
}

#[test]
fn a_free_hinged_pair_has_no_time_constant_and_a_checked_spread_growth() {
    let result = judged(scenario("scenarios/tilting_pair.ron").scenario);
    for run in &result.runs {
        assert_eq!(run.outcome.regime, Regime::UnboundedWear);
        assert_eq!(run.outcome.time_constant_cycles, None, "{}", run.model);
    }
    let growth = result.checks.iter().find(|c| c.name == "closed-form.spread_growth_per_cycle").unwrap();
    assert!(growth.pass, "{growth:?}");
    // A wrong growth rate fails it: the map's own growth against half of it.
    let map = result.runs[0].outcome.spread_growth_per_cycle.unwrap();
    assert!(!janus::outcome::ToleranceSpec::Relative(5e-3).holds(map, 0.5 * map));
}

#[test]
fn the_pair_written_as_a_list_gives_the_pairs_report() {
    let listed = scenario("tests/fixtures/table1_listed.ron").scenario;
    assert!(listed.is_paper_pair());
    assert_eq!(listed, Scenario { name: listed.name.clone(), ..scenario("scenarios/table1.ron").scenario });
    let report = |file: &str| {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.json");
        let out =
            janus(&["validate", file, "--models", "map,closed-form", "--report", path.to_str().unwrap()]);
        assert!(out.status.success(), "{}", text(&out.stdout));
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        json["scenarios"][0]["models"].clone()
    };
    let (pair, list) = (report("scenarios/table1.ron"), report("tests/fixtures/table1_listed.ron"));
    assert_eq!(pair, list);
    for model in ["map", "closed-form"] {
        for key in [
            "blocks",
            "carrying_blocks",
            "wearing_blocks",
            "final_load_fraction_a",
            "final_height_difference",
        ] {
            assert!(!pair[model][key].is_null(), "{model}.{key}");
        }
    }
}
