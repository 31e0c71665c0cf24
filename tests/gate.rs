//! The comparator must be able to fail: a closed form that is wrong on purpose (the paper's
//! printed Eq. 18, with its sign slip) disagrees with the map.

use janus::compare::{compare, Verdict};
use janus::models::{Model, ModelFailure, ModelId, ModelRun, Outcome, Regime};
use janus::observe::{Observe, Unobserved};
use janus::scenario::{load, Scenario};
use std::path::Path;

/// The steady split as the paper prints it (Eq. 18): (2 mu_b - dmu) f^2 + (1 - 2 mu_b) f + (mu_b - 1/2) = 0.
struct PrintedEq18;

impl Model for PrintedEq18 {
    fn id(&self) -> ModelId {
        ModelId::ClosedForm
    }
    fn run(&self, s: &Scenario, _: &mut dyn Observe) -> Result<ModelRun, ModelFailure> {
        let (mu_b, dmu) = (s.b.friction, s.b.friction - s.a.friction);
        let (a, b, c) = (2.0 * mu_b - dmu, 1.0 - 2.0 * mu_b, mu_b - 0.5);
        let f = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        let f = if (0.0..=0.5).contains(&f) { f } else { (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a) };
        let outcome = Outcome {
            regime: Regime::SteadyWear,
            final_height_difference: Some(1.0 - 2.0 * f),
            final_load_fraction_a: Some(f),
            time_constant_cycles: None,
            cycles: None,
            more_cycles_needed: None,
            statistics: None,
        };
        Ok(ModelRun { model: ModelId::ClosedForm, outcome, trajectory: None, self_checks: Vec::new() })
    }
}

#[test]
fn the_printed_eq18_fails_the_comparison_and_the_rederived_one_passes() {
    let scenario =
        load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/steady_wear.ron"))).unwrap();
    let wrong: Vec<Box<dyn Model>> = vec![ModelId::Map.model(), Box::new(PrintedEq18)];
    let result = compare(&scenario, &wrong, &mut Unobserved);
    assert_eq!(result.verdict, Verdict::Disagree);
    let failed: Vec<&str> = result.checks.iter().filter(|c| !c.pass).map(|c| c.name.as_str()).collect();
    assert!(failed.contains(&"closed_form.final_load_fraction_a"), "{failed:?}");

    let right: Vec<Box<dyn Model>> = vec![ModelId::Map.model(), ModelId::ClosedForm.model()];
    assert_eq!(compare(&scenario, &right, &mut Unobserved).verdict, Verdict::Agree);
}
