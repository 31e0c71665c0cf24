//! Long runs lose nothing: a real `janus sweep` killed mid-run (SIGTERM as Slurm sends at a time
//! limit, SIGKILL as the kernel or a power cut would) keeps its finished members, and `--resume`
//! ends with exactly the bytes of an uninterrupted run.

mod common;

use common::{janus, text};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const SWEEP: &str = "tests/fixtures/kill_sweep.ron";

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn journal(report: &Path) -> PathBuf {
    PathBuf::from(format!("{}.journal", report.display()))
}

/// `janus sweep SWEEP --jobs 1 --report REPORT --csv CSV`, started in the background.
fn start(report: &Path, csv: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(["sweep", SWEEP, "--jobs", "1", "--report", report.to_str().unwrap()])
        .args(["--csv", csv.to_str().unwrap()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("janus starts")
}

/// Waits until the journal holds at least `members` finished members (its header line aside).
fn wait_for_members(report: &Path, members: usize) {
    let started = Instant::now();
    loop {
        let lines = std::fs::read_to_string(journal(report)).map_or(0, |t| t.lines().count());
        if lines > members {
            return;
        }
        assert!(started.elapsed() < Duration::from_secs(60), "the journal never reached {members} members");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The uninterrupted run's report and CSV, and its exit status.
fn uninterrupted(dir: &Path) -> (Vec<u8>, Vec<u8>, i32) {
    let (report, csv) = (dir.join("whole.json"), dir.join("whole.csv"));
    let status = start(&report, &csv).wait().unwrap().code().unwrap();
    assert!(!journal(&report).exists(), "a finished run removes its journal");
    (read(&report), read(&csv), status)
}

fn resume(report: &Path, csv: &Path) -> i32 {
    let out = janus(&[
        "sweep",
        SWEEP,
        "--jobs",
        "1",
        "--resume",
        report.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    out.status.code().unwrap()
}

#[test]
fn a_sweep_stopped_by_sigterm_or_sighup_keeps_its_members_and_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, whole_csv, whole_status) = uninterrupted(dir.path());
    for signal in ["TERM", "HUP"] {
        stop_and_resume(dir.path(), signal, (&whole, &whole_csv, whole_status));
    }
}

fn stop_and_resume(dir: &Path, signal: &str, (whole, whole_csv, whole_status): (&[u8], &[u8], i32)) {
    let (report, csv) = (dir.join(format!("cut-{signal}.json")), dir.join(format!("cut-{signal}.csv")));
    let mut child = start(&report, &csv);
    wait_for_members(&report, 3);
    let killed =
        Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "SIG{signal} stops a sweep as Ctrl-C does: {status:?}");
    let cut = text(&read(&report));
    let finished = cut.lines().filter(|l| l.contains("\"index\"") && !l.contains("\"interrupted\"")).count();
    assert!((3..60).contains(&finished), "the report keeps the finished members: {finished}");
    assert!(journal(&report).exists(), "an interrupted run keeps its journal for --resume");

    assert_eq!(resume(&report, &csv), whole_status);
    assert_eq!(read(&report), whole, "the resumed report differs from the uninterrupted one");
    assert_eq!(read(&csv), whole_csv, "the resumed CSV differs from the uninterrupted one");
    assert!(!journal(&report).exists(), "the journal is removed once the report is whole");
}

#[test]
fn a_sweep_killed_outright_loses_only_the_members_in_flight_and_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, whole_csv, whole_status) = uninterrupted(dir.path());
    let (report, csv) = (dir.path().join("cut.json"), dir.path().join("cut.csv"));
    let mut child = start(&report, &csv);
    wait_for_members(&report, 5);
    child.kill().unwrap(); // SIGKILL: no handler runs, no report is written
    child.wait().unwrap();
    assert!(!report.exists(), "SIGKILL leaves no report, only the journal");
    let kept = std::fs::read_to_string(journal(&report)).unwrap().lines().count() - 1;
    assert!(kept >= 5, "the journal holds the members finished before the kill: {kept}");

    assert_eq!(resume(&report, &csv), whole_status);
    assert_eq!(read(&report), whole, "the resumed report differs from the uninterrupted one");
    assert_eq!(read(&csv), whole_csv);
}

#[test]
fn resume_refuses_a_report_of_another_sweep_and_a_fresh_run_refuses_an_unfinished_journal() {
    let dir = tempfile::tempdir().unwrap();
    let other = dir.path().join("other.json");
    let out = janus(&["sweep", "tests/fixtures/small_sweep.ron", "--report", other.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let before = read(&other);
    let out = janus(&["sweep", SWEEP, "--resume", other.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("another sweep run") && stderr.contains("sweep name"), "{stderr}");
    assert_eq!(read(&other), before, "a refused resume writes nothing");
    assert!(!journal(&other).exists());

    // Nothing to resume at all.
    let out = janus(&["sweep", SWEEP, "--resume", dir.path().join("none.json").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("nothing to resume"), "{}", text(&out.stderr));

    // A journal an unfinished run left is not overwritten by a fresh run of the same report.
    let cut = dir.path().join("cut.json");
    std::fs::write(journal(&cut), "{}\n").unwrap();
    let out = janus(&["sweep", SWEEP, "--report", cut.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains(&format!("--resume {}", cut.display())), "{}", text(&out.stderr));
    assert_eq!(std::fs::read_to_string(journal(&cut)).unwrap(), "{}\n");
}

#[test]
fn merge_names_the_members_a_cut_off_shard_did_not_finish() {
    let dir = tempfile::tempdir().unwrap();
    let shard = dir.path().join("shard-1.json");
    let out = janus(&[
        "sweep",
        "tests/fixtures/small_sweep.ron",
        "--shard",
        "1/2",
        "--report",
        shard.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let out =
        janus(&["merge", shard.to_str().unwrap(), "--report", dir.path().join("all.json").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    // Shard 2 of 2 holds the odd members.
    assert!(text(&out.stderr).contains("members 1, 3, 5, 7, 9, 11;"), "{}", text(&out.stderr));
}
