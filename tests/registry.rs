//! One definition per model: every rule on tolerance overrides runs on every model's block, so a
//! model added to `ModelId::ALL` cannot skip one (a negative `rapier_f32.time_constant` was once
//! accepted while the same value under `rapier` was refused).

use janus::compare::tolerance;
use janus::outcome::ModelId;
use janus::scenario::{Scenario, ToleranceOverrides};

const TABLE1: &str = include_str!("../scenarios/table1.ron");

/// Table 1 with `tolerances: Tolerances(<block>: (<field>: <value>))`.
fn with_override(block: &str, field: &str, value: &str) -> String {
    let tolerances = format!("cycles: 100000,\n    tolerances: Tolerances({block}: ({field}: {value})),");
    let text = TABLE1.replace("cycles: 100000,", &tolerances);
    assert_ne!(text, TABLE1, "table1.ron sets cycles: 100000");
    text
}

fn fields() -> Vec<&'static str> {
    ToleranceOverrides::default().values().map(|(name, _)| name).to_vec()
}

#[test]
fn every_model_but_the_reference_has_a_tolerance_block_that_round_trips_by_its_registered_name() {
    let blocks: Vec<_> = ModelId::with_tolerance_blocks().collect();
    assert_eq!(blocks.len(), ModelId::ALL.len() - 1, "every model but the map");
    for (model, block) in blocks {
        let s = Scenario::from_ron(&with_override(block, "time_constant", "0.001"), "t.ron").unwrap();
        let read = s.tolerances.block(model).expect("the block of a registered model");
        assert_eq!(read.time_constant, Some(0.001), "{model}: {block} is not its block");
        assert!(tolerance::default_for(model).is_some(), "{model} has default tolerances");
    }
    assert!(ModelId::Map.info().tolerance_block.is_none() && tolerance::default_for(ModelId::Map).is_none());
}

#[test]
fn a_negative_or_zero_tolerance_is_refused_in_every_models_block_and_every_field() {
    for (_, block) in ModelId::with_tolerance_blocks() {
        for field in fields() {
            for bad in ["-0.5", "0.0"] {
                let err = Scenario::from_ron(&with_override(block, field, bad), "t.ron")
                    .expect_err(&format!("tolerances.{block}.{field}: {bad} must be refused"))
                    .to_string();
                assert!(err.contains(&format!("tolerances.{block}.{field}")), "{err}");
            }
        }
    }
}

#[test]
fn loosening_without_a_reason_is_refused_in_every_models_block_and_every_field() {
    for (model, block) in ModelId::with_tolerance_blocks() {
        let defaults = tolerance::default_for(model).unwrap();
        for (field, default) in defaults.values() {
            let looser = format!("{:e}", default * 2.0);
            let s = Scenario::from_ron(&with_override(block, field, &looser), "t.ron").unwrap();
            let err =
                tolerance::admit(s, "t.ron").expect_err(&format!("{block}.{field} loosened")).to_string();
            assert!(err.contains(&format!("tolerances.{block}.{field}")) && err.contains("reason"), "{err}");
            let tighter = format!("{:e}", default / 2.0);
            let s = Scenario::from_ron(&with_override(block, field, &tighter), "t.ron").unwrap();
            assert!(tolerance::admit(s, "t.ron").is_ok(), "{block}.{field}: tightening is free");
        }
    }
}
