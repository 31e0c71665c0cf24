//! `arrays`: N pads on one platen (issue 14, docs/couplings.md), from the N-block map
//! (`analytic::array`):
//! - how many pads carry load at the end, against mu FT / (kL L), for N = 2, 4, 8, 16, with the
//!   bound |C| <= mu FT / (kL L) a carrying set must meet to stick;
//! - the load-fraction cascade of COUPLINGS.md's four pads on the rigid platen;
//! - the same four pads under the rigid platen, a free hinge and a lateral chain.

use super::chart::{self, Axis, Cell, Mark, Panel, Series, PALETTE};
use super::{save, write, FigureError, Inputs};
use crate::analytic::array::{default_positions_mm, BlockArray, Platen};
use crate::execute::pool;
use crate::scenario::{BlockParams, Scenario};
use plotters::style::RGBColor;
use std::path::Path;

/// A pad carries load when it holds at least this fraction of FT (issue 14's lift-off threshold).
const CARRYING_FRACTION: f64 = 1e-6;

/// The pads of the carrying-set panel: Table 1's springs and stroke, FT = 8000 N, K = 1e-4
/// (Xs = 5e-3), friction mu (1 + 1 % (i / (N - 1) - 1/2)) so that no two pads are alike.
fn scattered_pads(blocks: usize, friction: f64) -> BlockArray {
    let p = Scenario::table1().params();
    let mut array = BlockArray::of_pair(&p);
    array.total_load_n = 8000.0;
    array.blocks = (0..blocks)
        .map(|i| BlockParams {
            friction: friction * (1.0 + 0.01 * (i as f64 / (blocks - 1) as f64 - 0.5)),
            wear_rate_mm3_per_n_mm: 1e-4,
            ..p.blocks[0]
        })
        .collect();
    array.positions_mm = default_positions_mm(blocks, p.contact_area_mm2);
    array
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

/// The pads carrying at least [`CARRYING_FRACTION`] of FT after `cycles` cycles.
pub fn carrying_after(array: &BlockArray, cycles: u64) -> Vec<usize> {
    let mut state = array.start();
    array.run_to(&mut state, cycles);
    let loads = array.stroke(&state.worn_mm).load_n;
    (0..array.len()).filter(|&i| loads[i] >= CARRYING_FRACTION * array.total_load_n).collect()
}

const CARRYING_CYCLES: u64 = 400_000;
const CASCADE_CYCLES: u64 = 300_000;

pub(super) fn arrays(dir: &Path, inputs: &Inputs) -> Result<Vec<String>, FigureError> {
    // mu FT / (kL L) from 0.5 to 16: mu from 1/32 to 1.
    let ratios: Vec<f64> = (0..=20).map(|k| 0.5 * 32f64.powf(k as f64 / 20.0)).collect();
    let cases: Vec<(usize, f64)> =
        [2, 4, 8, 16].iter().flat_map(|&n| ratios.iter().map(move |&r| (n, r))).collect();
    let carrying = pool::map_in_order(inputs.threads, &cases, |&(n, ratio)| {
        let friction = ratio * 10.0 * 50.0 / 8000.0;
        carrying_after(&scattered_pads(n, friction), CARRYING_CYCLES).len()
    });
    let mut csv = String::from("blocks,traction_ratio,carrying_blocks\n");
    let mut sets = Panel::new(
        format!("carrying pads after {CARRYING_CYCLES} cycles (rigid platen)"),
        Axis { label: "mu FT / (kL L)", range: (0.5, 16.0), log: true },
        Axis { label: "carrying pads", range: (0.0, 24.0), log: false },
    );
    for (k, n) in [2usize, 4, 8, 16].into_iter().enumerate() {
        let points: Vec<(f64, f64)> = cases
            .iter()
            .zip(&carrying)
            .filter(|((blocks, _), _)| *blocks == n)
            .map(|((_, r), &c)| (*r, c as f64))
            .collect();
        for (r, c) in &points {
            csv += &format!("{n},{r},{c}\n");
        }
        sets.series.push(Series { label: format!("N = {n}"), points, color: PALETTE[k], mark: Mark::Dots });
    }
    sets.series.push(Series {
        label: "bound |C| <= mu FT / (kL L)".into(),
        points: ratios.iter().map(|&r| (r, r)).collect(),
        color: RGBColor(0, 0, 0),
        mark: Mark::Line,
    });
    sets.legend = chart::SeriesLabelPosition::UpperLeft;

    let (cascade, cascade_csv) = cascade_panel();
    let (couplings, couplings_csv) = couplings_panel();
    let mut files = save(&[sets, cascade, couplings], dir, "arrays")?;
    files.push(write(dir, "arrays.csv", csv)?);
    files.push(write(dir, "arrays_cascade.csv", cascade_csv)?);
    files.push(write(dir, "arrays_couplings.csv", couplings_csv)?);
    Ok(files)
}

/// Each pad's FN/FT against the cycles, sampled 20 to a decade.
fn cascade_panel() -> (Panel, String) {
    let array = four_pads(Platen::Rigid, None);
    let mut state = array.start();
    let mut rows: Vec<(u64, Vec<f64>)> = Vec::new();
    for k in 0..=(20.0 * (CASCADE_CYCLES as f64).log10()) as u32 {
        let cycle = 10f64.powf(k as f64 / 20.0).round() as u64;
        array.run_to(&mut state, cycle);
        let loads = array.stroke(&state.worn_mm).load_n;
        rows.push((cycle, loads.iter().map(|f| f / array.total_load_n).collect()));
    }
    let mut csv = String::from("cycle,load_fraction_p1,load_fraction_p2,load_fraction_p3,load_fraction_p4\n");
    for (cycle, fractions) in &rows {
        let values: Vec<String> = fractions.iter().map(f64::to_string).collect();
        csv += &format!("{cycle},{}\n", values.join(","));
    }
    let mut panel = Panel::new(
        "four pads, rigid platen: FN/FT",
        Axis { label: "cycles", range: (1.0, CASCADE_CYCLES as f64), log: true },
        Axis { label: "load fraction", range: (0.0, 1.0), log: false },
    );
    for (i, mu) in [0.90, 0.92, 0.94, 0.96].into_iter().enumerate() {
        panel.series.push(Series {
            label: format!("mu = {mu}"),
            points: rows.iter().map(|(c, f)| (*c as f64, f[i])).collect(),
            color: PALETTE[i],
            mark: Mark::Line,
        });
    }
    panel.legend = chart::SeriesLabelPosition::MiddleLeft;
    (panel, csv)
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
