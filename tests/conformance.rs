//! The conformance routine (`rig::conformance`) on every engine built in, and on wrong rigs that
//! must fail it: a contact solver that gives every contact FT/N, and a platen that does not tilt.

use janus::analytic::array::{BlockArray, Platen};
use janus::outcome::ModelId;
use janus::rapier_model::engine_f64;
use janus::rig::conformance::{self, CaseResult, CASES};
use janus::rig::contract::{BlockMotion, EngineRig, RigFailure, RigRecord};
use janus::rig::faults::EngineFaults;
use janus::rig::settings::RigSettings;

fn failed(results: &[CaseResult]) -> Vec<&'static str> {
    results.iter().filter(|r| !r.passed()).map(|r| r.case).collect()
}

/// The cases engine rig `R` fails with `faults` injected, at the default settings.
fn failed_with<R: EngineRig>(model: ModelId, faults: EngineFaults) -> Vec<&'static str>
where
    R::Extras: Default,
{
    let settings = RigSettings { faults, ..RigSettings::default() };
    failed(&conformance::run::<R>(model, &settings, &Default::default()).unwrap())
}

/// Every engine built in passes every case, each case with checks (the one suite run on every
/// engine: a new engine in the registry is in this test).
#[test]
fn every_engine_built_in_conforms() {
    let engines = janus::cli::models::engines();
    assert!(engines.contains(&ModelId::Rapier) && engines.contains(&ModelId::RapierF32));
    #[cfg(feature = "avian")]
    assert!(engines.contains(&ModelId::Avian));
    for model in engines {
        let results = janus::cli::models::conformance(model).expect("an engine").unwrap();
        assert_eq!(results.iter().map(|r| r.case).collect::<Vec<_>>(), CASES.map(|c| c.0), "{model}");
        for r in &results {
            assert!(
                r.passed(),
                "{model} fails {}: {:#?}",
                r.case,
                r.checks.iter().filter(|c| !c.pass).collect::<Vec<_>>()
            );
            assert!(r.checks.iter().all(|c| c.name.starts_with(&format!("{model}.conformance.{}.", r.case))));
        }
    }
}

/// avian's `total_normal_impulse` reads twice the load (docs/engine-findings.md, avian 1): a rig
/// that took its loads from it fails the routine on its own, with no case written for the defect.
#[cfg(feature = "avian")]
#[test]
fn avian_loads_from_its_total_normal_impulse_fail_every_load_case() {
    let failed = failed_with::<janus::avian_model::engine::AvianRig>(
        ModelId::Avian,
        EngineFaults { load_from_total_normal_impulse: true, ..EngineFaults::default() },
    );
    for case in ["load_split_rigid", "load_split_tilting", "chain_forces", "height_change_in_full"] {
        assert!(failed.contains(&case), "{case} passed: failed only {failed:?}");
    }
}

/// avian lets a block at the friction limit slide back once it stands far from the slider's
/// origin (docs/engine-findings.md, avian 5): the rig that left each block where it slipped, as
/// avian's did before the workaround, fails the worn-strokes case and that case alone, while the
/// first-stroke case still passes.
#[cfg(feature = "avian")]
#[test]
fn avian_blocks_left_behind_where_they_slipped_fail_the_worn_strokes_case_only() {
    let failed = failed_with::<janus::avian_model::engine::AvianRig>(
        ModelId::Avian,
        EngineFaults { blocks_left_behind: true, ..EngineFaults::default() },
    );
    assert_eq!(failed, ["slip_over_worn_strokes"]);
}

#[test]
fn a_contact_solver_giving_every_contact_ft_over_n_fails_every_split_case() {
    let failed = failed_with::<engine_f64::RapierRig>(
        ModelId::Rapier,
        EngineFaults { uniform_load_split: true, ..EngineFaults::default() },
    );
    for case in ["load_split_rigid", "load_split_tilting", "chain_forces", "height_change_in_full"] {
        assert!(failed.contains(&case), "{case} passed: failed only {failed:?}");
    }
}

/// Rapier's rig with every platen built rigid: the tilting cases must fail, the others pass.
struct NoTilt(engine_f64::RapierRig);

impl EngineRig for NoTilt {
    type Extras = <engine_f64::RapierRig as EngineRig>::Extras;
    const RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = engine_f64::RapierRig::RELATIVE_HEIGHT_DIFFERENCE_ERROR;
    fn extras_for(base: &Self::Extras, scenario: &janus::scenario::Scenario) -> Self::Extras {
        engine_f64::RapierRig::extras_for(base, scenario)
    }
    fn engine_version(extras: &Self::Extras) -> String {
        engine_f64::RapierRig::engine_version(extras)
    }
    fn new(array: &BlockArray, settings: &RigSettings, extras: &Self::Extras) -> Result<Self, RigFailure> {
        engine_f64::RapierRig::new(&BlockArray { platen: Platen::Rigid, ..array.clone() }, settings, extras)
            .map(NoTilt)
    }
    fn record(&self) -> &RigRecord {
        self.0.record()
    }
    fn record_mut(&mut self) -> &mut RigRecord {
        self.0.record_mut()
    }
    fn set_block_height(&mut self, i: usize, height_mm: f64) {
        self.0.set_block_height(i, height_mm)
    }
    fn recentre(&mut self) {
        self.0.recentre()
    }
    fn step_engine_to(&mut self, slider_x_mm: f64) -> Result<(), RigFailure> {
        self.0.step_engine_to(slider_x_mm)
    }
    fn block_motion(&self, i: usize) -> BlockMotion {
        self.0.block_motion(i)
    }
    fn block_contact_load_n(&self, i: usize) -> f64 {
        self.0.block_contact_load_n(i)
    }
    fn slider_position_mm(&self) -> f64 {
        self.0.slider_position_mm()
    }
    fn platen_pose(&self) -> (f64, f64) {
        self.0.platen_pose()
    }
    fn step_engine_only(&mut self) {
        self.0.step_engine_only()
    }
}

#[test]
fn a_platen_that_does_not_tilt_fails_the_tilting_cases_only() {
    assert_eq!(
        failed_with::<NoTilt>(ModelId::Rapier, EngineFaults::default()),
        ["load_split_tilting", "tilting_moment_balance"]
    );
}

#[test]
fn janus_conformance_prints_every_case_and_scenario_for_every_engine_and_refuses_a_model_without_a_rig() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_janus"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("janus runs")
    };
    // Named, the engines built in: with none named, every installed external engine joins them,
    // and those are held to their own findings by their own tests (tests/pybullet.rs,
    // tests/drake.rs: Drake fails the routine's sticking cases, as it should).
    let built_in = janus::cli::models::engines();
    let default_set = janus::cli::models::chosen_engines(&[]).unwrap();
    assert_eq!(
        default_set[..built_in.len()],
        built_in[..],
        "the default set starts with the built-in engines"
    );
    let engines = built_in.len();
    let names: Vec<&str> = built_in.iter().map(|e| e.name()).collect();
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("c.json");
    let figure = dir.path().join("figure");
    let out = run(&[
        "conformance",
        "--engines",
        &names.join(","),
        "tests/fixtures/fast_wear.ron",
        "--report",
        report.to_str().unwrap(),
        "--figure",
        figure.to_str().unwrap(),
    ]);
    let table = String::from_utf8_lossy(&out.stdout);
    // Every engine agrees on the fixture (MuJoCo too since its rig reads each rig step's load
    // over all of its MuJoCo steps: docs/engine-findings.md, MuJoCo 3), and the exit status says so.
    assert_eq!(out.status.code(), Some(0), "{table}");
    assert!(table.contains("rapier") && table.contains("rapier-f32"), "{table}");
    for (case, _) in CASES {
        let row = table
            .lines()
            .find(|l| l.trim_start().starts_with(case))
            .unwrap_or_else(|| panic!("{case}: {table}"));
        assert_eq!(row.matches("pass").count(), engines, "{row}");
    }
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["engines"].as_array().unwrap().len(), engines);
    // The scenario on each engine against the map: agree, within its tolerances, at some speed.
    let scenarios = json["scenarios"].as_array().unwrap();
    assert_eq!(scenarios.len(), engines, "{scenarios:?}");
    for s in scenarios {
        assert_eq!(s["verdict"], "agree", "{s}");
        let worst = s["worst_fraction_of_tolerance"].as_f64().unwrap();
        assert!(worst > 0.0 && worst <= 1.0, "{s}");
        // The check that used that fraction: one of this engine's, named as in `validate`.
        let worst_check = s["worst_check"].as_str().unwrap();
        assert!(worst_check.starts_with(&format!("{}.", s["engine"].as_str().unwrap())), "{s}");
        assert!(s["strokes_per_second"].as_f64().unwrap() > 0.0, "{s}");
    }
    let row =
        table.lines().find(|l| l.trim_start().starts_with("fast_wear")).expect("a row for the scenario");
    assert_eq!(row.matches("agree").count(), engines, "{row}");
    assert!(!row.contains("disagree"), "{row}");
    // The figure: the same cells as the JSON, one CSV row per scenario and engine.
    let csv = std::fs::read_to_string(figure.join("conformance.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "scenario,engine,verdict,worst_fraction_of_tolerance,strokes_per_second");
    assert_eq!(rows.len(), 1 + engines, "{csv}");
    for (row, s) in rows[1..].iter().zip(scenarios) {
        let fields: Vec<&str> = row.split(',').collect();
        let engine = s["engine"].as_str().unwrap();
        assert_eq!(fields[..3], ["fast_wear", engine, "agree"], "{row}");
        let fraction: f64 = fields[3].parse().unwrap();
        assert!((fraction - s["worst_fraction_of_tolerance"].as_f64().unwrap()).abs() < 1e-6, "{row}");
    }
    for image in ["conformance.png", "conformance.svg"] {
        assert!(std::fs::metadata(figure.join(image)).unwrap().len() > 1000, "{image}");
    }
    let out = run(&["conformance", "--engines", "map"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("the engines are rapier, rapier-f32"));
}
