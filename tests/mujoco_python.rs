//! MuJoCo through its Python bindings over the engine protocol (adapters/mujoco_adapter.py)
//! against the linked MuJoCo rig (src/mujoco_model): at MuJoCo 3.17.0 both are the same rig in the
//! same library, so every check must give the same value; that is the protocol's end-to-end test.
#![cfg(feature = "mujoco")]

use janus::mujoco_model::engine::MujocoRig;
use janus::mujoco_model::settings::MujocoExtras;
use janus::outcome::ModelId;
use janus::process_model::rig::{ExternalEngine, ProcessExtras, ProcessRig};
use janus::rig::conformance;
use janus::rig::settings::RigSettings;
use std::time::{Duration, Instant};

fn python_mujoco(version: &str) -> ProcessExtras {
    let root = env!("CARGO_MANIFEST_DIR");
    let python = format!("{root}/third_party/venv/mujoco-{version}/bin/python");
    assert!(
        std::path::Path::new(&python).exists(),
        "MuJoCo {version} for Python is not installed: run bash scripts/install-mujoco-python.sh {version}"
    );
    ProcessExtras::new(ExternalEngine::new(
        &format!("mujoco-py-{version}"),
        vec![python, format!("{root}/adapters/mujoco_adapter.py")],
        Some("mujoco".into()),
        Duration::from_secs(30),
    ))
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
    let python =
        conformance::run::<ProcessRig>(model, &settings, &python_mujoco("3.17.0")).expect("adapter runs");
    eprintln!("the routine through Python took {:.1} s", started.elapsed().as_secs_f64());
    assert_eq!(linked.len(), python.len());
    for (l, p) in linked.iter().zip(&python) {
        assert_eq!((l.case, l.passed()), (p.case, p.passed()), "case {} verdict", l.case);
        assert_eq!(l.checks.len(), p.checks.len(), "case {}", l.case);
        for (a, b) in l.checks.iter().zip(&p.checks) {
            assert_eq!(a.name, b.name);
            let (fa, fb) = (a.tolerance_used().unwrap_or(0.0), b.tolerance_used().unwrap_or(0.0));
            assert!(
                (fa - fb).abs() <= 1e-3,
                "{}: linked uses {fa:.6} of its tolerance, Python {fb:.6}",
                a.name
            );
        }
    }
}
