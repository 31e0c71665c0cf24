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
        let (mu_b, dmu) = (s.b.friction, s.b.friction - s.a.friction);
        let (a, b, c) = (2.0 * mu_b - dmu, 1.0 - 2.0 * mu_b, mu_b - 0.5);
        let f = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        let f = if (0.0..=0.5).contains(&f) { f } else { (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a) };
        Ok(Start::Closed(Outcome {
            final_height_difference: Some(1.0 - 2.0 * f),
            final_load_fraction_a: Some(f),
            ..Outcome::new(Regime::SteadyWear)
        }))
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
        wrong.a.wear_rate_mm3_per_n_mm = Some(1.02 * s.rig.wear_rate_mm3_per_n_mm);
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
