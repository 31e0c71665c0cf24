//! `janus sweep` and `janus merge`: members in the documented order, shards that merge into the
//! unsharded report byte for byte, refusals that name what is wrong and write nothing.

mod common;

use common::{janus, text};
use janus::study::Sweep;
use std::path::{Path, PathBuf};

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn sweep(dir: &Path, name: &str, extra: &[&str]) -> (i32, PathBuf, PathBuf) {
    let (report, csv) = (dir.join(format!("{name}.json")), dir.join(format!("{name}.csv")));
    let mut args = vec!["sweep", "tests/fixtures/small_sweep.ron", "--report", report.to_str().unwrap()];
    args.extend(["--csv", csv.to_str().unwrap()]);
    args.extend(extra);
    let out = janus(&args);
    (out.status.code().unwrap(), report, csv)
}

#[test]
fn the_grid_is_the_product_of_its_axes_with_the_first_varying_slowest() {
    let s = janus::study::load(Path::new("tests/fixtures/small_sweep.ron")).unwrap();
    assert_eq!(s.members.len(), 12);
    let at = |i: usize| (s.members[i].scenario.blocks[1].friction, s.members[i].scenario.blocks[0].friction);
    assert_eq!(at(0).0, 0.30);
    assert!((at(0).1 - 0.28).abs() < 1e-12, "friction_difference sets a = b - dmu: {:?}", at(0));
    assert_eq!(at(1).0, 0.30);
    assert!((at(3).0 - 0.45).abs() < 1e-12, "Range(0.3, 0.75, 4) steps by 0.15: {:?}", at(3));
    assert_eq!(at(11).0, 0.75, "both ends exactly");
    assert_eq!(s.members[5].scenario.name, "small-5");
    let regime_map = janus::study::load(Path::new("scenarios/regime_map.ron")).unwrap();
    assert_eq!(regime_map.members.len(), 243);
}

#[test]
fn three_shards_merge_into_exactly_the_unsharded_report_and_csv() {
    let dir = tempfile::tempdir().unwrap();
    let (status, whole, whole_csv) = sweep(dir.path(), "whole", &[]);
    assert_eq!(status, 0, "{}", String::from_utf8_lossy(&read(&whole)));
    let mut shards = Vec::new();
    for k in 1..=3 {
        let (status, report, _) = sweep(dir.path(), &format!("shard{k}"), &["--shard", &format!("{k}/3")]);
        assert_eq!(status, 0);
        assert!(text(&read(&report)).contains(&format!("\"shard\": \"{k}/3\"")));
        shards.push(report.to_str().unwrap().to_string());
    }
    let (merged, merged_csv) = (dir.path().join("merged.json"), dir.path().join("merged.csv"));
    // Shards in any order.
    let out = janus(&[
        "merge",
        &shards[2],
        &shards[0],
        &shards[1],
        "--report",
        merged.to_str().unwrap(),
        "--csv",
        merged_csv.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(read(&merged), read(&whole), "merged report differs from the unsharded one");
    assert_eq!(read(&merged_csv), read(&whole_csv), "merged CSV differs from the unsharded one");
}

#[test]
fn merge_refuses_missing_duplicate_and_foreign_reports_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let shard = |k: usize, n: usize| {
        let (status, report, _) = sweep(dir.path(), &format!("s{k}of{n}"), &["--shard", &format!("{k}/{n}")]);
        assert_eq!(status, 0);
        report.to_str().unwrap().to_string()
    };
    let (one, two) = (shard(1, 2), shard(2, 2));
    let merged = dir.path().join("merged.json");
    let merge = |reports: &[&str]| {
        let mut args = vec!["merge"];
        args.extend(reports);
        args.extend(["--report", merged.to_str().unwrap()]);
        janus(&args)
    };
    let missing = merge(&[&one]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(text(&missing.stderr).contains("6 of 12 members are missing"), "{}", text(&missing.stderr));
    let duplicate = merge(&[&one, &two, &one]);
    assert_eq!(duplicate.status.code(), Some(2));
    assert!(text(&duplicate.stderr).contains("appears in both"), "{}", text(&duplicate.stderr));
    // Another run: different models, so a different fingerprint.
    let other = dir.path().join("other.json");
    let out = janus(&[
        "sweep",
        "tests/fixtures/small_sweep.ron",
        "--models",
        "map",
        "--report",
        other.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "the map alone is refused before anything runs");
    let out = janus(&[
        "sweep",
        "tests/fixtures/small_samples.ron",
        "--shard",
        "1/2",
        "--report",
        other.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let foreign = merge(&[&one, other.to_str().unwrap()]);
    assert_eq!(foreign.status.code(), Some(2));
    assert!(text(&foreign.stderr).contains("different sweep runs"), "{}", text(&foreign.stderr));
    assert!(!merged.exists(), "a refused merge writes nothing");
}

#[test]
fn a_bad_parameter_path_or_member_is_refused_naming_file_line_path_and_member() {
    let base = std::fs::read_to_string("tests/fixtures/small_sweep.ron").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("r.json");
    let cases = [
        (base.replace("\"b.friction\"", "\"b.fricton\""), "\"b.fricton\" is not a parameter path"),
        (
            base.replace("List([0.02, 0.05, 0.10])", "List([])"),
            "axis friction_difference: the axis has no values",
        ),
        (
            base.replace("List([0.02, 0.05, 0.10])", "List([0.02, 1.5])"),
            "member 1 (b.friction = 0.3, friction_difference = 1.5)",
        ),
    ];
    for (text_of_file, expected) in cases {
        let file = dir.path().join("bad.ron");
        std::fs::write(&file, &text_of_file).unwrap();
        let out = janus(&["sweep", file.to_str().unwrap(), "--report", report.to_str().unwrap()]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(expected), "{expected:?} not in: {stderr}");
        assert!(stderr.contains("bad.ron"), "{stderr}");
        assert!(!report.exists() && out.stdout.is_empty(), "nothing may run or be written");
    }
    // The line is the axis's own line.
    let file = dir.path().join("bad.ron");
    std::fs::write(&file, base.replace("\"b.friction\"", "\"b.fricton\"")).unwrap();
    let out = janus(&["sweep", file.to_str().unwrap()]);
    assert!(text(&out.stderr).contains("bad.ron:15:"), "{}", text(&out.stderr));
}

#[test]
fn samples_are_reproducible_by_seed_and_independent_of_the_number_of_jobs() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, file: &Path, jobs: &str| {
        let report = dir.path().join(name);
        let out =
            janus(&["sweep", file.to_str().unwrap(), "--jobs", jobs, "--report", report.to_str().unwrap()]);
        assert!(matches!(out.status.code(), Some(0 | 1)), "{}", text(&out.stderr));
        read(&report)
    };
    let seed_1 = Path::new("tests/fixtures/small_samples.ron").to_path_buf();
    let seed_2 = dir.path().join("seed2.ron");
    std::fs::write(&seed_2, std::fs::read_to_string(&seed_1).unwrap().replace("seed: 1", "seed: 2")).unwrap();
    let (a, b) = (run("a.json", &seed_1, "2"), run("b.json", &seed_1, "1"));
    assert_eq!(a, b, "same seed, different --jobs: the same bytes");
    assert_ne!(a, run("c.json", &seed_2, "2"), "another seed gives other members");
    let parsed = Sweep::from_ron(&std::fs::read_to_string(&seed_1).unwrap(), "s").unwrap();
    let frictions: Vec<f64> = parsed.members.iter().map(|m| m.scenario.blocks[0].friction).collect();
    let mean = frictions.iter().sum::<f64>() / frictions.len() as f64;
    assert!(
        (mean - 0.95).abs() < 3.0 * 0.00475 / (20f64).sqrt() * 2.0,
        "Normal(0.95, 0.00475) draws: mean {mean}"
    );
}

#[test]
fn a_recorded_sweep_holds_every_members_trajectory_ending_at_its_reported_value() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("small.rrd");
    let (status, _, csv) = sweep(dir.path(), "small_sweep.ron", &["--rrd", rrd.to_str().unwrap()]);
    assert_eq!(status, 0);
    assert!(!dir.path().join("small.rrd.partial").exists());
    let contents = janus::record::replay::read_contents(&rrd).unwrap();
    let csv = String::from_utf8(read(&csv)).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = header.iter().position(|h| *h == "map.final_height_difference").unwrap();
    let mut members = 0;
    for line in lines {
        let row: Vec<&str> = line.split(',').collect();
        let index = row[0];
        let series = &contents.series[&format!("plots/height_difference/map/{index}")];
        let last = series.iter().max_by_key(|(cycle, _)| *cycle).unwrap().1;
        assert_eq!(last, row[column].parse::<f64>().unwrap(), "member {index}");
        assert!(contents.texts[&format!("members/{index}")].contains("b.friction = "), "member {index}");
        members += 1;
    }
    assert_eq!(members, 12);
}

/// small_sweep.ron on the Table 1 rig (Xs = 5e-4) with these mu_b values and dmu = 0.01, written
/// into `dir`.
fn near_criterion_sweep(dir: &Path, friction_b: &str) -> PathBuf {
    let file = dir.join("near.ron");
    let near = std::fs::read_to_string("tests/fixtures/small_sweep.ron")
        .unwrap()
        .replace("Range(from: 0.30, to: 0.75, steps: 4)", &format!("List({friction_b})"))
        .replace("List([0.02, 0.05, 0.10])", "List([0.01])")
        .replace("wear_rate: 1.0e-4", "wear_rate: 1.0e-5");
    std::fs::write(&file, near).unwrap();
    file
}

#[test]
fn members_whose_map_has_not_settled_are_unsettled_apart_from_disagreements_and_fail_the_gate() {
    // On the criterion (mu_b = 1/2) the approach is algebraic and 1e5 cycles settle nothing.
    let dir = tempfile::tempdir().unwrap();
    let file = near_criterion_sweep(dir.path(), "[0.30, 0.50]");
    let csv = dir.path().join("near.csv");
    let out = janus(&["sweep", file.to_str().unwrap(), "--csv", csv.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "an unsettled member fails the gate: {}", text(&out.stdout));
    assert!(text(&out.stdout).contains("verdict:        agree 1, unsettled 1"), "{}", text(&out.stdout));
    // The worst check is a settled member's: an unsettled one's compare against an unfinished map.
    assert!(text(&out.stdout).contains("worst check:    member 0:"), "{}", text(&out.stdout));
    let csv = text(&read(&csv));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(header.last(), Some(&"cycles_needed"));
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let verdict = header.iter().position(|c| *c == "verdict").unwrap();
    assert_eq!((rows[0][verdict], rows[1][verdict]), ("agree", "unsettled"));
    assert_eq!(rows[0].last(), Some(&""), "a settled member needs no more cycles");
    let needed: u64 = rows[1].last().unwrap().parse().expect("an estimate for the unsettled member");
    assert!(needed > 100_000, "it needs more than it ran: {needed}");
}

#[test]
fn settle_runs_an_unsettled_member_until_it_is_decided() {
    // mu_b = 0.48, dmu = 0.01 has not settled after 1e5 cycles; with --settle it is decided and
    // agrees. The fingerprint includes --settle: a report of the plain run cannot be resumed with it.
    let dir = tempfile::tempdir().unwrap();
    let file = near_criterion_sweep(dir.path(), "[0.48]");
    let report = dir.path().join("near.json");
    let plain = janus(&["sweep", file.to_str().unwrap(), "--report", report.to_str().unwrap()]);
    assert!(text(&plain.stdout).contains("unsettled 1"), "{}", text(&plain.stdout));
    let settled = janus(&["sweep", file.to_str().unwrap(), "--settle", "1000000000"]);
    assert_eq!(settled.status.code(), Some(0), "{}", text(&settled.stdout));
    assert!(text(&settled.stdout).contains("verdict:        agree 1"), "{}", text(&settled.stdout));
    let resumed = janus(&[
        "sweep",
        file.to_str().unwrap(),
        "--settle",
        "1000000000",
        "--resume",
        report.to_str().unwrap(),
    ]);
    assert_eq!(resumed.status.code(), Some(2), "{}", text(&resumed.stderr));
}

/// Pairs share the lanes' loop; N-block members (whose map is not the pair's) must not: a sweep
/// of them once ran their maps in the pair's lanes and read four pads as two.
#[test]
fn members_run_in_lanes_give_the_report_lines_of_members_run_alone() {
    for fixture in ["tests/fixtures/small_sweep.ron", "tests/fixtures/small_array_sweep.ron"] {
        members_in_a_sweep_give_the_report_lines_of_members_run_alone(fixture);
    }
}

fn members_in_a_sweep_give_the_report_lines_of_members_run_alone(fixture: &str) {
    use janus::compare::judge;
    use janus::execute::{run_models, StopFlag};
    use janus::observe::Unobserved;
    use janus::outcome::ModelId;
    use janus::study::run::{self, MemberResult};
    let sweep = janus::study::load(Path::new(fixture)).unwrap();
    let models = janus::cli::models::selection(&[ModelId::Map, ModelId::ClosedForm]).unwrap();
    let members: Vec<_> = sweep.members.iter().collect();
    for jobs in [1, 2, 3] {
        let together = run::run(&sweep, &members, &models, jobs, &StopFlag::new(), |_| {});
        assert_eq!(together.len(), members.len());
        for (r, m) in together.iter().zip(&sweep.members) {
            let loaded = janus::scenario::LoadedScenario {
                origin: format!("{} member {}", sweep.origin, m.index),
                scenario: m.scenario.clone(),
            };
            let alone = judge(&loaded, run_models(&m.scenario, &models, &mut Unobserved, &StopFlag::new()));
            let alone = MemberResult { member: m.clone(), result: alone };
            let line = janus::study::report::member_line;
            assert_eq!(line(r), line(&alone), "member {} with {jobs} jobs", m.index);
        }
    }
}

#[test]
fn sweeps_reach_every_block_drawn_independently_in_samples_and_alike_in_a_grid() {
    let base = r#"base: Scenario(
        name: "pads",
        rig: Rig(total_load: 1600.0, normal_stiffness: 100.0, lateral_stiffness: 10.0, stroke: 50.0,
                 contact_area: 100.0, wear_rate: 1.0e-5),
        blocks: [Block(friction: 0.90), Block(friction: 0.92), Block(friction: 0.94)],
        cycles: 1000,
    )"#;
    let samples = format!(
        "Sweep(name: \"s\", {base}, samples: Samples(count: 4, seed: 7, vary: [Vary(parameter: \"blocks[*].friction\", distribution: Normal(mean: 0.9, sd: 0.01))]))"
    );
    let s = Sweep::from_ron(&samples, "s.ron").unwrap();
    assert_eq!(s.parameter_paths, ["blocks[0].friction", "blocks[1].friction", "blocks[2].friction"]);
    let mu: Vec<f64> = s.members[0].scenario.blocks.iter().map(|b| b.friction).collect();
    assert!(mu[0] != mu[1] && mu[1] != mu[2], "each block drawn: {mu:?}");
    assert_eq!(
        Sweep::from_ron(&samples, "again").unwrap().members[3].scenario,
        s.members[3].scenario,
        "by seed"
    );
    let grid = format!(
        "Sweep(name: \"g\", {base}, grid: [Axis(parameter: \"block_count\", values: List([2, 8])), Axis(parameter: \"blocks[*].friction\", values: List([0.5]))])"
    );
    let g = Sweep::from_ron(&grid, "g.ron").unwrap();
    let shape: Vec<(usize, bool)> = g
        .members
        .iter()
        .map(|m| (m.scenario.blocks.len(), m.scenario.blocks.iter().all(|b| b.friction == 0.5)))
        .collect();
    assert_eq!(shape, [(2, true), (8, true)]);
}

/// An N-block sweep's CSV has each model's carrying set and every block's final load fraction,
/// as in its JSON report; its recording has every block's series per member.
#[test]
fn n_block_members_get_per_block_csv_columns_and_recorded_series() {
    let dir = tempfile::tempdir().unwrap();
    let (report, csv, rrd) = (dir.path().join("a.json"), dir.path().join("a.csv"), dir.path().join("a.rrd"));
    let out = janus(&[
        "sweep",
        "tests/fixtures/small_array_sweep.ron",
        "--report",
        report.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&read(&report)).unwrap();
    let csv = String::from_utf8(read(&csv)).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column =
        |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("{name}: {header:?}"));
    let contents = janus::record::replay::read_contents(&rrd).unwrap();
    let mut members = 0;
    for (line, member) in lines.zip(report["members"].as_array().unwrap()) {
        let row: Vec<&str> = line.split(',').collect();
        for model in ["map", "closed-form"] {
            let outcome = &member["models"][model];
            // Empty where the model has none (a closed form's zero wear gives only the bound).
            let carrying = outcome["carrying_blocks"].as_u64().map_or(String::new(), |n| n.to_string());
            assert_eq!(row[column(&format!("{model}.carrying_blocks"))], carrying, "{model}: {line}");
            for block in outcome["blocks"].as_array().into_iter().flatten() {
                let name = block["name"].as_str().unwrap();
                let cell = row[column(&format!("{model}.{name}.final_load_fraction"))];
                assert_eq!(cell.parse::<f64>().unwrap(), block["final_load_fraction"].as_f64().unwrap());
            }
        }
        let blocks = member["models"]["map"]["blocks"].as_array().unwrap().len();
        let index = member["index"].as_u64().unwrap();
        // Three-pad members have no fourth pad: its cells are empty.
        assert_eq!(row[column("map.d.final_load_fraction")].is_empty(), blocks == 3, "{line}");
        for name in ["a", "b", "c"] {
            assert!(contents.series.contains_key(&format!("plots/load_fraction/{name}/map/{index}")));
        }
        members += 1;
    }
    assert_eq!(members, 4);
}
