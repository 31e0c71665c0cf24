//! Bullet through PyBullet over the engine protocol (adapters/pybullet_adapter.py, engine
//! `pybullet`): its rig passes the conformance routine, every case. Needs
//! `bash scripts/install-pybullet.sh`, so it is ignored by plain `cargo test`; .ci/run installs
//! PyBullet and runs it with the other ignored tests.

use janus::outcome::Check;
use janus::process_model::registry::{self, Registered};
use janus::process_model::rig::{ProcessExtras, ProcessRig};
use janus::rapier_model::engine_f64::RapierRig;
use janus::rig::conformance::{self, CaseResult};
use janus::rig::self_check;
use janus::rig::settings::RigSettings;
use serde_json::json;
use std::time::Instant;

mod common;
use common::rig::{contact_losses, value};

/// The registered `pybullet` engine; panics with the install command if it is not installed.
fn pybullet() -> Registered {
    let pybullet =
        registry::shipped().unwrap().into_iter().find(|r| r.name.as_str() == "pybullet").expect("registered");
    if let Some(why) = pybullet.not_installed() {
        panic!("{why}");
    }
    pybullet
}

/// The adapter run with a scenario's `pybullet:` settings (JSON, unset keys absent).
fn with_settings(settings: serde_json::Value) -> ProcessExtras {
    ProcessExtras { settings, ..ProcessExtras::new(pybullet().engine()) }
}

#[test]
#[ignore = "needs PyBullet: bash scripts/install-pybullet.sh, then cargo test --test pybullet -- --ignored"]
fn pybullet_passes_every_case_of_the_conformance_routine() {
    let pybullet = pybullet();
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

/// Every check of the routine's cases.
fn checks(cases: &[CaseResult]) -> impl Iterator<Item = &Check> {
    cases.iter().flat_map(|c| &c.checks)
}

/// What each of Bullet's settings does to the rig: per row the conformance routine's values (the
/// first-stroke slips' worst relative error against Eq. 7, block a's load worn 1 mm apart against
/// Eq. 5's 450 N, the worst creep of a block that should stick, the worst case as a fraction of its
/// tolerance) and Table 1's pair worn 9 mm apart (block a slipping under 50 N): the rig steps of a
/// stroke without contact and its stroke-mean load against rapier's. A measurement, not a check:
/// `cargo test --test pybullet -- --ignored --nocapture settings_table` (docs/pybullet-settings.md).
#[test]
#[ignore]
fn settings_table() {
    // The rig's contacts at 1e4 Hz and 1e3 Hz on a 0.1 kg block, critically damped, as Bullet's
    // stiffness k = m w^2 [N/mm] and damping c = 2 m w [N s/mm] (m in t).
    let soft = |hz: f64| {
        let (m, w) = (1e-4, 2.0 * std::f64::consts::PI * hz);
        json!({"contact_stiffness": m * w * w, "contact_damping": 2.0 * m * w})
    };
    let rows = [
        ("**defaults: 1 substep, 10 iterations, ERP 0.08 / 0.2, cone**", json!({})),
        ("solver_iterations 5", json!({"solver_iterations": 5})),
        ("solver_iterations 50 (PyBullet's default)", json!({"solver_iterations": 50})),
        ("solver_iterations 200", json!({"solver_iterations": 200})),
        ("contact_erp 0.01", json!({"contact_erp": 0.01})),
        ("contact_erp 0.2", json!({"contact_erp": 0.2})),
        ("contact_erp 0.8", json!({"contact_erp": 0.8})),
        ("friction_erp 0.01", json!({"friction_erp": 0.01})),
        ("friction_erp 0.8", json!({"friction_erp": 0.8})),
        ("cone_friction false", json!({"cone_friction": false})),
        ("substeps 2", json!({"substeps": 2})),
        ("substeps 4", json!({"substeps": 4})),
        ("soft contact 1e4 Hz", soft(1e4)),
        ("soft contact 1e3 Hz", soft(1e3)),
        ("soft contact 1e3 Hz, 50 iterations", {
            let mut settings = soft(1e3);
            settings["solver_iterations"] = json!(50);
            settings
        }),
    ];
    let (_, rapier_load_n) = contact_losses::<RapierRig>(&Default::default(), 9.0);
    println!("| settings | slips: worst error | split a at 1 mm (N) | worst creep (mm) | worst case | 9 mm: steps without contact, load | routine (s) |");
    println!("|---|---|---|---|---|---|---|");
    for (label, settings) in rows {
        let extras = with_settings(settings);
        let started = Instant::now();
        let cases = match conformance::run::<ProcessRig>(pybullet().id(), &RigSettings::default(), &extras) {
            Ok(cases) => cases,
            Err(failure) => {
                println!("| {label} | rig failed: {failure} | | | | | |");
                continue;
            }
        };
        let seconds = started.elapsed().as_secs_f64();
        let slip_error = [(0.40, 30.0), (0.90, 5.0), (0.95, 2.5)]
            .iter()
            .map(|(mu, eq7)| {
                (value(checks(&cases), &format!("first_stroke_slip_mm_mu_{mu:.2}")) / eq7 - 1.0).abs()
            })
            .fold(0.0, f64::max);
        let creep = ["", "_p1", "_p2", "_p3", "_p4"]
            .iter()
            .map(|p| value(checks(&cases), &format!("no_creep.sticking_block_creep_mm{p}")).abs())
            .fold(0.0, f64::max);
        let worst = cases.iter().max_by(|a, b| a.worst_fraction().total_cmp(&b.worst_fraction())).unwrap();
        let (lost, load_n) = contact_losses::<ProcessRig>(&extras, 9.0);
        println!(
            "| {label} | {slip_error:.1e} | {:.4} | {creep:.1e} | {} {:.3} | {lost}, {:+.3} % | {seconds:.1} |",
            value(checks(&cases), "load_split_rigid.load_split_n_a_at_1mm"),
            worst.case,
            worst.worst_fraction(),
            100.0 * (load_n / rapier_load_n - 1.0),
        );
    }
}

/// PyBullet 1: Bullet's contacts are rigid, and a penetration is pushed out by `contact_erp` of it
/// per step (Baumgarte). After a height change the rig settles for 150 steps: at the default 0.08
/// they leave 0.92^150 = 4e-6 of a penetration, and every split is exact; at 0.01 they leave
/// 0.99^150 = 22 %. Measured at 0.01: the pair worn 1 mm apart after its first stroke gives block a
/// 447.28 N (Eq. 5: 450), and block a grown back by 1 mm into the slider (the routine's
/// `height_change_in_full`, worn 2 mm, then 1 mm) misses by 24.8 times its tolerance.
#[test]
#[ignore = "needs PyBullet: bash scripts/install-pybullet.sh, then cargo test --test pybullet -- --ignored"]
fn a_slow_contact_erp_leaves_a_penetration_after_a_height_change() {
    let cases = conformance::run::<ProcessRig>(
        pybullet().id(),
        &RigSettings::default(),
        &with_settings(json!({"contact_erp": 0.01})),
    )
    .expect("the adapter runs the routine");
    let worn_1mm = value(checks(&cases), "load_split_rigid.load_split_n_a_at_1mm");
    let grown_back = value(checks(&cases), "load_n_a_at_1mm_step_2");
    println!("block a: {worn_1mm} N worn 1 mm apart, {grown_back} N grown back to 1 mm (Eq. 5: 450 N)");
    assert!((worn_1mm / 450.0 - 1.0).abs() > 1e-3, "the split is right: {worn_1mm} N");
    assert!((grown_back / 450.0 - 1.0).abs() > 1e-2, "block a grown back got its share: {grown_back} N");
}

/// PyBullet 2: Bullet's soft contact (`contactStiffness`, `contactDamping`) is not a spring in
/// series with the normal spring, and what it does depends on the solver's iterations. Set to the
/// rig's contact at 1e3 Hz (k = m w^2 = 3948 N/mm, critically damped), a spring of that stiffness
/// would move the 1 mm split from 450 to 451.24 N. Measured: at 10 iterations 450.03 N and slips
/// exact to 1e-11, as the rigid contact; at 50 (PyBullet's default) 450.31 N and the first-stroke
/// slip at mu 0.95 8.6 % off.
#[test]
#[ignore = "needs PyBullet: bash scripts/install-pybullet.sh, then cargo test --test pybullet -- --ignored"]
fn bullets_soft_contact_is_not_a_spring_in_series_and_depends_on_the_iterations() {
    let (m_t, w) = (1e-4, 2.0 * std::f64::consts::PI * 1e3);
    let (k_n_per_mm, c) = (m_t * w * w, 2.0 * m_t * w);
    // Table 1's kN = 100 N/mm in series with k: block a's share worn 1 mm apart, 500 - k_e / 2.
    let in_series_n = 500.0 - 0.5 / (1.0 / 100.0 + 1.0 / k_n_per_mm);
    let at = |iterations: u32| {
        let settings =
            json!({"contact_stiffness": k_n_per_mm, "contact_damping": c, "solver_iterations": iterations});
        let checks =
            self_check::run::<ProcessRig>(pybullet().id(), &RigSettings::default(), &with_settings(settings))
                .expect("the adapter runs the self-checks");
        let slip_error = (value(&checks, "first_stroke_slip_mm_mu_0.95") / 2.5 - 1.0).abs();
        let split_n = value(&checks, "load_split_n_a_at_1mm");
        println!("{iterations} iterations: split a {split_n} N (in series: {in_series_n} N), slip at mu 0.95 {slip_error:.2e} off");
        (split_n, slip_error)
    };
    let (split_10, slip_error_10) = at(10);
    let (split_50, slip_error_50) = at(50);
    assert!(
        in_series_n - split_10.max(split_50) > 0.5,
        "a spring in series after all: {split_10}, {split_50} N"
    );
    assert!(
        slip_error_10 < 1e-6 && slip_error_50 > 1e-2,
        "iterations do not matter: {slip_error_10}, {slip_error_50}"
    );
    assert!(split_50 - split_10 > 0.1, "iterations do not move the split: {split_10}, {split_50} N");
}

/// An adapter that supports less (its handshake lists no capability: PyBullet's, restricted,
/// `tests/fixtures/pybullet_rigid_only.py`): `janus conformance` marks the four cases that need a
/// tilting platen, a chain or a held block `unsupported`, says why, runs and passes the other six,
/// and exits 0, as it does on the scenario it can run.
#[test]
#[ignore = "needs PyBullet: bash scripts/install-pybullet.sh, then cargo test --test pybullet -- --ignored"]
fn conformance_runs_the_cases_an_adapter_supports_and_marks_the_others_unsupported() {
    let python = pybullet().adapter().command[0].clone();
    let engine = format!("rigid-only={python} tests/fixtures/pybullet_rigid_only.py");
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("conformance.json");
    let out = common::janus(&[
        "conformance",
        "--engine",
        &engine,
        "scenarios/steady_wear.ron",
        "--markdown",
        "--report",
        report.to_str().unwrap(),
    ]);
    let stdout = common::text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", common::text(&out.stderr));
    let cell = |case: &str| {
        let row = stdout
            .lines()
            .find(|l| l.starts_with(&format!("| {case} |")))
            .unwrap_or_else(|| panic!("{stdout}"));
        row.split('|').nth(2).unwrap().trim().to_string()
    };
    for case in ["load_split_tilting", "tilting_moment_balance", "chain_forces", "held_block"] {
        assert_eq!(cell(case), "unsupported", "{stdout}");
    }
    for case in [
        "first_stroke_slip",
        "load_split_rigid",
        "no_creep",
        "height_change_in_full",
        "stroke_load_balance",
        "slip_over_worn_strokes",
    ] {
        assert!(cell(case).starts_with("pass "), "{case}: {stdout}");
    }
    assert!(
        stdout.contains("chain_forces not run: engine rigid-only: its adapter does not support chain"),
        "{stdout}"
    );
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let cases = report["engines"][0]["cases"].as_array().unwrap();
    let held = cases.iter().find(|c| c["case"] == "held_block").unwrap();
    assert!(held["unsupported"].as_str().unwrap().contains("held_block"), "{held}");
    assert!(cases.iter().find(|c| c["case"] == "no_creep").unwrap().get("unsupported").is_none());
}
