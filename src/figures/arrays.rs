//! `arrays`: N pads on one platen (issue 14, docs/couplings.md):
//! - how many pads carry load at the end, against mu FT / (kL L), for N = 2, 4, 8, 16, with the
//!   bound |C| <= mu FT / (kL L) a carrying set must meet to stick: the shipped sweep
//!   `scenarios/arrays.ron` run through the map and the closed forms;
//! - the load-fraction cascade of `scenarios/array4.ron` (COUPLINGS.md's four pads on the rigid
//!   platen) from the N-block map, with the rapier rig's strokes as crosses;
//! - the same four pads under the rigid platen, a free hinge and a lateral chain.

use super::chart::{self, Axis, Cell, Mark, Panel, Series, PALETTE};
use super::{number, run_rig, save, sweep, write, FigureError, Inputs};
use crate::analytic::array::{BlockArray, Platen};
use crate::outcome::Regime;
use crate::scenario::{BlockParams, Scenario};
use crate::study::{self, report::MemberRecord};
use plotters::style::RGBColor;
use std::path::Path;

const ARRAYS: &str = include_str!("../../scenarios/arrays.ron");
const ARRAY4: &str = include_str!("../../scenarios/array4.ron");

/// The pads a member's map left carrying at least `LIFT_OFF_LOAD_FRACTION` of FT (issue 14's
/// lift-off threshold), and its regime.
fn carrying_blocks(record: &MemberRecord) -> Option<(usize, Regime)> {
    let map = record.models.get("map")?;
    Some((map.carrying_blocks?, map.regime))
}

/// COUPLINGS.md's example: Table 1's rig with FT = 1600 N and mu 0.90, 0.92, 0.94, 0.96, at
/// -60, -20, 20 and 60 mm.
pub fn four_pads(platen: Platen, chain: Option<f64>) -> BlockArray {
    let p = Scenario::table1().params();
    let mut array = BlockArray::of_pair(&p);
    array.total_load_n = 1600.0;
    array.blocks =
        [0.90, 0.92, 0.94, 0.96].iter().map(|&mu| BlockParams { friction: mu, ..p.blocks[0] }).collect();
    array.positions_mm = vec![-60.0, -20.0, 20.0, 60.0];
    (array.platen, array.chain_stiffness_n_per_mm) = (platen, chain);
    array
}

/// How long the couplings panel runs the four pads (as long as array4.ron's cascade).
const CASCADE_CYCLES: u64 = 300_000;

pub(super) fn arrays(dir: &Path, inputs: &Inputs) -> Result<Vec<String>, FigureError> {
    let shipped = study::Sweep::from_ron(ARRAYS, "scenarios/arrays.ron")?;
    let (records, sweep_csv) = sweep(&shipped, inputs.threads, inputs.models)?;
    let cycles = shipped.file.base.cycles.count();
    let mut csv = String::from("blocks,traction_ratio,carrying_blocks,regime\n");
    let mut sets = Panel::new(
        format!("carrying pads after {cycles} cycles (rigid platen, scenarios/arrays.ron)"),
        Axis { label: "mu FT / (kL L)", range: (0.5, 16.0), log: true },
        Axis { label: "carrying pads", range: (0.0, 24.0), log: false },
    );
    let ratio = |r: &MemberRecord| {
        let rig = &shipped.members[r.index].scenario.rig;
        number(r, "blocks[*].friction") * rig.total_load_n / (rig.lateral_stiffness_n_per_mm * rig.stroke_mm)
    };
    let mut ratios: Vec<f64> = records.iter().map(ratio).collect();
    ratios.sort_by(f64::total_cmp);
    ratios.dedup();
    // Zero-wear members as dots, steady-wear ones (every pad carries and wears) as rings: the
    // sticking bound applies to the first only.
    for (k, n) in [2usize, 4, 8, 16].into_iter().enumerate() {
        let members: Vec<(f64, usize, Regime)> = records
            .iter()
            .filter(|r| number(r, "block_count") == n as f64)
            .filter_map(|r| carrying_blocks(r).map(|(c, regime)| (ratio(r), c, regime)))
            .collect();
        for (r, c, regime) in &members {
            csv += &format!("{n},{r},{c},{regime}\n");
        }
        for (regime, mark, label) in [
            (Regime::ZeroWear, Mark::Dots, format!("N = {n}, zero wear")),
            (Regime::SteadyWear, Mark::Rings, format!("N = {n}, steady wear (rings)")),
        ] {
            let points: Vec<(f64, f64)> =
                members.iter().filter(|m| m.2 == regime).map(|&(r, c, _)| (r, c as f64)).collect();
            if !points.is_empty() {
                sets.series.push(Series { label, points, color: PALETTE[k], mark });
            }
        }
    }
    sets.series.push(Series {
        label: "bound |C| <= mu FT / (kL L), zero wear only".into(),
        points: ratios.iter().map(|&r| (r, r)).collect(),
        color: RGBColor(0, 0, 0),
        mark: Mark::Line,
    });
    sets.legend = chart::SeriesLabelPosition::UpperLeft;

    let (cascade, cascade_csv, rig_csv) = cascade_panel(inputs)?;
    let (couplings, couplings_csv) = couplings_panel();
    let mut files = save(&[sets, cascade, couplings], dir, "arrays")?;
    files.push(write(dir, "arrays.csv", csv)?);
    files.push(write(dir, "arrays_sweep.csv", sweep_csv)?);
    files.push(write(dir, "arrays_cascade.csv", cascade_csv)?);
    if let Some(rig_csv) = rig_csv {
        files.push(write(dir, "arrays_cascade_rapier.csv", rig_csv)?);
    }
    files.push(write(dir, "arrays_couplings.csv", couplings_csv)?);
    Ok(files)
}

/// Each pad's FN/FT against the cycles, sampled 20 to a decade, and the rig's strokes (if a rig
/// runs) as crosses.
fn cascade_panel(inputs: &Inputs) -> Result<(Panel, String, Option<String>), FigureError> {
    let scenario =
        Scenario::from_ron(ARRAY4, "scenarios/array4.ron").expect("the shipped array4.ron is valid");
    let array = BlockArray::from_scenario(&scenario);
    let cycles = scenario.cycles.count();
    let mut state = array.start();
    let mut rows: Vec<(u64, Vec<f64>)> = Vec::new();
    for k in 0..=(20.0 * (cycles as f64).log10()) as u32 {
        let cycle = 10f64.powf(k as f64 / 20.0).round() as u64;
        array.run_to(&mut state, cycle);
        let loads = array.stroke(&state.worn_mm).load_n;
        rows.push((cycle, loads.iter().map(|f| f / array.total_load_n).collect()));
    }
    let names: Vec<String> =
        (0..array.len()).map(|i| format!("load_fraction_{}", scenario.block_name(i))).collect();
    let mut csv = format!("cycle,{}\n", names.join(","));
    for (cycle, fractions) in &rows {
        let values: Vec<String> = fractions.iter().map(f64::to_string).collect();
        csv += &format!("{cycle},{}\n", values.join(","));
    }
    let mut panel = Panel::new(
        "four pads, rigid platen: FN/FT",
        Axis { label: "cycles", range: (1.0, cycles as f64), log: true },
        Axis { label: "load fraction", range: (0.0, 1.0), log: false },
    );
    for (i, block) in scenario.blocks.iter().enumerate() {
        panel.series.push(Series {
            label: format!("mu = {}", block.friction),
            points: rows.iter().map(|(c, f)| (*c as f64, f[i])).collect(),
            color: PALETTE[i],
            mark: Mark::Line,
        });
    }
    let strokes = run_rig(inputs, std::slice::from_ref(&scenario), "arrays")?.pop();
    let rig_csv = strokes.map(|strokes| {
        let names: Vec<String> =
            (0..array.len()).map(|i| format!("load_fraction_{}", scenario.block_name(i))).collect();
        let mut rig_csv = format!("cycle,{}\n", names.join(","));
        for s in &strokes {
            let fractions: Vec<String> = s.blocks.iter().map(|b| b.load_fraction.to_string()).collect();
            rig_csv += &format!("{},{}\n", s.cycle, fractions.join(","));
        }
        // Drawn 20 to a decade, as the map's curves are sampled (the CSV has every stroke); the
        // log axis starts at cycle 1.
        let mut drawn: Vec<&crate::trajectory::Sample> = Vec::new();
        for s in strokes.iter().filter(|s| s.cycle >= 1) {
            let bucket = |c: u64| (20.0 * (c as f64).log10()).floor();
            if drawn.last().is_none_or(|d| bucket(d.cycle) < bucket(s.cycle)) {
                drawn.push(s);
            }
        }
        for (i, &color) in PALETTE.iter().enumerate().take(array.len()) {
            panel.series.push(Series {
                label: if i == 0 { "rapier strokes, 20 a decade (crosses)".into() } else { String::new() },
                points: drawn.iter().map(|s| (s.cycle as f64, s.blocks[i].load_fraction)).collect(),
                color,
                mark: Mark::Crosses,
            });
        }
        rig_csv
    });
    panel.legend = chart::SeriesLabelPosition::MiddleLeft;
    Ok((panel, csv, rig_csv))
}

/// Each pad's final FN/FT under three couplings, side by side.
fn couplings_panel() -> (Panel, String) {
    let couplings = [
        ("rigid", four_pads(Platen::Rigid, None)),
        ("free hinge", four_pads(Platen::Tilting { rotational_stiffness_n_mm_per_rad: 0.0 }, None)),
        ("chain 5 N/mm", four_pads(Platen::Rigid, Some(5.0))),
    ];
    let mut csv = String::from("coupling,pad,load_fraction\n");
    let mut panel = Panel::new(
        format!("the four pads after {CASCADE_CYCLES} cycles: FN/FT"),
        Axis { label: "pad (mu 0.90, 0.92, 0.94, 0.96)", range: (0.5, 4.5), log: false },
        Axis { label: "load fraction", range: (0.0, 1.05), log: false },
    );
    for (k, (name, array)) in couplings.iter().enumerate() {
        let mut state = array.start();
        array.run_to(&mut state, CASCADE_CYCLES);
        let loads = array.stroke(&state.worn_mm).load_n;
        for (i, f) in loads.iter().enumerate() {
            let fraction = f / array.total_load_n;
            csv += &format!("{name},{},{fraction}\n", i + 1);
            let x = 1.0 + i as f64 + 0.25 * (k as f64 - 1.0);
            panel.cells.push(Cell { x: (x - 0.11, x + 0.11), y: (0.0, fraction), color: PALETTE[k] });
        }
        // A legend entry per coupling (an empty series carries the label).
        panel.series.push(Series {
            label: name.to_string(),
            points: Vec::new(),
            color: PALETTE[k],
            mark: Mark::Dots,
        });
    }
    panel.legend = chart::SeriesLabelPosition::UpperLeft;
    (panel, csv)
}
