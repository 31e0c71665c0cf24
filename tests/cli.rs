//! `janus validate` as a user runs it: exit statuses, messages for bad input, the JSON report.

mod common;

use common::{janus, text};
use std::path::Path;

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
fn without_arguments_the_built_in_table1_runs() {
    // README command one with every model runs in tests/record.rs (table1, recorded and replayed);
    // here only the built-in file matters.
    let out = janus(&["validate", "--models", "map,closed-form"]);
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
    assert!(stdout.contains("UNSETTLED") && stdout.contains("would need"), "{stdout}");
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
        "--models",
        "map,closed-form",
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
    for model in ["map", "closed-form"] {
        let m = &table1["models"][model];
        for key in
            ["regime", "final_height_difference", "final_load_fraction_a", "time_constant_cycles", "cycles"]
        {
            assert!(m.get(key).is_some(), "models.{model}.{key} missing");
        }
    }
    assert_eq!(table1["models"]["map"]["regime"], "zero_wear");
    assert!(table1["models"]["closed-form"]["time_constant_cycles"].is_null());
    let constrained = &scenarios[1];
    assert!(constrained["models"]["closed-form"]["time_constant_cycles"].is_number());
    for check in constrained["checks"].as_array().unwrap() {
        for key in ["name", "pass", "expected", "actual", "tolerance"] {
            assert!(check.get(key).is_some(), "check.{key} missing");
        }
    }
    assert!(constrained["checks"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["name"] == "closed-form.time_constant_cycles"));
}

#[test]
fn a_report_that_cannot_be_written_after_the_run_exits_4_and_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    // The path is an existing directory: the run goes ahead, the final rename fails.
    let report = dir.path().join("taken");
    std::fs::create_dir(&report).unwrap();
    let out = janus(&["validate", "--models", "map,closed-form", "--report", report.to_str().unwrap()]);
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert_eq!(out.status.code(), Some(4), "{stdout}{stderr}");
    assert!(stdout.contains("verdict: agree"), "the table is still printed: {stdout}");
    assert!(stderr.contains("cannot write the report"), "{stderr}");
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, ["taken"], "no temporary file may be left");
}

#[test]
fn a_recording_that_cannot_be_written_exits_4_and_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("taken.rrd");
    std::fs::create_dir(&rrd).unwrap();
    std::fs::write(rrd.join("keep"), "").unwrap(); // a non-empty directory cannot be renamed over
    let out = janus(&["validate", "--models", "map,closed-form", "--rrd", rrd.to_str().unwrap()]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{stderr}");
    assert!(stderr.contains("cannot write the recording"), "{stderr}");
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, ["taken.rrd"], "no partial recording may be left");
}

#[test]
fn a_closed_stdout_ends_quietly() {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(["validate", "--models", "map,closed-form"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before anything is printed
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
}

#[test]
fn the_readme_exit_status_table_lists_exactly_the_statuses_janus_uses() {
    use janus::cli::exit;
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let start = readme.find("| exit status |").expect("README has the exit status table");
    let listed: Vec<u8> = readme[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| l.trim_matches('|').split('|').next().unwrap().trim().parse().unwrap())
        .collect();
    let used = [
        exit::AGREE,
        exit::DISAGREE,
        exit::BAD_INPUT,
        exit::SIMULATION_FAILED,
        exit::WRITE_FAILED,
        exit::INTERRUPTED,
    ];
    assert_eq!(listed, used);
}

#[test]
fn bad_input_messages_say_what_to_do() {
    let dir = tempfile::tempdir().unwrap();
    let bad = scenario_file(dir.path(), "bad.ron", &GOOD.replace("friction: 0.95", "friction: -0.2"));
    let out = janus(&["validate", &bad]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("fix the fields named above"), "{}", text(&out.stderr));
    let missing = janus(&["validate", "scenarios/no_such.ron"]);
    assert!(text(&missing.stderr).contains("check the path"), "{}", text(&missing.stderr));
    let out = janus(&["validate", "--report", "no/such/dir/r.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("create it first"), "{}", text(&out.stderr));
}

#[test]
fn loosening_a_tolerance_needs_a_reason_and_is_marked() {
    let dir = tempfile::tempdir().unwrap();
    let no_reason = scenario_file(
        dir.path(),
        "loose.ron",
        &GOOD.replace(
            "cycles: 100000,",
            "cycles: 100000,\n    tolerances: Tolerances(closed_form: (time_constant: 0.05)),",
        ),
    );
    let out = janus(&["validate", &no_reason, "--models", "map,closed-form"]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("tolerances.closed_form.time_constant is looser than its default"), "{stderr}");
    // Tightening needs no reason.
    let tight = scenario_file(
        dir.path(),
        "tight.ron",
        &GOOD.replace(
            "cycles: 100000,",
            "cycles: 100000,\n    tolerances: Tolerances(closed_form: (load_fraction: 1e-4)),",
        ),
    );
    assert_eq!(janus(&["validate", &tight, "--models", "map,closed-form"]).status.code(), Some(0));
    // With a reason: run, and every loosened check carries the mark and the reason.
    let explained = scenario_file(
        dir.path(),
        "explained.ron",
        &GOOD.replace(
            "cycles: 100000,",
            "cycles: 100000,\n    tolerances: Tolerances(closed_form: (height_difference: 0.05, reason: \"demonstration\")),",
        ),
    );
    let report = dir.path().join("r.json");
    let out =
        janus(&["validate", &explained, "--models", "map,closed-form", "--report", report.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("±5e-2*"), "{}", text(&out.stdout));
    assert!(text(&out.stdout).contains("* loosened by the scenario: demonstration"), "{}", text(&out.stdout));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let checks = json["scenarios"][0]["checks"].as_array().unwrap();
    let loosened: Vec<&serde_json::Value> = checks.iter().filter(|c| c["loosened"] == true).collect();
    assert_eq!(loosened.len(), 1, "{checks:?}");
    assert_eq!(loosened[0]["name"], "closed-form.final_height_difference");
    assert_eq!(loosened[0]["reason"], "demonstration");
}

#[test]
fn a_jump_error_budget_above_half_the_dh_tolerance_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // Default rapier dH tolerance 0.01: the budget may be at most 0.005.
    let greedy = scenario_file(
        dir.path(),
        "greedy.ron",
        &GOOD.replace("cycles: 100000,", "cycles: 100000,\n    rapier: Rapier(jump_error_budget: 0.006),"),
    );
    let out = janus(&["validate", &greedy, "--models", "map,closed-form"]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("rapier.jump_error_budget must be at most half the rapier dH tolerance, 5e-3"),
        "{stderr}"
    );
    let modest = scenario_file(
        dir.path(),
        "modest.ron",
        &GOOD.replace("cycles: 100000,", "cycles: 100000,\n    rapier: Rapier(jump_error_budget: 0.004),"),
    );
    assert_eq!(janus(&["validate", &modest, "--models", "map,closed-form"]).status.code(), Some(0));
}

#[test]
fn the_physical_settings_live_in_simulation_and_rapiers_old_keys_keep_their_meaning() {
    use janus::rig::settings::RigSettings;
    use janus::scenario::Scenario;
    let with = |block: &str| GOOD.replacen("cycles:", &format!("{block},\n    cycles:"), 1);
    let settings = |text: &str| {
        RigSettings::from_overrides(&Scenario::from_ron(text, "test").unwrap().simulation_settings())
    };
    let new = settings(&with("simulation: Simulation(timestep: 2.5e-4, block_mass: 0.2, settle_steps: 90)"));
    let old = settings(&with("rapier: Rapier(timestep: 2.5e-4, block_mass: 0.2, settle_steps: 90)"));
    assert_eq!(new, old, "a key means the same in either block");
    assert_eq!((new.timestep_s, new.block_mass_t, new.settle_steps), (2.5e-4, 2e-4, 90));
    assert_ne!(new, RigSettings::default());
    // A key in both blocks, and a value out of range in the new one, are refused by name.
    let dir = tempfile::tempdir().unwrap();
    let both = with(
        "simulation: Simulation(timestep: 2.5e-4, platen_mass: -1.0),\n    rapier: Rapier(timestep: 5e-4)",
    );
    let out = janus(&["validate", &scenario_file(dir.path(), "both.ron", &both)]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("rapier.timestep is also set as simulation.timestep"), "{stderr}");
    assert!(stderr.contains("simulation.platen_mass must be > 0"), "{stderr}");
}

#[test]
fn view_without_a_viewer_says_how_to_get_one_and_runs_nothing() {
    // No `rerun` on PATH and (on a test machine) none listening: status 2 before any model runs.
    let empty = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(["validate", "--view", "--models", "map,closed-form", "--report"])
        .arg(empty.path().join("r.json"))
        .env("PATH", empty.path())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("cannot reach or start a Rerun viewer"), "{stderr}");
    assert!(stderr.contains("pip install rerun-sdk==0.36.3"), "{stderr}");
    assert!(text(&out.stdout).is_empty(), "nothing ran: {}", text(&out.stdout));
    assert!(!empty.path().join("r.json").exists(), "nothing was written");
}

#[test]
fn view_and_rrd_are_exclusive() {
    let out = janus(&["validate", "--view", "--rrd", "x.rrd"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot be used with"), "{}", text(&out.stderr));
}

/// `exact: false` in a scenario file: the map's report carries its macro steps, and its terminal
/// state, time constant and runaway cycle are the exact run's (Fig. 4's billion-cycle rig).
#[test]
fn exact_false_takes_macro_steps_and_reports_them() {
    let dir = tempfile::tempdir().unwrap();
    let exact_ron = std::fs::read_to_string("scenarios/fig4_low_wear.ron").unwrap();
    let stepped_ron = exact_ron.replace("cycles: 1000000000,", "cycles: 1000000000,\n    exact: false,");
    assert_ne!(stepped_ron, exact_ron);
    let stepped = scenario_file(dir.path(), "stepped.ron", &stepped_ron);
    let model_of = |file: &str, report: &str| {
        let report = dir.path().join(report);
        let out =
            janus(&["validate", file, "--models", "map,closed-form", "--report", report.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        (json["scenarios"][0]["models"]["map"].clone(), text(&out.stdout))
    };
    let (exact, _) = model_of("scenarios/fig4_low_wear.ron", "exact.json");
    let (macro_map, table) = model_of(&stepped, "stepped.json");
    assert!(exact.get("macro_steps").is_none());
    for key in ["regime", "time_constant_cycles", "runaway_cycles", "cycles"] {
        assert_eq!(macro_map[key], exact[key], "{key}");
    }
    let height_error = (macro_map["final_height_difference"].as_f64().unwrap()
        - exact["final_height_difference"].as_f64().unwrap())
    .abs();
    assert!(height_error <= 1e-6, "{height_error:e}");
    let steps = &macro_map["macro_steps"];
    let work = steps["macro_steps"].as_u64().unwrap() + steps["exact_cycles"].as_u64().unwrap();
    assert!(work * 1000 <= 1_000_000_000, "{work} steps");
    assert!(table.contains(&format!("{work} steps for 1000000000 cycles")), "{table}");
    assert!(table.contains("map.macro_step_error"), "{table}");
}

#[test]
fn cycles_settle_is_read_checked_and_named_like_any_field() {
    let dir = tempfile::tempdir().unwrap();
    let ok = scenario_file(
        dir.path(),
        "settle.ron",
        &GOOD.replace("cycles: 100000", "cycles: Settle(max: 1000000000)"),
    );
    let out = janus(&["validate", &ok, "--models", "map,closed-form"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    let zero =
        scenario_file(dir.path(), "zero.ron", &GOOD.replace("cycles: 100000", "cycles: Settle(max: 0)"));
    let out = janus(&["validate", &zero]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cycles.max must be >= 1"), "{}", text(&out.stderr));
}

#[test]
fn sensitivity_studies_the_reference_rig_unless_told_otherwise() {
    // Every engine built in by default took past 15 minutes on table1 (issue 29); the default is
    // rapier alone, and --engines names more. too_short.ron (2000 cycles) keeps this to seconds.
    let out = janus(&["sensitivity", "tests/fixtures/too_short.ron"]);
    let stdout = text(&out.stdout);
    let studied: Vec<&str> = stdout.lines().filter(|l| l.starts_with("too_short on ")).collect();
    assert_eq!(studied, ["too_short on rapier (without a fault: Unsettled)"], "{stdout}");
    let out = janus(&["sensitivity", "tests/fixtures/too_short.ron", "--engines", "rapier-f32"]);
    assert!(text(&out.stdout).contains("too_short on rapier-f32"), "{}", text(&out.stdout));
}

#[test]
fn a_scenarios_mujoco_block_is_validated_key_by_key() {
    // Read in every build, as `avian:` is: a file means the same with or without MuJoCo built in.
    let dir = tempfile::tempdir().unwrap();
    let block = "mujoco: Mujoco(substeps: 0, cone: Pyramidal, contact_impedance_at_touch: 1.0, \
                 contact_time_constant: -1e-3),\n    cycles:";
    let bad = scenario_file(dir.path(), "bad.ron", &GOOD.replacen("cycles:", block, 1));
    let out = janus(&["validate", &bad]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("mujoco.substeps must be within [1e0, 2.56e2], got 0e0"), "{stderr}");
    assert!(
        stderr.contains("mujoco.contact_impedance_at_touch must be within [1e-4, 9.999e-1], got 1e0"),
        "{stderr}"
    );
    assert!(stderr.contains("mujoco.contact_time_constant must be > 0, got -0.001"), "{stderr}");
    let good = block.replace("substeps: 0", "substeps: 4").replace("at_touch: 1.0", "at_touch: 0.9");
    let good = good.replace("constant: -1e-3", "constant: 1e-3");
    let good = scenario_file(dir.path(), "good.ron", &GOOD.replacen("cycles:", &good, 1));
    let out = janus(&["validate", &good, "--models", "map,closed-form"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let misspelt = GOOD.replacen("cycles:", "mujoco: Mujoco(cones: Elliptic),\n    cycles:", 1);
    let out = janus(&["validate", &scenario_file(dir.path(), "misspelt.ron", &misspelt)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cones"), "{}", text(&out.stderr));
}

#[test]
fn a_scenarios_pybullet_block_is_validated_key_by_key() {
    // Checked by janus before any adapter starts, so a bad key is a usage error on any machine.
    let dir = tempfile::tempdir().unwrap();
    let block =
        "pybullet: Pybullet(solver_iterations: 0, contact_erp: 1.5, contact_stiffness: 4e3),\n    cycles:";
    let bad = scenario_file(dir.path(), "bad.ron", &GOOD.replacen("cycles:", block, 1));
    let out = janus(&["validate", &bad]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("pybullet.solver_iterations must be within [1e0, 1e4], got 0e0"), "{stderr}");
    assert!(stderr.contains("pybullet.contact_erp must be within [0e0, 1e0], got 1.5e0"), "{stderr}");
    assert!(stderr.contains("pybullet.contact_damping must be set with contact_stiffness"), "{stderr}");
    let good = block.replace("iterations: 0", "iterations: 20").replace("erp: 1.5", "erp: 0.2");
    let good = good.replace("4e3)", "4e3, contact_damping: 1.3)");
    let good = scenario_file(dir.path(), "good.ron", &GOOD.replacen("cycles:", &good, 1));
    let out = janus(&["validate", &good, "--models", "map,closed-form"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

#[test]
fn a_scenarios_drake_block_is_validated_key_by_key() {
    let dir = tempfile::tempdir().unwrap();
    let block = "drake: Drake(substeps: 0, near_rigid_threshold: 2.0, relaxation_time_s: -1.0),\n    cycles:";
    let bad = scenario_file(dir.path(), "bad.ron", &GOOD.replacen("cycles:", block, 1));
    let out = janus(&["validate", &bad]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("drake.substeps must be within [1e0, 2.56e2], got 0e0"), "{stderr}");
    assert!(stderr.contains("drake.near_rigid_threshold must be within [0e0, 1e0], got 2e0"), "{stderr}");
    assert!(stderr.contains("drake.relaxation_time_s"), "{stderr}");
    let good = block.replace("substeps: 0", "substeps: 2").replace("2.0", "0.5").replace("-1.0", "1e-4");
    let good = scenario_file(dir.path(), "good.ron", &GOOD.replacen("cycles:", &good, 1));
    let out = janus(&["validate", &good, "--models", "map,closed-form"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

#[test]
fn reports_and_replays_name_each_engines_release() {
    // The version Cargo.lock resolved, read here independently of build.rs.
    let lock = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.lock")).unwrap();
    let entry = lock.split("[[package]]").find(|e| e.contains("\nname = \"rapier3d-f64\"\n")).unwrap();
    let version = entry.lines().find_map(|l| l.strip_prefix("version = \"")).unwrap().trim_end_matches('"');
    let dir = tempfile::tempdir().unwrap();
    let (report, rrd, replayed) =
        (dir.path().join("r.json"), dir.path().join("r.rrd"), dir.path().join("p.json"));
    let path = |p: &Path| p.to_str().unwrap().to_string();
    janus(&[
        "validate",
        "tests/fixtures/too_short.ron",
        "--models",
        "map,rapier",
        "--report",
        &path(&report),
        "--rrd",
        &path(&rrd),
    ]);
    janus(&["replay", &path(&rrd), "--report", &path(&replayed)]);
    for file in [&report, &replayed] {
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
        let models = &json["scenarios"][0]["models"];
        assert_eq!(
            models["rapier"]["engine_version"],
            format!("rapier3d-f64 {version}"),
            "{}",
            file.display()
        );
        assert!(models["map"].get("engine_version").is_none(), "the map runs no engine");
    }
}
