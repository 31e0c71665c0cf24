//! `janus validate` as a user runs it: exit statuses, messages for bad input, the JSON report.

use std::path::Path;
use std::process::{Command, Output};

fn janus(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("janus runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn scenario_file(dir: &Path, name: &str, body: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, body).unwrap();
    path.to_str().unwrap().to_string()
}

const GOOD: &str = r#"Scenario(
    name: "good",
    rig: Rig(total_load: 1000.0, normal_stiffness: 100.0, lateral_stiffness: 10.0, stroke: 50.0,
             contact_area: 100.0, wear_rate: 1.0e-5),
    a: Block(friction: 0.90),
    b: Block(friction: 0.95),
    cycles: 100000,
)"#;

#[test]
fn table1_agrees_and_exits_zero() {
    let out = janus(&["validate", "scenarios/table1.ron"]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("verdict: agree"), "{stdout}");
    assert!(stdout.contains("zero_wear"), "{stdout}");
}

#[test]
fn without_arguments_the_built_in_table1_runs() {
    let out = janus(&["validate"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stdout).contains("table1 (<built-in scenarios/table1.ron>)"));
}

#[test]
fn the_built_in_table1_is_the_file() {
    let file = janus::scenario::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/table1.ron")))
        .unwrap();
    assert_eq!(file.scenario, janus::scenario::Scenario::table1());
}

#[test]
fn a_run_that_has_not_settled_fails_the_gate() {
    let out = janus(&["validate", "tests/fixtures/too_short.ron"]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("undecided"), "{stdout}");
    assert!(stdout.contains("DISAGREE"), "{stdout}");
}

#[test]
fn syntax_errors_name_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario_file(dir.path(), "broken.ron", &GOOD.replace("cycles: 100000", "cycles: 100000 ]"));
    let out = janus(&["validate", &path]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.contains(&format!("{path}:7:")), "{stderr}");
}

#[test]
fn unknown_fields_are_rejected_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario_file(dir.path(), "typo.ron", &GOOD.replace("friction: 0.90", "fricton: 0.90"));
    let out = janus(&["validate", &path]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.contains("fricton"), "{stderr}");
}

#[test]
fn unphysical_values_name_the_field_and_the_rule_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let good = scenario_file(dir.path(), "good.ron", GOOD);
    let bad = scenario_file(
        dir.path(),
        "bad.ron",
        &GOOD.replace("friction: 0.95", "friction: -0.2").replace("stroke: 50.0", "stroke: 0.0"),
    );
    let report = dir.path().join("report.json");
    let out = janus(&["validate", &good, &bad, "--report", report.to_str().unwrap()]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("b.friction must be >= 0, got -0.2"), "{stderr}");
    assert!(stderr.contains("rig.stroke must be > 0, got 0"), "{stderr}");
    assert!(text(&out.stdout).is_empty(), "nothing may run");
    assert!(!report.exists(), "no report may be written");
}

#[test]
fn a_missing_file_is_named() {
    let out = janus(&["validate", "scenarios/no_such.ron"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("scenarios/no_such.ron: cannot read"));
}

#[test]
fn the_map_alone_is_refused() {
    let out = janus(&["validate", "--models", "map"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--models"));
}

#[test]
fn the_json_report_has_the_documented_shape() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report.json");
    let out = janus(&[
        "validate",
        "scenarios/table1.ron",
        "scenarios/constrained.ron",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let scenarios = json["scenarios"].as_array().unwrap();
    assert_eq!(scenarios.len(), 2);
    let table1 = &scenarios[0];
    assert_eq!(table1["name"], "table1");
    assert_eq!(table1["file"], "scenarios/table1.ron");
    assert_eq!(table1["verdict"], "agree");
    for model in ["map", "closed_form"] {
        let m = &table1["models"][model];
        for key in
            ["regime", "final_height_difference", "final_load_fraction_a", "time_constant_cycles", "cycles"]
        {
            assert!(m.get(key).is_some(), "models.{model}.{key} missing");
        }
    }
    assert_eq!(table1["models"]["map"]["regime"], "zero_wear");
    assert!(table1["models"]["closed_form"]["time_constant_cycles"].is_null());
    let constrained = &scenarios[1];
    assert!(constrained["models"]["closed_form"]["time_constant_cycles"].is_number());
    for check in constrained["checks"].as_array().unwrap() {
        for key in ["name", "pass", "expected", "actual", "tolerance"] {
            assert!(check.get(key).is_some(), "check.{key} missing");
        }
    }
    assert!(constrained["checks"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["name"] == "closed_form.time_constant_cycles"));
}
