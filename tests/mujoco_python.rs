//! MuJoCo through its Python bindings over the engine protocol (adapters/mujoco_adapter.py)
//! against the linked MuJoCo rig (src/mujoco_model): at MuJoCo 3.17.0 both are the same rig in the
//! same library, so every check must give the same value; that is the protocol's end-to-end test.
#![cfg(feature = "mujoco")]

use janus::mujoco_model::engine::MujocoRig;
use janus::mujoco_model::settings::MujocoExtras;
use janus::outcome::ModelId;
use janus::process_model::registry;
use janus::process_model::rig::{ProcessExtras, ProcessRig};
use janus::rig::conformance;
use janus::rig::settings::RigSettings;
use std::time::Instant;

mod common;
use common::sigterm_once_its_adapter_runs;

/// MuJoCo for Python as registered (`adapters/registry/mujoco-py-RELEASE.ron`): its model id and
/// its extras; fails with the install command when it is not installed.
fn python_mujoco(release: &str) -> (ModelId, ProcessExtras) {
    let name = format!("mujoco-py-{release}");
    let registered =
        registry::shipped().unwrap().into_iter().find(|r| r.name.as_str() == name).expect("registered");
    if let Some(why) = registered.not_installed() {
        panic!("{why}");
    }
    (registered.id(), ProcessExtras::new(registered.engine()))
}

/// The conformance routine (every case, `rig::conformance`) on MuJoCo 3.17.0 through Python and
/// on the linked MuJoCo 3.17.0: the same checks, each value within a thousandth of its tolerance
/// of the linked rig's (the bar: numbers differ only by what crossing the process boundary
/// does to them, which is nothing, since both sides send f64s as they are).
#[test]
fn mujoco_3_17_through_python_reproduces_the_linked_rig_on_the_conformance_routine() {
    let settings = RigSettings::default();
    let model = ModelId::Mujoco;
    let linked =
        conformance::run::<MujocoRig>(model, &settings, &MujocoExtras::default()).expect("linked rig runs");
    let started = Instant::now();
    let (python_model, python_mujoco) = python_mujoco("3.17");
    let python =
        conformance::run::<ProcessRig>(python_model, &settings, &python_mujoco).expect("adapter runs");
    eprintln!("the routine through Python took {:.1} s", started.elapsed().as_secs_f64());
    assert_eq!(linked.len(), python.len());
    for (l, p) in linked.iter().zip(&python) {
        assert_eq!((l.case, l.passed()), (p.case, p.passed()), "case {} verdict", l.case);
        assert_eq!(l.checks.len(), p.checks.len(), "case {}", l.case);
        for (a, b) in l.checks.iter().zip(&p.checks) {
            let case_check =
                |name: &str, model: ModelId| name.strip_prefix(&format!("{model}.")).map(String::from);
            assert_eq!(
                case_check(&a.name, model),
                case_check(&b.name, python_model),
                "{} against {}",
                a.name,
                b.name
            );
            let (fa, fb) = (a.tolerance_used().unwrap_or(0.0), b.tolerance_used().unwrap_or(0.0));
            assert!(
                (fa - fb).abs() <= 1e-3,
                "{}: linked uses {fa:.6} of its tolerance, Python {fb:.6}",
                a.name
            );
        }
    }
}

/// MuJoCo 4.2.0 through Python is its own release: it must pass every case of the routine on its
/// own (measured 2026-12-25: the same worst fraction per case as 3.17.0, docs/conformance.md).
#[test]
fn mujoco_4_2_through_python_passes_every_case_of_the_conformance_routine() {
    let (model, mujoco) = python_mujoco("4.2");
    let cases =
        conformance::run::<ProcessRig>(model, &RigSettings::default(), &mujoco).expect("adapter runs");
    for case in &cases {
        assert!(case.passed(), "case {} fails on MuJoCo 4.2.0: {:?}", case.case, case.checks);
    }
}

/// SIGTERM (Slurm at a time limit) in the middle of a run on an external engine: janus stops
/// within seconds with exit 130, and the adapter it started is gone with it.
#[test]
fn sigterm_during_an_external_engines_run_stops_janus_and_its_adapter() {
    python_mujoco("3.17");
    let args = ["validate", "scenarios/table1.ron", "--models", "map,mujoco-py-3.17"];
    // Two seconds after the adapter started janus is well into its first strokes.
    let (status, took, adapter) = sigterm_once_its_adapter_runs(&args, std::time::Duration::from_secs(2));
    assert_eq!(status.code(), Some(130), "stopped by SIGTERM");
    assert!(took < 5.0, "stopped in {took:.1} s");
    std::thread::sleep(std::time::Duration::from_millis(200));
    let state = std::fs::read_to_string(format!("/proc/{adapter}/stat")).unwrap_or_default();
    assert!(state.is_empty(), "the adapter {adapter} outlived janus: {state}");
}
