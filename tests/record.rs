//! Recordings: `validate --rrd` then `replay` gives the same report; damaged files are refused;
//! identical runs record identically; Ctrl-C leaves a complete recording.

mod common;

use common::{janus, text};
use janus::record::replay::{read_contents, Contents};
use std::path::Path;
use std::process::{Command, Stdio};

/// The table without `validate`'s wall-time lines and the blank line after each (replay has
/// nothing to time).
fn table(stdout: &[u8]) -> String {
    let text = text(stdout);
    let mut lines: Vec<&str> = Vec::new();
    let mut skip_blank = false;
    for line in text.lines() {
        if line.trim_start().starts_with("wall time:") {
            skip_blank = true;
        } else if !(skip_blank && line.is_empty()) {
            lines.push(line);
            skip_blank = false;
        }
    }
    lines.join("\n")
}

/// What replay adds to validate's output: the `(recorded)` marks on checks taken from the
/// recording and the line that counts them. Returns the table without them and the marked names.
fn without_replay_marks(stdout: &[u8]) -> (String, Vec<String>) {
    let mut marked = Vec::new();
    let mut lines = Vec::new();
    for line in table(stdout).lines() {
        if line.trim_start().starts_with("replayed: ") {
            continue;
        }
        match line.strip_suffix(" (recorded)") {
            Some(rest) => {
                marked.push(rest.split_whitespace().next().unwrap().to_string());
                lines.push(rest.to_string());
            }
            None => lines.push(line.to_string()),
        }
    }
    (lines.join("\n"), marked)
}

/// A recording holds the rig's self-checks as measured; replay can only take them as they are.
fn taken_from_the_recording(check_name: &str) -> bool {
    check_name.contains(".self_check.") || check_name.ends_with(".jump_error")
}

/// The report's checks with the `recorded` marks removed, and the names of the marked ones.
fn unmarked_checks(report: &mut serde_json::Value) -> Vec<String> {
    let mut marked = Vec::new();
    for check in report["scenarios"][0]["checks"].as_array_mut().unwrap() {
        let check = check.as_object_mut().unwrap();
        if check.remove("recorded") == Some(serde_json::Value::Bool(true)) {
            marked.push(check["name"].as_str().unwrap().to_string());
        }
    }
    marked
}

/// The exact value of `"<key>": <number>` after `"<section>": {` in pretty JSON text (serde_json's
/// own float parser may be off by an ulp).
fn json_number_after(json: &str, section: &str, key: &str) -> f64 {
    let start = json.find(&format!("\"{section}\": {{")).unwrap();
    let rest = &json[start..];
    let at = rest.find(&format!("\"{key}\": ")).unwrap() + key.len() + 4;
    let end = rest[at..].find([',', '\n']).unwrap();
    rest[at..at + end].trim().parse().unwrap()
}

/// Validates `scenario` with `models` into a recording, replays it, checks both give the same
/// report and status, and returns what the recording holds.
fn replay_matches_validate(scenario: &str, models: &str, expected_status: i32) -> Contents {
    let dir = tempfile::tempdir().unwrap();
    let (rrd, first, second) =
        (dir.path().join("run.rrd"), dir.path().join("v.json"), dir.path().join("r.json"));
    let validated = janus(&[
        "validate",
        scenario,
        "--models",
        models,
        "--rrd",
        rrd.to_str().unwrap(),
        "--report",
        first.to_str().unwrap(),
    ]);
    assert_eq!(validated.status.code(), Some(expected_status), "{}", text(&validated.stdout));
    let replayed = janus(&["replay", rrd.to_str().unwrap(), "--report", second.to_str().unwrap()]);
    assert_eq!(replayed.status.code(), validated.status.code(), "{}", text(&replayed.stderr));
    let (replay_table, marked) = without_replay_marks(&replayed.stdout);
    assert_eq!(replay_table, table(&validated.stdout));
    let parse = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let (v, mut r) = (parse(&first), parse(&second));
    assert_eq!(unmarked_checks(&mut r), marked, "the table and the JSON mark the same checks");
    assert!(marked.iter().all(|name| taken_from_the_recording(name)), "{marked:?}");
    // Field by field, so a difference names its place.
    let vs = &v["scenarios"][0];
    let rs = &r["scenarios"][0];
    for key in ["name", "file", "verdict", "checks"] {
        assert_eq!(vs[key], rs[key], "scenarios[0].{key}");
    }
    for (model, outcome) in vs["models"].as_object().unwrap() {
        for (field, value) in outcome.as_object().unwrap() {
            assert_eq!(value, &rs["models"][model][field], "models.{model}.{field}");
        }
    }
    assert_eq!(v, r);
    read_contents(&rrd).unwrap()
}

#[test]
fn replaying_a_disagreeing_recording_gives_the_same_report_and_status() {
    replay_matches_validate("tests/fixtures/too_short.ron", "map,closed-form", 1);
}

/// N blocks under other couplings record and replay like the pair: every model on the free-hinged
/// pair (both rigs' checks taken from the recording), and three blocks on a tilting platen, whose
/// closed form does not apply (replay notes it as validate did).
#[test]
fn n_block_recordings_replay_to_the_same_report() {
    replay_matches_validate("scenarios/tilting_pair.ron", "map,closed-form,rapier,rapier-f32", 0);
    let contents = replay_matches_validate("scenarios/tilting_triple.ron", "map,closed-form,rapier", 0);
    for block in ["a", "b", "c"] {
        for quantity in ["load_fraction", "height", "slip_fraction", "wear_per_cycle"] {
            for model in ["map", "rapier"] {
                let path = format!("plots/{quantity}/{block}/{model}");
                assert!(contents.series.contains_key(&path), "{path} missing");
            }
        }
    }
    let last = |path: &str| contents.series[path].iter().max_by_key(|(cycle, _)| *cycle).unwrap().1;
    let loads: f64 = ["a", "b", "c"].iter().map(|b| last(&format!("plots/load_fraction/{b}/map"))).sum();
    assert!((loads - 1.0).abs() < 1e-12, "the blocks' load fractions sum to {loads}");
    assert!(!contents.series.keys().any(|k| k.starts_with("plots/height_a/")), "no pair series");
}

/// One table1 run with every model (the rig takes seconds): replay gives the same report, and the
/// plotted series end at the reported values.
#[test]
fn replaying_an_agreeing_recording_gives_the_same_report_and_the_plots_end_at_its_values() {
    let dir = tempfile::tempdir().unwrap();
    let (rrd, report) = (dir.path().join("t.rrd"), dir.path().join("t.json"));
    let out = janus(&[
        "validate",
        "scenarios/table1.ron",
        "--rrd",
        rrd.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    // README command one (every model on table1), recorded: it agrees on zero wear.
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("verdict: agree") && stdout.contains("zero_wear"), "{stdout}");
    let replayed = dir.path().join("r.json");
    let again = janus(&["replay", rrd.to_str().unwrap(), "--report", replayed.to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(0), "{}", text(&again.stderr));
    let (replay_table, marked) = without_replay_marks(&again.stdout);
    assert_eq!(replay_table, table(&out.stdout));
    // Only what the engine measured is taken as recorded, and all of it is marked: the
    // trajectories' checks and the closed forms are derived again.
    let parse = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let (validated, mut replayed) = (parse(&report), parse(&replayed));
    let all: Vec<String> = validated["scenarios"][0]["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap().to_string())
        .collect();
    let expected_marks: Vec<String> = all.iter().filter(|n| taken_from_the_recording(n)).cloned().collect();
    assert!(expected_marks.len() >= 26, "{expected_marks:?}"); // 13 per rig model
    assert_eq!(marked, expected_marks);
    assert_eq!(unmarked_checks(&mut replayed), expected_marks);
    assert_eq!(replayed, validated, "apart from the marks, the same report");
    assert!(text(&again.stdout).contains(&format!(
        "replayed: {} checks re-derived from the recorded samples and scenario; {} (recorded) taken as the engine measured them",
        all.len() - expected_marks.len(),
        expected_marks.len()
    )));
    let contents = read_contents(&rrd).unwrap();
    let json = std::fs::read_to_string(&report).unwrap();
    for model in ["map", "rapier"] {
        let series = &contents.series[&format!("plots/height_difference/{model}")];
        let last = series.iter().max_by_key(|(cycle, _)| *cycle).unwrap().1;
        assert_eq!(last, json_number_after(&json, model, "final_height_difference"), "{model}");
    }
    assert!(contents.series.keys().any(|k| k == "plots/load_fraction_a/rapier"));
    assert!(contents.texts.contains_key("janus/scenario"));
    // The verdict as a one-column Markdown table of inline-code rows, so the viewer shows it
    // monospace and unwrapped: every non-blank line of the printed table, in order.
    let verdict = &contents.texts["janus/verdict"];
    let mut rows = verdict.lines();
    let header = rows.next().and_then(|l| l.strip_prefix("| ")?.strip_suffix(" |")).unwrap();
    assert_eq!(rows.next(), Some("|:--|"), "{verdict}");
    let rows: Vec<&str> =
        rows.map(|l| l.strip_prefix("| `").and_then(|l| l.strip_suffix("` |")).unwrap()).collect();
    let printed = text(&out.stdout);
    let printed: Vec<&str> = printed.lines().filter(|l| !l.trim().is_empty()).collect();
    let start = printed.iter().position(|l| *l == header).expect("the header is the table's first line");
    assert_eq!(rows, printed[start + 1..start + 1 + rows.len()], "the printed table, row for row");
    assert!(contents.texts.keys().any(|k| k.starts_with("checks/rapier.self_check.")));
}

#[test]
fn identical_runs_record_identical_contents() {
    let dir = tempfile::tempdir().unwrap();
    let paths = [dir.path().join("one.rrd"), dir.path().join("two.rrd")];
    for p in &paths {
        let out = janus(&[
            "validate",
            "scenarios/steady_wear.ron",
            "--models",
            "map,closed-form,rapier",
            "--rrd",
            p.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(0));
    }
    assert_eq!(read_contents(&paths[0]).unwrap(), read_contents(&paths[1]).unwrap());
}

#[test]
fn several_scenarios_get_one_recording_each() {
    let dir = tempfile::tempdir().unwrap();
    let base = dir.path().join("out.rrd");
    let out = janus(&[
        "validate",
        "scenarios/table1.ron",
        "scenarios/steady_wear.ron",
        "--models",
        "map,closed-form",
        "--rrd",
        base.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    for name in ["out-table1.rrd", "out-steady_wear.rrd"] {
        let replayed = janus(&["replay", dir.path().join(name).to_str().unwrap()]);
        assert_eq!(replayed.status.code(), Some(0), "{name}: {}", text(&replayed.stderr));
    }
    assert!(!base.exists());
}

#[test]
fn damaged_or_foreign_files_are_refused_with_status_2() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.rrd");
    assert_eq!(
        janus(&["validate", "--models", "map,closed-form", "--rrd", good.to_str().unwrap()]).status.code(),
        Some(0)
    );
    let bytes = std::fs::read(&good).unwrap();
    let cases =
        [("garbage.rrd", b"not a recording at all".to_vec()), ("cut.rrd", bytes[..bytes.len() / 2].to_vec())];
    for (name, content) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, content).unwrap();
        let out = janus(&["replay", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        assert!(text(&out.stderr).contains(name), "{name}: {}", text(&out.stderr));
    }
}

#[test]
fn ctrl_c_finishes_the_recording_and_the_report() {
    use std::io::BufRead;
    let dir = tempfile::tempdir().unwrap();
    let (rrd, report) = (dir.path().join("i.rrd"), dir.path().join("i.json"));
    // Two scenarios: the signal goes out once the second one's recording has been created, so it
    // lands as that scenario starts (before or during its map's billion cycles, about 5 s:
    // either way the scenario is interrupted; tests/executor.rs pins down "at the next sample").
    let mut child = Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(["validate", "scenarios/steady_wear.ron", "scenarios/fig4_low_wear.ron"])
        .args([
            "--models",
            "map,closed-form",
            "--rrd",
            rrd.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut printed = String::new();
    while !printed.contains("verdict:") {
        assert!(stdout.read_line(&mut printed).unwrap() > 0, "janus ended before a verdict: {printed}");
    }
    let second_started = dir.path().join("i-fig4_low_wear.rrd.partial");
    while !second_started.exists() {
        assert!(child.try_wait().unwrap().is_none(), "janus ended before the second scenario");
        std::thread::yield_now();
    }
    let sent = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(sent.success());
    std::io::Read::read_to_string(&mut stdout, &mut printed).unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{printed}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["scenarios"][0]["verdict"], "agree");
    assert_eq!(json["scenarios"][1]["verdict"], "interrupted");
    for (model, outcome) in json["scenarios"][1]["models"].as_object().unwrap() {
        assert_eq!(outcome["termination"], "interrupted", "{model}");
    }
    assert!(printed.contains("interrupted during fig4_low_wear"), "{printed}");
    let second = dir.path().join("i-fig4_low_wear.rrd");
    let replayed = janus(&["replay", second.to_str().unwrap()]);
    assert_eq!(replayed.status.code(), Some(130), "{}", text(&replayed.stderr));
}

#[test]
fn every_series_is_also_on_the_log_cycle_timeline() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("f.rrd");
    let scenario = dir.path().join("million.ron");
    let table1 =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/table1.ron")).unwrap();
    std::fs::write(&scenario, table1.replace("cycles: 100000", "cycles: 1000000")).unwrap();
    let out = janus(&[
        "validate",
        scenario.to_str().unwrap(),
        "--models",
        "map,closed-form",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let contents = read_contents(&rrd).unwrap();
    let log = &contents.log_series["plots/height_difference/map"];
    let cycles = &contents.series["plots/height_difference/map"];
    assert_eq!(log.len(), cycles.len());
    // 200 log10(cycle + 1): cycle 0 at 0, a million cycles at 1200.
    assert_eq!(log.first().unwrap().0, 0);
    assert_eq!(log.iter().map(|p| p.0).max(), Some(1200));
}

/// Every message of a recording, decoded by Rerun's own decoder.
fn messages(path: &Path) -> Vec<re_sdk::log::LogMsg> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    re_log_encoding::DecoderApp::decode_eager(file).unwrap().map(Result::unwrap).collect()
}

#[test]
fn the_layout_hides_every_plot_legend_and_keys_and_draws_each_model_in_its_own_colour() {
    use re_sdk::log::{Chunk, LogMsg};
    use re_sdk_types::archetypes::{Points2D, SeriesLines};
    use re_sdk_types::blueprint::archetypes::PlotLegend;
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("fast.rrd");
    let out = janus(&[
        "validate",
        "tests/fixtures/fast_wear.ron",
        "--models",
        "map,rapier,rapier-f32",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let messages = messages(&rrd);
    let activations: Vec<usize> = (0..messages.len())
        .filter(|&i| matches!(messages[i], LogMsg::BlueprintActivationCommand(_)))
        .collect();
    assert_eq!(activations.len(), 1, "one blueprint, activated once");
    let LogMsg::BlueprintActivationCommand(activation) = &messages[activations[0]] else { unreachable!() };
    // The blueprint store holds the views and their legends; the recording, the colours and key.
    let mut legends: Vec<(String, Vec<bool>)> = Vec::new();
    let mut views = std::collections::BTreeSet::new();
    let mut colours = std::collections::BTreeMap::new();
    let mut key: Vec<(String, u32)> = Vec::new();
    for (i, message) in messages.iter().enumerate() {
        let LogMsg::ArrowMsg(store, arrow) = message else { continue };
        let chunk = Chunk::from_arrow_msg(arrow).unwrap();
        let path = chunk.entity_path().to_string().trim_start_matches('/').to_string();
        if store.kind() == re_sdk::StoreKind::Blueprint {
            assert_eq!(
                store, &activation.blueprint_id,
                "{path}: every layout message in the activated blueprint"
            );
            assert!(i < activations[0], "{path}: sent before the activation");
            if let Some(view) = path.strip_suffix("/PlotLegend") {
                let visible = PlotLegend::descriptor_visible().component;
                legends.push((
                    view.to_string(),
                    chunk
                        .iter_slices::<bool>(visible)
                        .flat_map(|r| r.iter().collect::<Vec<bool>>())
                        .collect(),
                ));
            }
            if path.starts_with("view/") && path.matches('/').count() == 1 {
                views.insert(path);
            }
            continue;
        }
        let colour = SeriesLines::descriptor_colors().component;
        for row in chunk.iter_slices::<u32>(colour) {
            colours.insert(path.clone(), row.to_vec());
        }
        if path == "janus/models" {
            let labels = chunk.iter_slices::<String>(Points2D::descriptor_labels().component);
            let point_colours = chunk.iter_slices::<u32>(Points2D::descriptor_colors().component);
            for (labels, c) in labels.zip(point_colours) {
                key.extend(labels.iter().map(|l| l.to_string()).zip(c.iter().copied()));
            }
        }
    }
    // The pair's eight plotted series, a time-series view each, every legend hidden; the views are
    // those the layout names (the rig tabs, the verdict and the key besides).
    assert_eq!(legends.len(), 8, "{legends:?}");
    for (view, visible) in &legends {
        assert!(views.contains(view), "{view} is a view of the layout");
        assert_eq!(visible, &[false], "{view}");
    }
    let packed = |[r, g, b]: [u8; 3]| u32::from_be_bytes([r, g, b, 255]);
    let models = ["map", "rapier", "rapier-f32"];
    let expected_key: Vec<(String, u32)> =
        models.iter().map(|m| (m.to_string(), packed(janus::outcome::model_rgb(m)))).collect();
    assert_eq!(key, expected_key);
    for model in models {
        for series in ["height_a", "load_fraction_a", "wear_per_cycle_b"] {
            let path = format!("plots/{series}/{model}");
            assert_eq!(colours.get(&path), Some(&vec![packed(janus::outcome::model_rgb(model))]), "{path}");
        }
    }
    let distinct: std::collections::BTreeSet<u32> = key.iter().map(|(_, c)| *c).collect();
    assert_eq!(distinct.len(), models.len(), "a colour per model");
}
