//! The N-block gate must be able to fail (issue 14): a wrong load split in the engine, a wrong
//! coupling and a wrong slip rule each fail it, while the right models on the same scenarios pass.

mod common;

use janus::cli::models::model;
use janus::compare::{judge, judge_expecting, Verdict};
use janus::execute::{run_models, Model, Start, StopFlag};
use janus::observe::Unobserved;
use janus::outcome::{ModelFailure, ModelId};
use janus::rapier_model::engine_f64::RapierRig;
use janus::rapier_model::settings::RapierExtras;
use janus::rig::faults::EngineFaults;
use janus::rig::self_check;
use janus::rig::settings::RigSettings;
use janus::scenario::{Coupling, LoadedScenario, Scenario};

/// An "engine" that is the map of the scenario changed by `wrong` (a coupling or slip rule left
/// out), reporting itself as the rapier model so that the rapier tolerances apply.
struct MapOf(fn(&mut Scenario));

impl Model for MapOf {
    fn id(&self) -> ModelId {
        ModelId::Rapier
    }
    fn start(&self, s: &Scenario) -> Result<Start, ModelFailure> {
        let mut wrong = s.clone();
        (self.0)(&mut wrong);
        model(ModelId::Map).start(&wrong)
    }
}

fn failed_checks(scenario: &LoadedScenario, engine: MapOf) -> (Verdict, Vec<String>) {
    let models: Vec<Box<dyn Model>> = vec![model(ModelId::Map), Box::new(engine)];
    let result = judge(scenario, run_models(&scenario.scenario, &models, &mut Unobserved, &StopFlag::new()));
    (result.verdict, result.checks.iter().filter(|c| !c.pass).map(|c| c.name.clone()).collect())
}

#[test]
fn the_map_presented_as_the_engine_agrees_with_itself_on_every_n_block_scenario() {
    for file in
        ["array4", "chain4", "tilting_pair", "tilting_triple", "tilting_triple_sticking", "array8_heavy"]
    {
        let scenario = common::scenario(&format!("scenarios/{file}.ron"));
        let (verdict, failed) = failed_checks(&scenario, MapOf(|_| {}));
        assert_eq!(verdict, Verdict::Agree, "{file}: {failed:?}");
    }
}

#[test]
fn an_engine_whose_platen_does_not_tilt_fails_the_tilting_scenarios() {
    for file in ["tilting_pair", "tilting_triple", "tilting_triple_sticking"] {
        let scenario = common::scenario(&format!("scenarios/{file}.ron"));
        let (verdict, failed) = failed_checks(&scenario, MapOf(|s| s.coupling = Coupling::Rigid));
        assert_eq!(verdict, Verdict::Disagree, "{file}");
        assert!(failed.iter().any(|c| c.ends_with("trajectory_load_fraction")), "{file}: {failed:?}");
    }
}

#[test]
fn an_engine_without_the_chain_springs_fails_the_chain_scenario() {
    let scenario = common::scenario("scenarios/chain4.ron");
    let (verdict, failed) = failed_checks(&scenario, MapOf(|s| s.chain = None));
    assert_eq!(verdict, Verdict::Disagree);
    // The chain changes every pad's slip from the first stroke on.
    assert!(failed.iter().any(|c| c.ends_with("first_stroke_wear")), "{failed:?}");
}

/// A contact solver that gives every contact FT/N fails the rig's own load-split self-check, on
/// the pair and on N blocks under each coupling; the real solver passes it.
#[test]
fn every_contact_given_ft_over_n_fails_the_load_split_self_check() {
    let cases = ["table1", "array4", "tilting_triple", "chain4"];
    for file in cases {
        let scenario = common::scenario(&format!("scenarios/{file}.ron")).scenario;
        let split_checks = |faults: EngineFaults| {
            let settings =
                RigSettings { faults, ..RigSettings::from_overrides(&scenario.simulation_settings()) };
            let extras = RapierExtras::from_overrides(&scenario.rapier);
            self_check::run_on_scenario::<RapierRig>(ModelId::Rapier, &scenario, &settings, &extras)
                .unwrap()
                .into_iter()
                .filter(|c| c.name.contains("load_split"))
                .collect::<Vec<_>>()
        };
        let right = split_checks(EngineFaults::default());
        assert_eq!(right.len(), scenario.blocks.len(), "{file}: one split check per block");
        assert!(right.iter().all(|c| c.pass), "{file}: {right:?}");
        let wrong = split_checks(EngineFaults { uniform_load_split: true, ..EngineFaults::default() });
        assert!(wrong.iter().any(|c| !c.pass), "{file}: FT/N everywhere passed {wrong:?}");
    }
}

/// An engine's disagreement named as an expected failure passes the gate with its finding; the
/// same entry on an engine that agrees fails it until the entry is removed.
#[test]
fn an_expected_failure_passes_with_its_finding_and_an_outdated_one_fails() {
    let scenario = common::scenario("scenarios/chain4.ron");
    let expected = janus::compare::expected::parse(
        r#"[ExpectedFailure(engine: "rapier", engine_version: "test 1.0", scenario: "chain4",
            finding: "a test's finding", worst_check: "rapier.p1.trajectory_load_fraction", worst_fraction_of_tolerance: 1.5)]"#,
    )
    .unwrap();
    // The map posing as rapier, at the release `version`.
    let judged = |engine: Box<dyn Model>, version: &str| {
        let models: Vec<Box<dyn Model>> = vec![model(ModelId::Map), engine];
        let mut runs = run_models(&scenario.scenario, &models, &mut Unobserved, &StopFlag::new());
        runs.runs[1].outcome.engine_version = Some(version.into());
        judge_expecting(&scenario, runs, &expected)
    };
    let wrong = judged(Box::new(MapOf(|s| s.chain = None)), "test 1.0");
    assert_eq!(wrong.verdict, Verdict::ExpectedFailure, "{:?}", wrong.notes);
    assert!(wrong.notes.iter().any(|n| n.contains("a test's finding")), "{:?}", wrong.notes);
    let right = judged(Box::new(MapOf(|_| {})), "test 1.0");
    assert_eq!(right.verdict, Verdict::Disagree);
    assert!(right.notes.iter().any(|n| n.contains("remove its entry")), "{:?}", right.notes);
    // Another release: the entry does not apply, the disagreement fails the gate and says why.
    let newer = judged(Box::new(MapOf(|s| s.chain = None)), "test 2.0");
    assert_eq!(newer.verdict, Verdict::Disagree);
    assert!(newer.notes.iter().any(|n| n.contains("measure this release")), "{:?}", newer.notes);
}
