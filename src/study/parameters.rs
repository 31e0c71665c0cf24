//! Parameter paths of a sweep: every number of a scenario by its field path as written in a
//! scenario file (`rig.total_load`, `a.friction`, `rapier.timestep`, `cycles`, ...), plus
//! `friction_difference`, which sets `a.friction = b.friction - value` after the other paths,
//! and `friction_spread`, which scatters N blocks' frictions after those (see [`FRICTION_SPREAD`]).
//!
//! Paths are resolved through the scenario's serde form, so every numeric field is reachable
//! and a new one needs no code here. A block list is reached by index, `blocks[3].friction`
//! (0-based; `blocks[0]` and `blocks[1]` are `a` and `b` of a pair), or all at once,
//! `blocks[*].friction`; `block_count` sets how many blocks there are (copies of the last, their
//! positions re-spaced) before any other path; `coupling.rotational_stiffness` reaches a tilting
//! platen's spring and `chain.stiffness` a chain's (adding one if the base has none).

use crate::scenario::Scenario;
use serde_json::Value;

/// The one path that is not a field: dmu = mu_b - mu_a (paper notation).
pub const FRICTION_DIFFERENCE: &str = "friction_difference";
/// Relative friction scatter s over N blocks, applied last: block i's friction mu_i becomes
/// mu_i (1 + s (i / (N - 1) - 1/2)), so that `blocks[*].friction` in a grid (all blocks alike)
/// gives pads that differ by s from first to last, as real pads do (alike, they never bifurcate).
pub const FRICTION_SPREAD: &str = "friction_spread";
/// How many blocks: the last block copied (or the list cut), positions re-spaced.
pub const BLOCK_COUNT: &str = "block_count";

/// Every settable path of `scenario`, in file order.
pub fn paths(scenario: &Scenario) -> Vec<String> {
    fn walk(prefix: &str, value: &Value, out: &mut Vec<String>) {
        let mut visit = |path: String, v: &Value| match v {
            Value::Number(_) | Value::Null => out.push(path),
            Value::Object(_) | Value::Array(_) => walk(&path, v, out),
            _ => {}
        };
        match value {
            Value::Object(fields) => {
                for (key, v) in fields {
                    visit(if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") }, v);
                }
            }
            Value::Array(items) => {
                for (i, v) in items.iter().enumerate() {
                    visit(format!("{prefix}[{i}]"), v);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk("", &serde_json::to_value(scenario).expect("a scenario serialises"), &mut out);
    out.push(FRICTION_DIFFERENCE.into());
    out.push(FRICTION_SPREAD.into());
    out.push(BLOCK_COUNT.into());
    out
}

/// Why a path cannot be set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    #[error("{0:?} is not a parameter path; the numbers of a scenario are: {1}")]
    Unknown(String, String),
    #[error("{path} takes a whole number >= 0, got {value}")]
    NotWhole { path: String, value: f64 },
    #[error("{path} needs coupling: Tilting(rotational_stiffness: ...) in the base scenario")]
    NotTilting { path: String },
}

/// The scenario with every (path, value) applied, `block_count` first, `friction_difference` and
/// then `friction_spread` last.
pub fn apply(base: &Scenario, assignments: &[(String, f64)]) -> Result<Scenario, PathError> {
    let mut resized = base.clone();
    if let Some((path, count)) = assignments.iter().find(|(p, _)| p == BLOCK_COUNT) {
        if *count < 1.0 || count.fract() != 0.0 {
            return Err(PathError::NotWhole { path: path.clone(), value: *count });
        }
        let last = resized.blocks.last().cloned().expect("a scenario has blocks");
        resized.blocks.resize(*count as usize, unnamed_copy(last));
        for b in &mut resized.blocks {
            b.position_mm = None;
        }
    }
    let mut tree = serde_json::to_value(&resized).expect("a scenario serialises");
    let (mut difference, mut spread) = (None, None);
    for (path, value) in assignments {
        match path.as_str() {
            FRICTION_DIFFERENCE => difference = Some(*value),
            FRICTION_SPREAD => spread = Some(*value),
            BLOCK_COUNT => {}
            "chain.stiffness" if tree.get("chain").is_none_or(Value::is_null) => {
                tree["chain"] = serde_json::json!({ "stiffness": value });
            }
            "coupling.rotational_stiffness" if tree.get("coupling").is_none_or(|c| !c.is_object()) => {
                return Err(PathError::NotTilting { path: path.clone() });
            }
            _ => set(&mut tree, path, *value)
                .ok_or_else(|| PathError::Unknown(path.clone(), paths(base).join(", ")))??,
        }
    }
    let mut scenario: Scenario =
        serde_json::from_value(tree).expect("numbers set on numeric fields deserialise");
    if let Some(dmu) = difference {
        scenario.blocks[0].friction = scenario.blocks[1].friction - dmu;
    }
    if let Some(spread) = spread {
        let last = (scenario.blocks.len() - 1) as f64;
        for (i, b) in scenario.blocks.iter_mut().enumerate() {
            b.friction *= 1.0 + spread * (i as f64 / last - 0.5);
        }
    }
    Ok(scenario)
}

/// A copy of the last block for `block_count`: unnamed (named by its index).
fn unnamed_copy(mut last: crate::scenario::Block) -> crate::scenario::Block {
    last.name = None;
    last
}

/// Sets the numeric leaf at `path`; `None` if there is none, `Some(Err)` for a fraction given
/// to an integer field. `blocks[i]` and `blocks[*]` reach into the list (or `a`/`b` of a pair);
/// a key not found under an enum variant's object (`coupling: {"Tilting": {...}}`) is looked for
/// inside it.
fn set(tree: &mut Value, path: &str, value: f64) -> Option<Result<(), PathError>> {
    if let Some((head, rest)) = path.split_once("[*]") {
        let count = list_len(tree, head)?;
        for i in 0..count {
            if let Err(e) = set(tree, &format!("{head}[{i}]{rest}"), value)? {
                return Some(Err(e));
            }
        }
        return Some(Ok(()));
    }
    let mut node = tree;
    for key in path.split('.') {
        node = match key.split_once('[') {
            Some((list, index)) => {
                let i: usize = index.strip_suffix(']')?.parse().ok()?;
                element(node, list, i)?
            }
            None => {
                let object = node.as_object_mut()?;
                if object.contains_key(key) {
                    object.get_mut(key)?
                } else if object.len() == 1 {
                    object.values_mut().next()?.as_object_mut()?.get_mut(key)?
                } else {
                    return None;
                }
            }
        };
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

/// The number of blocks under `list` (`blocks`, or the pair's `a` and `b`).
fn list_len(tree: &Value, list: &str) -> Option<usize> {
    match tree.get(list) {
        Some(Value::Array(items)) => Some(items.len()),
        None if list == "blocks" && tree.get("a").is_some() => Some(2),
        _ => None,
    }
}

/// Element `i` of `list`, the pair's `a` and `b` standing for `blocks[0]` and `blocks[1]`.
fn element<'a>(node: &'a mut Value, list: &str, i: usize) -> Option<&'a mut Value> {
    if list == "blocks" && node.get("blocks").is_none() {
        return node.get_mut(["a", "b"].get(i)?);
    }
    node.get_mut(list)?.get_mut(i)
}

/// Integer fields that are unset (null) in a base scenario still take whole numbers only.
fn is_integer_field(path: &str) -> bool {
    matches!(path, "cycles" | "rapier.solver_iterations" | "rapier.settle_steps" | "simulation.settle_steps")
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

    /// Four unnamed pads on a tilting platen.
    fn pads() -> Scenario {
        let mut s = table1();
        s.blocks = vec![s.blocks[0].clone(); 4];
        s.coupling = crate::scenario::Coupling::Tilting { rotational_stiffness_n_mm_per_rad: 1e5 };
        s
    }

    #[test]
    fn paths_reach_every_block_by_index_or_all_at_once_and_the_couplings() {
        let assign = |pairs: &[(&str, f64)]| -> Vec<(String, f64)> {
            pairs.iter().map(|(p, v)| (p.to_string(), *v)).collect()
        };
        let s =
            apply(&pads(), &assign(&[("blocks[3].friction", 0.5), ("coupling.rotational_stiffness", 7.0)]))
                .unwrap();
        let mu: Vec<f64> = s.blocks.iter().map(|b| b.friction).collect();
        assert_eq!(mu, [0.9, 0.9, 0.9, 0.5]);
        assert_eq!(s.coupling, crate::scenario::Coupling::Tilting { rotational_stiffness_n_mm_per_rad: 7.0 });
        let s = apply(&pads(), &assign(&[("blocks[*].wear_rate", 2e-5), ("chain.stiffness", 3.0)])).unwrap();
        assert!(s.blocks.iter().all(|b| b.wear_rate_mm3_per_n_mm == Some(2e-5)));
        assert_eq!(
            s.chain.map(|c| c.stiffness_n_per_mm),
            Some(3.0),
            "a chain is added where the base has none"
        );
        // On a pair, blocks[0] and blocks[1] are a and b.
        let s = apply(&table1(), &assign(&[("blocks[1].friction", 0.4), ("blocks[*].height_offset", 0.1)]))
            .unwrap();
        assert_eq!(
            (s.blocks[1].friction, s.blocks[0].height_offset_mm, s.blocks[1].height_offset_mm),
            (0.4, 0.1, 0.1)
        );
        assert!(matches!(
            apply(&table1(), &assign(&[("coupling.rotational_stiffness", 1.0)])),
            Err(PathError::NotTilting { .. })
        ));
        assert!(matches!(
            apply(&pads(), &assign(&[("blocks[4].friction", 0.5)])),
            Err(PathError::Unknown(..))
        ));
        assert!(paths(&pads()).iter().any(|p| p == "blocks[2].friction"), "{:?}", paths(&pads()));
    }

    #[test]
    fn block_count_copies_the_last_block_and_re_spaces_the_positions() {
        let mut base = pads();
        base.blocks[3].name = Some("last".into());
        base.blocks[3].friction = 0.7;
        base.blocks[0].position_mm = Some(-99.0);
        let s = apply(&base, &[(BLOCK_COUNT.into(), 6.0), ("blocks[5].friction".into(), 0.8)]).unwrap();
        let mu: Vec<f64> = s.blocks.iter().map(|b| b.friction).collect();
        assert_eq!(mu, [0.9, 0.9, 0.9, 0.7, 0.7, 0.8], "block_count applies before the other paths");
        assert!(s.blocks.iter().all(|b| b.position_mm.is_none()), "positions re-spaced");
        assert_eq!(
            (s.block_name(3), s.block_name(4)),
            ("last".to_string(), "e".to_string()),
            "copies are unnamed"
        );
        assert_eq!(apply(&base, &[(BLOCK_COUNT.into(), 2.0)]).unwrap().blocks.len(), 2);
        assert!(matches!(apply(&base, &[(BLOCK_COUNT.into(), 2.5)]), Err(PathError::NotWhole { .. })));
    }

    #[test]
    fn friction_spread_scatters_every_block_after_the_other_paths() {
        let s = apply(
            &pads(),
            &[(FRICTION_SPREAD.into(), 0.3), ("blocks[*].friction".into(), 0.5), (BLOCK_COUNT.into(), 5.0)],
        )
        .unwrap();
        let mu: Vec<f64> = s.blocks.iter().map(|b| b.friction).collect();
        let expected = [0.5 * 0.85, 0.5 * 0.925, 0.5, 0.5 * 1.075, 0.5 * 1.15];
        for (m, e) in mu.iter().zip(expected) {
            assert!((m - e).abs() < 1e-15, "{mu:?}");
        }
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
