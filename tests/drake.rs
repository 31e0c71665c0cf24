//! Drake through pydrake over the engine protocol (adapters/drake_adapter.py): one engine per
//! discrete contact approximation, `drake-lagged`, `drake-sap`, `drake-similar`. Needs
//! `bash scripts/install-drake.sh`, so it is ignored by plain `cargo test`; .ci/run installs Drake
//! and runs it with the other ignored tests. The findings are docs/engine-findings.md, "Drake".

use janus::outcome::Check;
use janus::process_model::registry::{self, Registered};
use janus::process_model::rig::{ProcessExtras, ProcessRig};
use janus::rapier_model::engine_f64::RapierRig;
use janus::rig::conformance;
use janus::rig::self_check;
use janus::rig::settings::RigSettings;
use janus::scenario::Scenario;
use serde_json::json;
use std::time::Instant;

mod common;
use common::rig::{contact_losses, value};

/// The three approximations janus registers, as engines.
const APPROXIMATIONS: [&str; 3] = ["drake-lagged", "drake-sap", "drake-similar"];

/// The registered Drake engine `name`; panics with the install command if it is not installed.
fn drake(name: &str) -> Registered {
    let drake =
        registry::shipped().unwrap().into_iter().find(|r| r.name.as_str() == name).expect("registered");
    if let Some(why) = drake.not_installed() {
        panic!("{why}");
    }
    drake
}

/// Engine `name` run with a scenario's `drake:` settings (JSON, unset keys absent).
fn with_settings(name: &str, settings: serde_json::Value) -> ProcessExtras {
    ProcessExtras { settings, ..ProcessExtras::new(drake(name).engine()) }
}

/// Table 1's self-check on engine `name` with `settings`: the first-stroke slips, the 1 mm split,
/// the creep of block b sticking under the whole load.
fn table1_checks(name: &str, settings: serde_json::Value) -> Vec<Check> {
    self_check::run::<ProcessRig>(drake(name).id(), &RigSettings::default(), &with_settings(name, settings))
        .expect("the rig runs")
}

/// The routine's cases every approximation fails at its defaults: those with a block that should
/// stick, or whose slip ends in a stick, for a sticking block creeps (Drake 1, docs/engine-findings.md).
const FAILING_CASES: [&str; 4] = ["first_stroke_slip", "chain_forces", "no_creep", "slip_over_worn_strokes"];

/// Every approximation runs the whole routine, and fails exactly the cases Drake 1 explains: a
/// case that starts passing (a fix in Drake, or in the adapter) or one that starts failing fails
/// this test, which names it.
#[test]
#[ignore = "needs Drake: bash scripts/install-drake.sh, then cargo test --test drake -- --ignored"]
fn each_approximation_fails_only_the_cases_a_creeping_block_fails() {
    for name in APPROXIMATIONS {
        let drake = drake(name);
        let cases = conformance::run::<ProcessRig>(
            drake.id(),
            &RigSettings::default(),
            &ProcessExtras::new(drake.engine()),
        )
        .expect("the adapter runs the routine");
        let failing: Vec<&str> =
            cases.iter().filter(|c| !c.passed_or_unsupported()).map(|c| c.case).collect();
        assert_eq!(failing, FAILING_CASES, "{name}: the cases that fail");
    }
}

/// Drake 1: the SAP solver behind the approximations regularises friction, so a contact that
/// should stick slips at a speed in proportion to the time step. Table 1's block b under the whole
/// load (mu FT = 900 N against kL L = 500 N) creeps past ten times the rig's tolerance (1e-4 of the
/// stroke, 5e-3 mm) at four Drake steps per rig step on every approximation, and at one step four
/// times as far. Drake's documented knob for
/// that regularisation, the stiction tolerance, moves nothing from 1e-8 to 1 mm/s.
#[test]
#[ignore = "needs Drake: bash scripts/install-drake.sh, then cargo test --test drake -- --ignored"]
fn a_sticking_block_creeps_in_proportion_to_the_time_step() {
    let tolerance_mm = self_check::CREEP_TOLERANCE * Scenario::table1().rig.stroke_mm;
    for name in APPROXIMATIONS {
        let creep = |substeps: u32| {
            value(&table1_checks(name, json!({"substeps": substeps})), "sticking_block_creep_mm").abs()
        };
        let (one, four) = (creep(1), creep(4));
        assert!(four > 10.0 * tolerance_mm, "{name}: at 4 substeps the creep is {four:.3e} mm");
        assert!(
            (3.5..=4.5).contains(&(one / four)),
            "{name}: creep {one:.3e} mm at 1 substep, {four:.3e} at 4"
        );
        for stiction in [1e-8, 1.0] {
            let settings = json!({"stiction_tolerance_mm_per_s": stiction});
            let creep = value(&table1_checks(name, settings), "sticking_block_creep_mm").abs();
            assert!(
                (creep / one - 1.0).abs() < 1e-2,
                "{name}: creep {creep:.3e} mm at stiction {stiction:e} mm/s"
            );
        }
    }
}

/// Drake 2: at one Drake step per rig step kSap and kSimilar lose a lightly loaded sliding block
/// from the slider for steps at a time, and kLagged does not: Drake documents that kSap and
/// kSimilar "glide" in sliding contact, an artifact of the order of the time step, and at four
/// steps per rig step they keep the contact too. Table 1's pair worn 9 mm apart, block a sliding
/// under 50 N: its steps without contact over a stroke of 1000.
#[test]
#[ignore = "needs Drake: bash scripts/install-drake.sh, then cargo test --test drake -- --ignored"]
fn sap_and_similar_lose_a_light_sliding_block_at_one_step_and_lagged_does_not() {
    let lost = |name: &str, substeps: u32| {
        contact_losses::<ProcessRig>(&with_settings(name, json!({"substeps": substeps})), 9.0).0
    };
    assert_eq!(lost("drake-lagged", 1), 0, "kLagged keeps the contact");
    for name in ["drake-sap", "drake-similar"] {
        let (one, four) = (lost(name, 1), lost(name, 4));
        assert!(one > 100, "{name}: {one} steps of 1000 without contact at one step");
        assert_eq!(four, 0, "{name}: {four} steps without contact at four steps per rig step");
    }
}

/// Drake 3: on kLagged and kSimilar, array8_heavy's rig fails before its first cycle: one of its
/// eight blocks goes through the slider. In a probe of its rig (eight 120 mm blocks, 500 N each,
/// the other forces off) the blocks whose contact begins after the first Drake step settle 1.17 mm
/// deep under 500 N, against 1.27e-3 mm for those in contact from the start (the contact's 3.95e5
/// N/mm); kSap's do not. The cause is not traced.
#[test]
#[ignore = "needs Drake: bash scripts/install-drake.sh, then cargo test --test drake -- --ignored"]
fn on_lagged_and_similar_a_block_of_array8_heavy_goes_through_the_slider() {
    for name in ["drake-lagged", "drake-similar"] {
        let out =
            common::janus(&["validate", "scenarios/array8_heavy.ron", "--models", &format!("map,{name}")]);
        let stdout = common::text(&out.stdout);
        assert_eq!(out.status.code(), Some(3), "{name}: {stdout}");
        assert!(
            stdout.contains(&format!("{name} failed at cycle 0: block d fell through the slider")),
            "{stdout}"
        );
    }
}

/// What each of Drake's settings does to the rig, per approximation: Table 1's first-stroke slips'
/// worst relative error against Eq. 7, block a's load worn 1 mm apart against Eq. 5's 450 N, the
/// creep of block b sticking under the whole load, and the pair worn 4, 7 and 9 mm apart (block a
/// sliding under 300, 150 and 50 N): the rig steps of a stroke without contact and the
/// stroke-mean load against rapier's. A measurement, not a check:
/// `cargo test --test drake -- --ignored --nocapture settings_table` (docs/drake-settings.md).
#[test]
#[ignore]
fn settings_table() {
    let differences_mm = [4.0, 7.0, 9.0];
    let rapier_loads: Vec<f64> =
        differences_mm.iter().map(|&d| contact_losses::<RapierRig>(&Default::default(), d).1).collect();
    let rows: Vec<(&str, serde_json::Value)> = vec![
        ("defaults", json!({})),
        ("substeps 2", json!({"substeps": 2})),
        ("substeps 4", json!({"substeps": 4})),
        ("substeps 8", json!({"substeps": 8})),
        ("dissipation 2.5e-3 s/mm (1/10)", json!({"dissipation_s_per_mm": 2.5e-3})),
        ("dissipation 0.25 s/mm (x10)", json!({"dissipation_s_per_mm": 0.25})),
        ("relaxation time 3.2e-4 s (x10)", json!({"relaxation_time_s": 3.2e-4})),
        ("stiction tolerance 1e-8 mm/s", json!({"stiction_tolerance_mm_per_s": 1e-8})),
        ("stiction tolerance 1 mm/s", json!({"stiction_tolerance_mm_per_s": 1.0})),
        ("near-rigid threshold 0 (off)", json!({"near_rigid_threshold": 0.0})),
        ("near-rigid threshold 1 (Drake's)", json!({"near_rigid_threshold": 1.0})),
        // k = E A / H for a compliant box (A = 100 mm^2, H = 5 mm, half its smallest side): the
        // modulus of the point contact's stiffness m (2 pi 1e4 Hz)^2 = 3.948e5 N/mm.
        ("hydroelastic, E = 1.974e4 N/mm^2", json!({"hydroelastic_modulus_n_per_mm2": 1.974e4})),
    ];
    println!("| engine | settings | slips: worst error | split a at 1 mm (N) | creep (mm) | 4 / 7 / 9 mm: steps without contact, load against rapier | Table 1 checks (s) |");
    println!("|---|---|---|---|---|---|---|");
    for name in APPROXIMATIONS {
        for (label, settings) in &rows {
            let started = Instant::now();
            let checks = match self_check::run::<ProcessRig>(
                drake(name).id(),
                &RigSettings::default(),
                &with_settings(name, settings.clone()),
            ) {
                Ok(checks) => checks,
                Err(failure) => {
                    println!(
                        "| {name} | {label} | rig failed: {} | | | | |",
                        failure.to_string().lines().next().unwrap_or("")
                    );
                    continue;
                }
            };
            let seconds = started.elapsed().as_secs_f64();
            let slip_error = [(0.40, 30.0), (0.90, 5.0), (0.95, 2.5)]
                .iter()
                .map(|(mu, eq7)| {
                    (value(&checks, &format!("first_stroke_slip_mm_mu_{mu:.2}")) / eq7 - 1.0).abs()
                })
                .fold(0.0, f64::max);
            let chatter: Vec<String> = differences_mm
                .iter()
                .zip(&rapier_loads)
                .map(|(&d, rapier_n)| {
                    let (lost, load_n) =
                        contact_losses::<ProcessRig>(&with_settings(name, settings.clone()), d);
                    format!("{lost}, {:+.2} %", 100.0 * (load_n / rapier_n - 1.0))
                })
                .collect();
            println!(
                "| {name} | {label} | {slip_error:.2e} | {:.3} | {:.2e} | {} | {seconds:.1} |",
                value(&checks, "load_split_n_a_at_1mm"),
                value(&checks, "sticking_block_creep_mm"),
                chatter.join(" / "),
            );
        }
    }
}
