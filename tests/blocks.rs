//! The N-block scenario contract (issue 14): `blocks: [...]` beside `a:`/`b:`, names, positions,
//! `coupling:` and `chain:`, each checked with the field and the rule; a pair keeps its text;
//! validate runs N blocks and reports every block.

mod common;

use common::{janus, text};
use janus::analytic::array::{load, BlockArray, Platen};
use janus::scenario::Scenario;

const RIG: &str = "rig: Rig(total_load: 1600.0, normal_stiffness: 100.0, lateral_stiffness: 10.0, stroke: 50.0, contact_area: 100.0, wear_rate: 1.0e-5)";

fn scenario_text(blocks: &str, extra: &str) -> String {
    format!("Scenario(\n    name: \"pads\",\n    {RIG},\n    {blocks},\n    {extra}cycles: 1000,\n)\n")
}

fn parse(blocks: &str, extra: &str) -> Result<Scenario, String> {
    Scenario::from_ron(&scenario_text(blocks, extra), "pads.ron").map_err(|e| e.to_string())
}

#[test]
fn a_list_of_two_unnamed_blocks_is_the_pair_and_is_written_back_as_a_and_b() {
    let pair = parse("a: Block(friction: 0.90), b: Block(friction: 0.95)", "").unwrap();
    let list = parse("blocks: [Block(friction: 0.90), Block(friction: 0.95)]", "").unwrap();
    assert_eq!(pair, list);
    assert!(list.is_paper_pair());
    let written = ron::ser::to_string(&list).unwrap();
    assert!(written.contains("a:(friction:0.9") && !written.contains("blocks"), "{written}");
    assert_eq!((list.block_name(0), list.block_name(1)), ("a".to_string(), "b".to_string()));
    assert_eq!(list.block_positions_mm(), [-20.0, 20.0], "today's geometry: 4 sqrt(A) apart");
}

#[test]
fn four_pads_read_with_their_names_positions_and_couplings_into_the_array_solves() {
    let blocks = "blocks: [Block(name: \"p1\", friction: 0.90, position: -60.0), Block(friction: 0.92), \
                  Block(friction: 0.94), Block(name: \"p4\", friction: 0.96, position: 60.0)]";
    let s = parse(
        blocks,
        "coupling: Tilting(rotational_stiffness: 0.0),\n    chain: Chain(stiffness: 5.0),\n    ",
    )
    .unwrap();
    assert!(!s.is_paper_pair());
    let names: Vec<String> = (0..4).map(|i| s.block_name(i)).collect();
    assert_eq!(names, ["p1", "b", "c", "p4"], "unnamed blocks are named by index");
    assert_eq!(s.block_positions_mm(), [-60.0, -20.0, 20.0, 60.0]);
    let array = BlockArray::from_scenario(&s);
    assert_eq!(
        (array.platen, array.chain_stiffness_n_per_mm),
        (Platen::Tilting { rotational_stiffness_n_mm_per_rad: 0.0 }, Some(5.0))
    );
    // Unworn pads symmetric about the load point on a free hinge share the load evenly.
    let loads = load::split(&array, &[0.0; 4]).load_n;
    assert!(loads.iter().all(|f| (f - 400.0).abs() < 1e-6), "{loads:?}");
    // And the list form is what such a scenario writes back.
    let again = Scenario::from_ron(&ron::ser::to_string(&s).unwrap(), "again").unwrap();
    assert_eq!(again, s);
}

#[test]
fn bad_lists_and_couplings_are_refused_naming_the_field_and_the_rule() {
    let cases = [
        ("blocks: [Block(friction: 0.9)]", "", "blocks must list 2 to 64 blocks, got 1"),
        (
            "blocks: [Block(name: \"p\", friction: 0.9), Block(name: \"p\", friction: 0.9)]",
            "",
            "blocks[1].name must be unique",
        ),
        (
            "blocks: [Block(name: \"p 1\", friction: 0.9), Block(friction: 0.9)]",
            "",
            "blocks[0].name must be non-empty and use only",
        ),
        (
            "blocks: [Block(friction: -0.9), Block(friction: 0.9), Block(friction: 0.9)]",
            "",
            "blocks[0].friction must be >= 0",
        ),
        // Two unnamed blocks are the pair a and b, and named so.
        ("blocks: [Block(friction: 0.9), Block(friction: -0.9)]", "", "b.friction must be >= 0"),
        (
            "blocks: [Block(friction: 0.9, position: 10.0), Block(friction: 0.9, position: 30.0)]",
            "coupling: Tilting(rotational_stiffness: 0.0),\n    ",
            "on a free hinge (rotational_stiffness: 0.0) must not put every block on one side",
        ),
        (
            "blocks: [Block(friction: 0.9), Block(friction: 0.9)]",
            "coupling: Tilting(rotational_stiffness: -1.0),\n    ",
            "coupling.rotational_stiffness must be >= 0",
        ),
        (
            "blocks: [Block(friction: 0.9), Block(friction: 0.9)]",
            "chain: Chain(stiffness: 0.0),\n    ",
            "chain.stiffness must be > 0",
        ),
        ("a: Block(friction: 0.9), b: Block(friction: 0.9), blocks: [Block(friction: 0.9)]", "", "not both"),
        ("a: Block(friction: 0.9)", "", "a scenario needs its blocks"),
    ];
    for (blocks, extra, expected) in cases {
        let e = parse(blocks, extra).expect_err(blocks);
        assert!(e.contains("pads.ron") && e.contains(expected), "{blocks} {extra}: {e}");
    }
    let many: Vec<String> = (0..65).map(|_| "Block(friction: 0.9)".to_string()).collect();
    let e = parse(&format!("blocks: [{}]", many.join(", ")), "").unwrap_err();
    assert!(e.contains("blocks must list 2 to 64 blocks, got 65"), "{e}");
}

#[test]
fn validate_runs_an_n_block_scenario_and_reports_every_block_in_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pads.ron");
    std::fs::write(
        &path,
        // Long enough for the map to settle (a cascade to one carrier).
        scenario_text(
            "blocks: [Block(name: \"p1\", friction: 0.9), Block(friction: 0.92), Block(friction: 0.94)]",
            "",
        )
        .replace("cycles: 1000,", "cycles: 300000,"),
    )
    .unwrap();
    let report = dir.path().join("r.json");
    let out = janus(&[
        "validate",
        path.to_str().unwrap(),
        "--models",
        "map,closed-form",
        "--report",
        report.to_str().unwrap(),
    ]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let map = &json["scenarios"][0]["models"]["map"];
    let names: Vec<&str> =
        map["blocks"].as_array().unwrap().iter().map(|b| b["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["p1", "b", "c"]);
    let loads: f64 =
        map["blocks"].as_array().unwrap().iter().map(|b| b["final_load_fraction"].as_f64().unwrap()).sum();
    assert!((loads - 1.0).abs() < 1e-9, "the blocks carry the whole load: {loads}");
    assert!(map["carrying_blocks"].as_u64().is_some() && map["wearing_blocks"].as_u64().is_some(), "{map}");
    assert!(
        stdout.contains("closed-form.carrying_bound") || stdout.contains("closed-form.carrying_blocks"),
        "{stdout}"
    );
}

/// `exact: false` asks for macro steps: uncoupled slip takes them on either platen (and reports
/// their error check, as the pair does); under a chain the report says the N-block map ran every
/// cycle rather than passing it over in silence.
#[test]
fn exact_false_takes_macro_steps_with_uncoupled_slip_and_is_noted_under_a_chain() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pads.ron");
    let blocks = "blocks: [Block(friction: 0.9), Block(friction: 0.92), Block(friction: 0.94)]";
    let validate = |extra: &str| {
        std::fs::write(&path, scenario_text(blocks, extra)).unwrap();
        text(&janus(&["validate", path.to_str().unwrap(), "--models", "map,closed-form"]).stdout)
    };
    let rigid = validate("exact: false, ");
    assert!(rigid.contains("map.macro_step_error") && rigid.contains("macro steps"), "{rigid}");
    assert!(!rigid.contains("has no effect"), "{rigid}");
    let tilting = validate("coupling: Tilting(rotational_stiffness: 1.0e5), exact: false, ");
    assert!(tilting.contains("map.macro_step_error"), "{tilting}");
    let chained = validate("chain: Chain(stiffness: 5.0), exact: false, ");
    assert!(chained.contains("note: exact: false has no effect here"), "{chained}");
    assert!(!chained.contains("map.macro_step_error"), "{chained}");
    assert!(!validate("").contains("exact: false"), "no note for an exact run");
}
