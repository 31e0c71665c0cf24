//! The comparator must be able to fail: a closed form that is wrong on purpose (the paper's
//! printed Eq. 18, with its sign slip) disagrees with the map.

mod common;

use janus::cli::models::model;
use janus::compare::{judge, Verdict};
use janus::execute::{run_models, Model, Start, StopFlag};
use janus::observe::Unobserved;
use janus::outcome::{ModelFailure, ModelId, Outcome, Regime};
use janus::scenario::{LoadedScenario, Scenario};

/// The steady split as the paper prints it (Eq. 18): (2 mu_b - dmu) f^2 + (1 - 2 mu_b) f + (mu_b - 1/2) = 0.
struct PrintedEq18;

impl Model for PrintedEq18 {
    fn id(&self) -> ModelId {
        ModelId::ClosedForm
    }
    fn start(&self, s: &Scenario) -> Result<Start, ModelFailure> {
        let (mu_b, dmu) = (s.blocks[1].friction, s.blocks[1].friction - s.blocks[0].friction);
        let (a, b, c) = (2.0 * mu_b - dmu, 1.0 - 2.0 * mu_b, mu_b - 0.5);
        let f = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        let f = if (0.0..=0.5).contains(&f) { f } else { (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a) };
        Ok(Start::Closed(Box::new(Outcome {
            final_height_difference: Some(1.0 - 2.0 * f),
            final_load_fraction_a: Some(f),
            ..Outcome::new(Regime::SteadyWear)
        })))
    }
}

#[test]
fn the_printed_eq18_fails_the_comparison_and_the_rederived_one_passes() {
    let scenario = common::scenario("scenarios/steady_wear.ron");
    let compare = |models: Vec<Box<dyn Model>>, scenario: &LoadedScenario| {
        judge(scenario, run_models(&scenario.scenario, &models, &mut Unobserved, &StopFlag::new()))
    };
    let result = compare(vec![model(ModelId::Map), Box::new(PrintedEq18)], &scenario);
    assert_eq!(result.verdict, Verdict::Disagree);
    let failed: Vec<&str> = result.checks.iter().filter(|c| !c.pass).map(|c| c.name.as_str()).collect();
    assert!(failed.contains(&"closed-form.final_load_fraction_a"), "{failed:?}");

    let right = compare(vec![model(ModelId::Map), model(ModelId::ClosedForm)], &scenario);
    assert_eq!(right.verdict, Verdict::Agree);
}

/// An "engine" that is the map with block a's wear rate 2 % high: a wrong engine in the way a
/// faulty wear hook or friction would be. It reports itself as the rapier model, so the rapier
/// tolerances apply.
struct WearsTwoPercentMore;

impl Model for WearsTwoPercentMore {
    fn id(&self) -> ModelId {
        ModelId::Rapier
    }
    fn start(&self, s: &Scenario) -> Result<Start, ModelFailure> {
        let mut wrong = s.clone();
        wrong.blocks[0].wear_rate_mm3_per_n_mm = Some(1.02 * s.rig.wear_rate_mm3_per_n_mm);
        model(ModelId::Map).start(&wrong)
    }
}

#[test]
fn a_two_percent_wear_error_fails_the_trajectory_and_first_stroke_checks() {
    // Table 1 is zero wear: the end state is fixed by geometry, so the end-state checks cannot
    // see a wear error; the checks along the way must.
    let scenario = common::scenario("scenarios/table1.ron");
    let models: Vec<Box<dyn Model>> = vec![model(ModelId::Map), Box::new(WearsTwoPercentMore)];
    let result = judge(&scenario, run_models(&scenario.scenario, &models, &mut Unobserved, &StopFlag::new()));
    assert_eq!(result.verdict, Verdict::Disagree);
    let failed: Vec<&str> = result.checks.iter().filter(|c| !c.pass).map(|c| c.name.as_str()).collect();
    assert!(failed.contains(&"rapier.first_stroke_wear_a"), "{failed:?}");
    assert!(failed.contains(&"rapier.trajectory_height_difference"), "{failed:?}");
    for end_state in ["rapier.regime", "rapier.final_load_fraction_a", "rapier.final_height_difference"] {
        assert!(!failed.contains(&end_state), "{end_state} cannot see it: {failed:?}");
    }
    let worst = result.checks.iter().find(|c| c.name == "rapier.trajectory_height_difference").unwrap();
    assert!(worst.at_cycle.is_some_and(|n| n > 0 && n < 100_000), "{worst:?}");
}

/// The held-out near-critical steady case of issue 15: mu 0.44/0.45 on the Table 1 rig, 3e5 cycles,
/// where dH moves by only 0.045.
fn near_critical() -> LoadedScenario {
    let mut s = common::table1(0.44, 0.45, 300_000);
    s.name = "near_critical".into();
    LoadedScenario { origin: "near_critical".into(), scenario: s }
}

/// The map's run on `scenario`, presented as the `rapier` model's, changed by `alter`.
fn map_as_rig(
    scenario: &LoadedScenario,
    alter: impl Fn(&mut janus::trajectory::ModelRun),
) -> janus::compare::ScenarioResult {
    let map = common::run(ModelId::Map, &scenario.scenario);
    let mut rig = map.clone();
    rig.model = ModelId::Rapier;
    alter(&mut rig);
    judge(
        scenario,
        janus::execute::Runs {
            runs: vec![map, rig],
            failure: None,
            stopped: false,
            not_applicable: Vec::new(),
        },
    )
}

#[test]
fn a_model_without_a_time_constant_where_the_map_has_one_fails_unless_it_states_a_limit() {
    let scenario = near_critical();
    let result = map_as_rig(&scenario, |rig| rig.outcome.time_constant_cycles = None);
    let check = result.checks.iter().find(|c| c.name == "rapier.time_constant_cycles");
    let check = check.expect("the check is in the report although the model has no value");
    assert!(!check.pass, "{check:?}");
    assert!(check.unresolved.as_ref().is_some_and(|u| !u.stated_limit), "{check:?}");
    assert_eq!(result.verdict, Verdict::Disagree);

    // The same silence with a measured limit that explains it: dH's change within ten times the
    // run's stated error bound.
    let result = map_as_rig(&scenario, |rig| {
        rig.outcome.time_constant_cycles = None;
        rig.trajectory.as_mut().unwrap().height_difference_resolution = 0.01;
    });
    let check = result.checks.iter().find(|c| c.name == "rapier.time_constant_cycles").unwrap();
    assert!(check.pass && check.unresolved.as_ref().is_some_and(|u| u.stated_limit), "{check:?}");
}

#[test]
fn a_ten_percent_dh_error_on_a_small_signal_fails_though_within_the_absolute_tolerance() {
    // dH moves by 0.045: 10 % of it is 4.5e-3, inside the rig's 1e-2 absolute tolerance.
    let scenario = near_critical();
    let scale = |rig: &mut janus::trajectory::ModelRun, by: f64| {
        rig.outcome.final_height_difference = rig.outcome.final_height_difference.map(|y| by * y);
        let mut scaled = janus::trajectory::Trajectory::new(1e-10);
        for s in rig.trajectory.as_ref().unwrap().samples() {
            scaled.insert(janus::trajectory::Sample {
                height_difference: by * s.height_difference,
                ..s.clone()
            });
        }
        rig.trajectory = Some(scaled);
    };
    let result = map_as_rig(&scenario, |rig| scale(rig, 1.1));
    let failed: Vec<&str> = result.checks.iter().filter(|c| !c.pass).map(|c| c.name.as_str()).collect();
    assert!(failed.contains(&"rapier.final_height_difference"), "{failed:?}");
    assert!(failed.contains(&"rapier.trajectory_height_difference"), "{failed:?}");
    // 1 % off passes: the signal tolerance is 5 % of it.
    let result = map_as_rig(&scenario, |rig| scale(rig, 1.01));
    let failed: Vec<&str> = result.checks.iter().filter(|c| !c.pass).map(|c| c.name.as_str()).collect();
    assert!(!failed.iter().any(|c| c.contains("height_difference")), "{failed:?}");
}

#[test]
fn the_rig_reports_a_time_constant_on_the_near_critical_case() {
    // Its stated rate resolution (2e-3) once hid it: the check vanished and the run "agreed".
    let scenario = near_critical();
    let models: Vec<Box<dyn Model>> = vec![model(ModelId::Map), model(ModelId::Rapier)];
    let result = judge(&scenario, run_models(&scenario.scenario, &models, &mut Unobserved, &StopFlag::new()));
    let check = result.checks.iter().find(|c| c.name == "rapier.time_constant_cycles").expect("checked");
    assert!(check.pass && check.unresolved.is_none(), "{check:?}");
    assert_eq!(result.verdict, Verdict::Agree);
}
