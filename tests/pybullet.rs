//! Bullet through PyBullet over the engine protocol (adapters/pybullet_adapter.py, engine
//! `pybullet`): its rig passes the conformance routine, every case. Needs
//! `bash scripts/install-pybullet.sh`, so it is ignored by plain `cargo test`; .ci/run installs
//! PyBullet and runs it with the other ignored tests.

use janus::process_model::registry;
use janus::process_model::rig::{ProcessExtras, ProcessRig};
use janus::rig::conformance;
use janus::rig::settings::RigSettings;

#[test]
#[ignore = "needs PyBullet: bash scripts/install-pybullet.sh, then cargo test --test pybullet -- --ignored"]
fn pybullet_passes_every_case_of_the_conformance_routine() {
    let pybullet =
        registry::shipped().unwrap().into_iter().find(|r| r.name.as_str() == "pybullet").expect("registered");
    if let Some(why) = pybullet.not_installed() {
        panic!("{why}");
    }
    let cases = conformance::run::<ProcessRig>(
        pybullet.id(),
        &RigSettings::default(),
        &ProcessExtras::new(pybullet.engine()),
    )
    .expect("the adapter runs the routine");
    for case in &cases {
        let failed: Vec<String> = case.checks.iter().filter(|c| !c.pass).map(|c| format!("{c:?}")).collect();
        assert!(case.passed(), "case {} fails: {failed:?}", case.case);
    }
}
