//! The table and the JSON report for a result built by hand. The expected texts are written out
//! by hand from the documented formats (README "Reading the output"), not captured from a run:
//! a change to either format must change this file on purpose.

use janus::compare::{ScenarioResult, Verdict};
use janus::outcome::{Check, CheckValue, ModelId, Outcome, Regime, Stability, ToleranceSpec};
use janus::report::{json::Json, table::Table, Export};
use janus::scenario::{LoadedScenario, Scenario};
use janus::trajectory::ModelRun;

const SCENARIO: &str = r#"Scenario(
    name: "golden",
    description: "Golden test",
    rig: Rig(total_load: 1000.0, normal_stiffness: 100.0, lateral_stiffness: 10.0, stroke: 50.0,
             contact_area: 100.0, wear_rate: 1.0e-5),
    a: Block(friction: 0.30),
    b: Block(friction: 0.40),
    cycles: 200000,
)"#;

fn result() -> ScenarioResult {
    let steady = |time_constant_cycles, cycles| Outcome {
        final_height_difference: Some(0.171573),
        final_load_fraction_a: Some(0.414214),
        time_constant_cycles,
        cycles,
        stability: Some(Stability::Stable),
        growth_rate_per_cycle: Some(-1.5e-4),
        ..Outcome::new(Regime::SteadyWear)
    };
    let run = |model, outcome| ModelRun {
        model,
        outcome,
        trajectory: None,
        self_checks: vec![],
        wall_time_s: None,
    };
    ScenarioResult {
        scenario: LoadedScenario {
            origin: "golden.ron".into(),
            scenario: Scenario::from_ron(SCENARIO, "golden.ron").unwrap(),
        },
        runs: vec![
            run(ModelId::Map, steady(Some(1234.0), Some(200000))),
            run(ModelId::ClosedForm, steady(None, None)),
        ],
        checks: vec![
            Check {
                name: "closed-form.regime".into(),
                pass: true,
                expected: CheckValue::Regime(Regime::SteadyWear),
                actual: CheckValue::Regime(Regime::SteadyWear),
                tolerance: ToleranceSpec::Equal,
                at_cycle: None,
                loosened: false,
                reason: None,
                recorded: false,
                unresolved: None,
                reference_unsettled: false,
            },
            Check::number(
                "closed-form.final_load_fraction_a".into(),
                0.414214,
                0.414214,
                ToleranceSpec::Absolute(1e-3),
            ),
        ],
        failure: None,
        verdict: Verdict::Agree,
        unsettled: None,
        notes: vec!["a note".into()],
    }
}

fn exported(format: &dyn Export) -> String {
    let mut out = Vec::new();
    format.export(&[result()], &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn the_table_has_the_documented_layout() {
    let expected = "\
golden (golden.ron)
  Golden test
  model        regime           final dH  final FN_a/FT    time constant    runaway       cycles
  map          steady_wear      0.171573       0.414214           1234.0          -       200000
               steady state stable: a small dH perturbation changes by -1.50e-4 per cycle
  closed-form  steady_wear      0.171573       0.414214                -          -       n->inf
               steady state stable: a small dH perturbation changes by -1.50e-4 per cycle
  note: a note
  check                                          expected         actual    tolerance  result
  closed-form.regime                          steady_wear    steady_wear        equal  pass
  closed-form.final_load_fraction_a              0.414214       0.414214        ±1e-3  pass
  verdict: agree (2 of 2 checks pass)

";
    assert_eq!(exported(&Table), expected);
}

#[test]
fn the_json_report_has_the_documented_layout() {
    let expected = r#"{
  "scenarios": [
    {
      "name": "golden",
      "file": "golden.ron",
      "verdict": "agree",
      "models": {
        "closed-form": {
          "regime": "steady_wear",
          "final_height_difference": 0.171573,
          "final_load_fraction_a": 0.414214,
          "time_constant_cycles": null,
          "runaway_cycles": null,
          "cycles": null,
          "stability": "stable",
          "growth_rate_per_cycle": -0.00015
        },
        "map": {
          "regime": "steady_wear",
          "final_height_difference": 0.171573,
          "final_load_fraction_a": 0.414214,
          "time_constant_cycles": 1234.0,
          "runaway_cycles": null,
          "cycles": 200000,
          "stability": "stable",
          "growth_rate_per_cycle": -0.00015
        }
      },
      "checks": [
        {
          "name": "closed-form.regime",
          "pass": true,
          "expected": "steady_wear",
          "actual": "steady_wear",
          "tolerance": "equal"
        },
        {
          "name": "closed-form.final_load_fraction_a",
          "pass": true,
          "expected": 0.414214,
          "actual": 0.414214,
          "tolerance": {
            "absolute": 0.001
          }
        }
      ],
      "notes": [
        "a note"
      ]
    }
  ]
}
"#;
    assert_eq!(exported(&Json), expected);
}
