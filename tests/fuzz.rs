//! Mutated and generated scenario files (proptest): every accepted scenario runs through the map
//! and the closed forms with finite numbers everywhere; through the binary, every file either
//! runs (exit 0 or 1) or is refused with exit 2, writing nothing. Never a panic.
//!
//! The seed is fixed so that CI is reproducible; to explore further, change FUZZ_SEED (each new
//! seed found a bug while this was written: wear_rate 1.3e-308, contact_area 1e308).

mod common;

use janus::outcome::{ModelId, Outcome};
use janus::scenario::Scenario;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

const FUZZ_SEED: u64 = 0x006a_616e_7573;

/// The shipped scenarios, the texts mutations start from.
fn seeds() -> Vec<String> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut texts: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    texts.sort();
    texts
}

/// Byte ranges of the numeric literals in a text (outside comments).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'/' && bytes.get(i + 1) == Some(&b'/') {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if bytes[i].is_ascii_digit()
            && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric() && bytes[i - 1] != b'_')
        {
            let start = i;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || matches!(bytes[i], b'.' | b'-' | b'+'))
            {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

/// Values that break naive arithmetic.
const NASTY: [&str; 16] = [
    "0",
    "0.0",
    "-1.0",
    "5e-324",
    "1e-300",
    "1e308",
    "1.7976931348623157e308",
    "inf",
    "NaN",
    "1e-9",
    "1e9",
    "18446744073709551615",
    "2.0e15",
    "1.0",
    "0.5",
    "1e-3",
];

#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the n-th numeric literal (mod their count) with a value.
    Number(usize, String),
    /// Delete a byte range at a position (fractions of the text length).
    Delete(f64, usize),
    /// Insert a snippet at a position.
    Insert(f64, &'static str),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), prop::sample::select(NASTY.to_vec())).prop_map(|(n, v)| Mutation::Number(n, v.into())),
        2 => (any::<usize>(), any::<f64>().prop_filter("finite", |x| x.is_finite()))
            .prop_map(|(n, v)| Mutation::Number(n, format!("{v:e}"))),
        1 => (0.0..1.0f64, 1usize..12).prop_map(|(at, len)| Mutation::Delete(at, len)),
        1 => (0.0..1.0f64, prop::sample::select(vec![",", ")", "(", "height_offset: 1e6,", "constrained: true,", "\"", "cycles: 0,"]))
            .prop_map(|(at, s)| Mutation::Insert(at, s)),
    ]
}

fn apply(text: &str, mutations: &[Mutation]) -> String {
    let mut text = text.to_string();
    for m in mutations {
        match m {
            Mutation::Number(n, value) => {
                let spans = numbers(&text);
                if let Some(&(start, end)) = spans.get(n % spans.len().max(1)) {
                    text.replace_range(start..end, value);
                }
            }
            Mutation::Delete(at, len) => {
                let start = ((text.len() as f64 * at) as usize).min(text.len());
                let end = (start + len).min(text.len());
                if text.is_char_boundary(start) && text.is_char_boundary(end) {
                    text.replace_range(start..end, "");
                }
            }
            Mutation::Insert(at, snippet) => {
                let at = ((text.len() as f64 * at) as usize).min(text.len());
                if text.is_char_boundary(at) {
                    text.insert_str(at, snippet);
                }
            }
        }
    }
    text
}

fn mutated() -> impl Strategy<Value = String> {
    (prop::sample::select(seeds()), prop::collection::vec(mutation(), 1..4))
        .prop_map(|(seed, m)| apply(&seed, &m))
}

/// In-process runs are capped in length so the test stays fast; the cap does not change which
/// parameters are accepted.
const MAX_FUZZ_CYCLES: u64 = 200_000;

/// The cap for one accepted scenario: the pair's fast path takes ns per cycle; the general
/// N-block path (unoptimised in the test build) about 1 us per block and cycle, a chain's
/// event-driven stroke ~10 times more; so N blocks get 2e4 cycles over N/2, a chain a tenth of
/// that (each case stays at a few tens of ms).
fn fuzz_cycles(scenario: &Scenario) -> u64 {
    if scenario.is_paper_pair() {
        return MAX_FUZZ_CYCLES;
    }
    let chain = if scenario.chain.is_some() { 10 } else { 1 };
    (20_000 / (scenario.blocks.len() as u64 / 2) / chain).max(100)
}

fn assert_finite(outcome: &Outcome, what: &str) {
    for (name, value) in [
        ("final_height_difference", outcome.final_height_difference),
        ("final_load_fraction_a", outcome.final_load_fraction_a),
        ("time_constant_cycles", outcome.time_constant_cycles),
        ("growth_rate_per_cycle", outcome.growth_rate_per_cycle),
    ] {
        if let Some(v) = value {
            assert!(v.is_finite(), "{what}: {name} = {v}");
        }
    }
    for b in &outcome.blocks {
        for v in [b.final_load_fraction, b.final_height, b.final_wear_per_cycle].into_iter().flatten() {
            assert!(v.is_finite(), "{what}: block {} has {v}", b.name);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, rng_seed: RngSeed::Fixed(FUZZ_SEED), ..ProptestConfig::default() })]

    #[test]
    fn accepted_scenarios_run_without_nan_or_panic(text in mutated()) {
        if let Ok(mut scenario) = Scenario::from_ron(&text, "mutated.ron") {
            scenario.cycles = scenario.cycles.count().min(fuzz_cycles(&scenario)).into();
            let map = common::run(ModelId::Map, &scenario);
            for s in map.trajectory.as_ref().unwrap().samples() {
                let blocks = s.blocks.iter().flat_map(|b| [b.height, b.load_fraction, b.slip_fraction, b.wear_per_cycle]);
                let values: Vec<f64> = std::iter::once(s.height_difference).chain(blocks).collect();
                prop_assert!(values.iter().all(|v| v.is_finite()), "cycle {}: {values:?}\n{text}", s.cycle);
            }
            assert_finite(&map.outcome, &text);
            // The closed forms, where they apply (not to every coupling: `Model::not_applicable`).
            let closed_form = janus::cli::models::model(ModelId::ClosedForm);
            if closed_form.not_applicable(&scenario).is_none() {
                assert_finite(&common::run(ModelId::ClosedForm, &scenario).outcome, &text);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, rng_seed: RngSeed::Fixed(FUZZ_SEED), ..ProptestConfig::default() })]

    /// Through the binary: exit 0 or 1 with a report, or exit 2 with nothing written.
    #[test]
    fn the_binary_runs_or_refuses_and_a_refusal_writes_nothing(text in mutated()) {
        let long = Scenario::from_ron(&text, "m").is_ok_and(|s| s.cycles.count() > MAX_FUZZ_CYCLES);
        prop_assume!(!long);
        let dir = tempfile::tempdir().unwrap();
        let (file, report) = (dir.path().join("mutated.ron"), dir.path().join("report.json"));
        std::fs::write(&file, &text).unwrap();
        let out = common::janus(&["validate", file.to_str().unwrap(), "--models", "map,closed-form",
                                  "--report", report.to_str().unwrap()]);
        let code = out.status.code();
        prop_assert!(matches!(code, Some(0..=2)), "exit {code:?}\n{}\n{text}", common::text(&out.stderr));
        if code == Some(2) {
            prop_assert!(!report.exists(), "exit 2 wrote a report");
            prop_assert!(out.stdout.is_empty(), "exit 2 printed a table");
            prop_assert!(common::text(&out.stderr).contains("mutated.ron"), "{}", common::text(&out.stderr));
        } else {
            prop_assert!(report.exists());
        }
    }
}

#[test]
fn the_held_out_crashes_are_refused_naming_the_derived_quantity() {
    let table1 = janus::scenario::TABLE1_RON;
    for (from, to, quantity) in [
        ("contact_area: 100.0", "contact_area: 5e-324", "Xs of block a"),
        ("wear_rate: 1.0e-5", "wear_rate: 1e308", "Xs of block a"),
        ("a: Block(friction: 0.90)", "a: Block(friction: 1e308)", "r of block a"),
    ] {
        let text = table1.replace(from, to);
        assert_ne!(text, table1, "{from} is in table1.ron");
        let error = Scenario::from_ron(&text, "held_out.ron").unwrap_err().to_string();
        assert!(error.contains("held_out.ron") && error.contains(quantity), "{to}: {error}");
    }
}
