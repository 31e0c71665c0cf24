//! Scenario builders shared by the integration tests.
#![allow(dead_code)] // each test binary uses its own subset

use janus::execute::{execute, StopFlag};
use janus::observe::Unobserved;
use janus::outcome::ModelId;
use janus::scenario::{Block, Rig, Scenario, Tolerances};
use janus::trajectory::ModelRun;
use std::path::Path;
use std::process::{Command, Output};

pub mod rig;

/// Runs one model on the scenario through the executor, unobserved; panics on a failure.
pub fn run(model: ModelId, scenario: &Scenario) -> ModelRun {
    run_model(janus::cli::models::model(model).as_ref(), scenario)
}

/// The same for a model built by hand (an engine with faults injected, say).
pub fn run_model(model: &dyn janus::execute::Model, scenario: &Scenario) -> ModelRun {
    execute(model, scenario, &mut Unobserved, &StopFlag::new())
        .unwrap_or_else(|e| panic!("{} failed: {e}", model.id()))
}

/// A shipped scenario or test fixture by its path from the repository root.
pub fn scenario(relative_path: &str) -> janus::scenario::LoadedScenario {
    janus::scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(relative_path)).unwrap()
}

/// Runs the janus binary from the repository root.
pub fn janus(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("janus runs")
}

pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Paper Table 1 rig with the given friction pair; Xs = 5e-4.
pub fn table1(mu_a: f64, mu_b: f64, cycles: u64) -> Scenario {
    Scenario {
        name: "test".into(),
        description: String::new(),
        rig: Rig {
            total_load_n: 1000.0,
            normal_stiffness_n_per_mm: 100.0,
            lateral_stiffness_n_per_mm: 10.0,
            stroke_mm: 50.0,
            contact_area_mm2: 100.0,
            wear_rate_mm3_per_n_mm: 1e-5,
        },
        blocks: vec![block(mu_a), block(mu_b)],
        coupling: Default::default(),
        chain: None,
        cycles: cycles.into(),
        exact: true,
        tolerances: Tolerances::default(),
        simulation: Default::default(),
        rapier: Default::default(),
        avian: Default::default(),
        mujoco: Default::default(),
        pybullet: Default::default(),
        drake: Default::default(),
    }
}

pub fn block(friction: f64) -> Block {
    Block {
        name: None,
        position_mm: None,
        friction,
        normal_stiffness_n_per_mm: None,
        lateral_stiffness_n_per_mm: None,
        wear_rate_mm3_per_n_mm: None,
        height_offset_mm: 0.0,
        constrained: false,
    }
}

/// Sets the wear rate so that Xs = K kN L / A takes the given value.
pub fn with_wear_potential(mut s: Scenario, xs: f64) -> Scenario {
    s.rig.wear_rate_mm3_per_n_mm =
        xs * s.rig.contact_area_mm2 / (s.rig.normal_stiffness_n_per_mm * s.rig.stroke_mm);
    s
}

/// The processes janus (`pid`) started, by reading its threads' children from /proc.
fn children_of(pid: u32) -> Vec<u32> {
    let tasks = std::fs::read_dir(format!("/proc/{pid}/task")).expect("janus's threads");
    tasks
        .filter_map(|task| std::fs::read_to_string(task.ok()?.path().join("children")).ok())
        .flat_map(|list| list.split_whitespace().map(|p| p.parse().unwrap()).collect::<Vec<u32>>())
        .collect()
}

/// Runs janus with `args` from the repository root, waits until it has started its one adapter
/// and `after` more, and sends it SIGTERM (Slurm at a time limit, or Ctrl-C): its exit status, the
/// seconds from the signal to its exit, and the adapter's pid.
pub fn sigterm_once_its_adapter_runs(
    args: &[&str],
    after: std::time::Duration,
) -> (std::process::ExitStatus, f64, u32) {
    let mut janus = Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    let adapters = loop {
        let adapters = children_of(janus.id());
        if !adapters.is_empty() || started.elapsed().as_secs() > 30 {
            break adapters;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    assert_eq!(adapters.len(), 1, "janus runs one adapter");
    std::thread::sleep(after);
    rustix::process::kill_process(
        rustix::process::Pid::from_raw(janus.id() as i32).unwrap(),
        rustix::process::Signal::TERM,
    )
    .unwrap();
    let signalled = std::time::Instant::now();
    let status = janus.wait().unwrap();
    (status, signalled.elapsed().as_secs_f64(), adapters[0])
}
