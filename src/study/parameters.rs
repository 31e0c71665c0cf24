//! Parameter paths of a sweep: every number of a scenario by its field path as written in a
//! scenario file (`rig.total_load`, `a.friction`, `rapier.timestep`, `cycles`, ...), plus
//! `friction_difference`, which sets `a.friction = b.friction - value` after the other paths.
//!
//! Paths are resolved through the scenario's serde form, so every numeric field is reachable
//! and a new one needs no code here.

use crate::scenario::Scenario;
use serde_json::Value;

/// The one path that is not a field: dmu = mu_b - mu_a (paper notation).
pub const FRICTION_DIFFERENCE: &str = "friction_difference";

/// Every settable path of `scenario`, in file order.
pub fn paths(scenario: &Scenario) -> Vec<String> {
    fn walk(prefix: &str, value: &Value, out: &mut Vec<String>) {
        if let Value::Object(fields) = value {
            for (key, v) in fields {
                let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
                match v {
                    Value::Number(_) | Value::Null => out.push(path),
                    Value::Object(_) => walk(&path, v, out),
                    _ => {}
                }
            }
        }
    }
    let mut out = Vec::new();
    walk("", &serde_json::to_value(scenario).expect("a scenario serialises"), &mut out);
    out.push(FRICTION_DIFFERENCE.into());
    out
}

/// Why a path cannot be set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    #[error("{0:?} is not a parameter path; the numbers of a scenario are: {1}")]
    Unknown(String, String),
    #[error("{path} takes a whole number >= 0, got {value}")]
    NotWhole { path: String, value: f64 },
}

/// The scenario with every (path, value) applied, `friction_difference` last.
pub fn apply(base: &Scenario, assignments: &[(String, f64)]) -> Result<Scenario, PathError> {
    let mut tree = serde_json::to_value(base).expect("a scenario serialises");
    let mut difference = None;
    for (path, value) in assignments {
        if path == FRICTION_DIFFERENCE {
            difference = Some(*value);
            continue;
        }
        set(&mut tree, path, *value)
            .ok_or_else(|| PathError::Unknown(path.clone(), paths(base).join(", ")))??;
    }
    let mut scenario: Scenario =
        serde_json::from_value(tree).expect("numbers set on numeric fields deserialise");
    if let Some(dmu) = difference {
        scenario.blocks[0].friction = scenario.blocks[1].friction - dmu;
    }
    Ok(scenario)
}

/// Sets the numeric leaf at `path`; `None` if there is none, `Some(Err)` for a fraction given
/// to an integer field.
fn set(tree: &mut Value, path: &str, value: f64) -> Option<Result<(), PathError>> {
    let mut node = tree;
    for key in path.split('.') {
        node = node.as_object_mut()?.get_mut(key)?;
    }
    let integer = node.as_u64().is_some() || is_integer_field(path);
    let new = if integer {
        if value < 0.0 || value.fract() != 0.0 || value > u64::MAX as f64 {
            return Some(Err(PathError::NotWhole { path: path.into(), value }));
        }
        Value::from(value as u64)
    } else {
        match node {
            Value::Number(_) | Value::Null => Value::from(value),
            _ => return None,
        }
    };
    if !matches!(node, Value::Number(_) | Value::Null) {
        return None;
    }
    *node = new;
    Some(Ok(()))
}

/// Integer fields that are unset (null) in a base scenario still take whole numbers only.
fn is_integer_field(path: &str) -> bool {
    matches!(path, "cycles" | "rapier.solver_iterations" | "rapier.settle_steps")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table1() -> Scenario {
        Scenario::table1()
    }

    #[test]
    fn every_number_of_a_scenario_is_a_path() {
        let paths = paths(&table1());
        for p in [
            "rig.total_load",
            "rig.wear_rate",
            "a.friction",
            "b.normal_stiffness",
            "a.height_offset",
            "cycles",
            "rapier.timestep",
            "tolerances.rapier.time_constant",
            FRICTION_DIFFERENCE,
        ] {
            assert!(paths.iter().any(|q| q == p), "{p} missing from {paths:?}");
        }
        assert!(!paths.iter().any(|q| q == "name" || q == "a.constrained"));
    }

    #[test]
    fn values_land_on_their_fields_and_friction_difference_comes_last() {
        let s = apply(
            &table1(),
            &[
                (FRICTION_DIFFERENCE.into(), 0.1),
                ("b.friction".into(), 0.4),
                ("a.normal_stiffness".into(), 120.0),
                ("cycles".into(), 5000.0),
            ],
        )
        .unwrap();
        assert_eq!(
            (s.blocks[1].friction, s.blocks[0].normal_stiffness_n_per_mm, s.cycles.count()),
            (0.4, Some(120.0), 5000)
        );
        assert!((s.blocks[0].friction - 0.3).abs() < 1e-15, "{}", s.blocks[0].friction);
    }

    #[test]
    fn bad_paths_and_fractional_counts_are_refused() {
        assert!(matches!(apply(&table1(), &[("rig.mass".into(), 1.0)]), Err(PathError::Unknown(..))));
        assert!(matches!(apply(&table1(), &[("name".into(), 1.0)]), Err(PathError::Unknown(..))));
        assert!(matches!(apply(&table1(), &[("cycles".into(), 10.5)]), Err(PathError::NotWhole { .. })));
        assert!(matches!(
            apply(&table1(), &[("rapier.settle_steps".into(), -1.0)]),
            Err(PathError::NotWhole { .. })
        ));
    }
}
