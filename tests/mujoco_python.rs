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
