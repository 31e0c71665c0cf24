//! `janus conformance --figure DIR`: the scenario x engine table as a figure, each cell coloured
//! by the worst check's fraction of its tolerance (green at 0, amber at 1/2, red at 1, dark red
//! when the engine disagrees, violet for an expected failure, grey when it did not finish) and
//! labelled with the verdict and that fraction ([`fraction_label`]), each engine's column headed by its name and release;
//! `conformance.csv` holds the same cells. For `--html`: each scenario's trajectories, every
//! model in its own colour ([`model_colour`]), as SVG.

use super::chart::{self, Axis, Mark, Panel, Series};
use super::{write, FigureError};
use crate::trajectory::Trajectory;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One scenario on one engine, as the table shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ConformanceCell {
    pub scenario: String,
    pub engine: String,
    /// `agree`, `disagree`, `expected_failure`, ... (the JSON spelling).
    pub verdict: String,
    pub worst_fraction_of_tolerance: f64,
    pub strokes_per_second: Option<f64>,
}

const ROW_PX: i32 = 30;
const COLUMN_PX: i32 = 170;
const NAMES_PX: i32 = 230;
const HEADER_PX: i32 = 100;
/// A release's words are wrapped to lines of this many characters under the engine's name (the
/// column's width at the version's font).
const VERSION_LINE_CHARS: usize = 24;

/// One engine's column: its model name and the release it ran (`EngineRig::engine_version`).
#[derive(Debug, Clone, PartialEq)]
pub struct EngineColumn {
    pub name: &'static str,
    pub version: String,
}

/// Writes `conformance.svg`, `.png` and `.csv` into `dir`; `cells` are scenario-major, one per
/// engine of `engines` for each scenario.
pub fn conformance(
    dir: &Path,
    engines: &[EngineColumn],
    cells: &[ConformanceCell],
) -> Result<Vec<PathBuf>, FigureError> {
    std::fs::create_dir_all(dir).map_err(|source| FigureError::Write { path: dir.to_path_buf(), source })?;
    let rows: Vec<&[ConformanceCell]> = cells.chunks(engines.len().max(1)).collect();
    let size = (
        (NAMES_PX + COLUMN_PX * engines.len() as i32 + 20) as u32,
        (HEADER_PX + ROW_PX * rows.len() as i32 + 20) as u32,
    );
    let svg = dir.join("conformance.svg");
    let png = dir.join("conformance.png");
    let draw_failed = |path: &PathBuf| {
        let path = path.clone();
        move |message| FigureError::Draw { path, message }
    };
    draw(SVGBackend::new(&svg, size).into_drawing_area(), engines, &rows).map_err(draw_failed(&svg))?;
    draw(BitMapBackend::new(&png, size).into_drawing_area(), engines, &rows).map_err(draw_failed(&png))?;
    let csv = write(dir, "conformance.csv", csv_text(cells))?;
    Ok(vec![svg, png, dir.join(csv)])
}

fn csv_text(cells: &[ConformanceCell]) -> String {
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(["scenario", "engine", "verdict", "worst_fraction_of_tolerance", "strokes_per_second"])
        .expect("writing to memory");
    for c in cells {
        let speed = c.strokes_per_second.map_or(String::new(), |s| format!("{s:.2}"));
        let fraction = format!("{:.6}", c.worst_fraction_of_tolerance);
        out.write_record([c.scenario.as_str(), c.engine.as_str(), &c.verdict, &fraction, &speed])
            .expect("writing to memory");
    }
    String::from_utf8(out.into_inner().expect("writing to memory")).expect("CSV of UTF-8 text")
}

/// An expected failure's colour: violet, set apart from the agreeing scale (its worst check is
/// past its tolerance, by design) and from a disagreement (explained by a named finding).
const EXPECTED_FAILURE: RGBColor = RGBColor(106, 76, 147);

/// The cell's colour: the fraction on green-amber-red while the engine agrees, dark red when it
/// does not, violet for an expected failure, grey when the run did not finish.
pub fn colour(cell: &ConformanceCell) -> RGBColor {
    let mix = |a: RGBColor, b: RGBColor, t: f64| {
        let channel = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * t).round() as u8;
        RGBColor(channel(a.0, b.0), channel(a.1, b.1), channel(a.2, b.2))
    };
    let (green, amber, red) = (RGBColor(15, 157, 88), RGBColor(244, 180, 0), RGBColor(219, 68, 55));
    match cell.verdict.as_str() {
        "agree" if cell.worst_fraction_of_tolerance.is_finite() => {
            let f = cell.worst_fraction_of_tolerance.clamp(0.0, 1.0);
            if f < 0.5 {
                mix(green, amber, 2.0 * f)
            } else {
                mix(amber, red, 2.0 * f - 1.0)
            }
        }
        "disagree" => RGBColor(120, 20, 20),
        "expected_failure" => EXPECTED_FAILURE,
        _ => RGBColor(160, 160, 160),
    }
}

/// The colour of the model named `name` in every plot and key (`outcome::model_rgb`).
pub fn model_colour(name: &str) -> RGBColor {
    let [r, g, b] = crate::outcome::model_rgb(name);
    RGBColor(r, g, b)
}

/// The points a trajectory plot keeps per series at most: the samples thinned evenly in their
/// (already logarithmic) order, so a 1e9-cycle run draws as fast as a short one.
const POINTS_PER_SERIES: usize = 400;

/// One model's trajectory on one scenario as drawn: its name and colour, and per cycle the height
/// coordinate (H_a - H_b for the pair, the spread for N blocks; Eq. 9's H) and the first block's
/// load fraction FN/FT.
#[derive(Debug, Clone)]
pub struct ModelCurves {
    pub model: String,
    pub colour: RGBColor,
    pub height_difference: Vec<(f64, f64)>,
    pub load_fraction_a: Vec<(f64, f64)>,
}

impl ModelCurves {
    pub fn new(model: &str, trajectory: &Trajectory) -> ModelCurves {
        let samples = trajectory.samples();
        let every = samples.len().div_ceil(POINTS_PER_SERIES).max(1);
        let kept: Vec<_> = samples
            .iter()
            .enumerate()
            .filter(|(i, _)| i % every == 0 || *i + 1 == samples.len())
            .map(|(_, s)| s)
            .collect();
        ModelCurves {
            model: model.to_string(),
            colour: model_colour(model),
            height_difference: kept.iter().map(|s| (s.cycle as f64, s.height_difference)).collect(),
            load_fraction_a: kept.iter().map(|s| (s.cycle as f64, s.load_fraction_a())).collect(),
        }
    }
}

/// Every model's trajectory on one scenario as one SVG: dH and FN_a/FT against cycles (log axis
/// from cycle 1), one line per model in its colour, the first (the map) wide under the others, no
/// legend over the data (the page keys the colours); an error is what plotters said.
pub fn trajectories_svg(scenario: &str, curves: &[ModelCurves]) -> Result<String, String> {
    let all = |pick: fn(&ModelCurves) -> &[(f64, f64)]| curves.iter().flat_map(move |c| pick(c).iter());
    let last_cycle = all(|c| &c.height_difference).map(|p| p.0).fold(10.0, f64::max);
    let x = Axis { label: "cycles", range: (1.0, last_cycle), log: true };
    let range = |pick: fn(&ModelCurves) -> &[(f64, f64)]| {
        let (low, high) = all(pick)
            .filter(|p| p.0 >= 1.0)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| (l.min(p.1), h.max(p.1)));
        let pad = ((high - low) * 0.05).max(1e-3);
        if low.is_finite() {
            (low - pad, high + pad)
        } else {
            (0.0, 1.0)
        }
    };
    let panel = |title: String, y: Axis, pick: fn(&ModelCurves) -> &[(f64, f64)]| {
        let mut panel = Panel::new(title, x, y);
        panel.series = curves
            .iter()
            .enumerate()
            .map(|(k, c)| Series {
                label: String::new(),
                points: pick(c).to_vec(),
                color: c.colour,
                mark: if k == 0 { Mark::Reference } else { Mark::Line },
            })
            .collect();
        panel
    };
    chart::svg(&[
        panel(
            format!("{scenario}: height coordinate"),
            Axis { label: "dH (Eq. 9)", range: range(|c| &c.height_difference), log: false },
            |c| &c.height_difference,
        ),
        // A load fraction is within [0, 1]: the whole range, so that the end states read at a glance.
        panel(
            format!("{scenario}: first block's load"),
            Axis { label: "FN_a / FT", range: (0.0, 1.0), log: false },
            |c| &c.load_fraction_a,
        ),
    ])
}

/// A worst check's fraction of its tolerance to `digits` decimals; a check that has no finite
/// fraction (a regime that differs) as the infinity sign.
pub fn fraction_label(fraction: f64, digits: usize) -> String {
    if fraction.is_finite() {
        format!("{fraction:.digits$}")
    } else {
        "\u{221e}".to_string()
    }
}

/// `text` in lines of at most `width` characters, broken at spaces (a longer word stands alone).
fn wrapped(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(line) if line.len() + 1 + word.len() <= width => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    engines: &[EngineColumn],
    rows: &[&[ConformanceCell]],
) -> Result<(), String> {
    chart::register_font();
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let title = ("sans-serif", 18).into_font();
    root.draw_text(
        "scenario x engine: the worst check as a fraction of its tolerance",
        &title.color(&BLACK),
        (10, 10),
    )
    .map_err(e)?;
    let text = ("sans-serif", 14).into_font();
    let small = ("sans-serif", 12).into_font();
    for (j, engine) in engines.iter().enumerate() {
        let x = NAMES_PX + COLUMN_PX * j as i32 + 8;
        root.draw_text(engine.name, &text.color(&BLACK), (x, 38)).map_err(e)?;
        for (k, line) in wrapped(&engine.version, VERSION_LINE_CHARS).iter().take(3).enumerate() {
            root.draw_text(line, &small.color(&RGBColor(90, 90, 90)), (x, 56 + 14 * k as i32)).map_err(e)?;
        }
    }
    for (i, row) in rows.iter().enumerate() {
        let y = HEADER_PX + ROW_PX * i as i32;
        root.draw_text(&row[0].scenario, &text.color(&BLACK), (10, y + 8)).map_err(e)?;
        for (j, cell) in row.iter().enumerate() {
            let x = NAMES_PX + COLUMN_PX * j as i32;
            root.draw(&Rectangle::new([(x, y), (x + COLUMN_PX - 4, y + ROW_PX - 4)], colour(cell).filled()))
                .map_err(e)?;
            let label = format!(
                "{} {}",
                cell.verdict.replace('_', " "),
                fraction_label(cell.worst_fraction_of_tolerance, 2)
            );
            root.draw_text(&label, &text.color(&WHITE), (x + 6, y + 7)).map_err(e)?;
        }
    }
    root.present().map_err(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(verdict: &str, fraction: f64) -> ConformanceCell {
        ConformanceCell {
            scenario: "s".into(),
            engine: "e".into(),
            verdict: verdict.into(),
            worst_fraction_of_tolerance: fraction,
            strokes_per_second: Some(10.0),
        }
    }

    #[test]
    fn a_release_is_wrapped_at_spaces_to_the_columns_width() {
        let lines = wrapped("Bullet 3.2.7 (PyBullet 3.2.7, API 202010061)", VERSION_LINE_CHARS);
        assert_eq!(lines, ["Bullet 3.2.7 (PyBullet", "3.2.7, API 202010061)"]);
        assert_eq!(wrapped("rapier3d-f64 0.36.1", VERSION_LINE_CHARS), ["rapier3d-f64 0.36.1"]);
        assert!(wrapped("MuJoCo 3.17.0 (Python bindings 3.17.0, Python 3.11.7)", VERSION_LINE_CHARS)
            .iter()
            .all(|l| l.len() <= VERSION_LINE_CHARS));
    }

    #[test]
    fn cells_run_green_to_red_with_the_fraction_and_set_disagreement_and_failure_apart() {
        assert_eq!(colour(&cell("agree", 0.0)), RGBColor(15, 157, 88));
        assert_eq!(colour(&cell("agree", 0.5)), RGBColor(244, 180, 0));
        assert_eq!(colour(&cell("agree", 1.0)), RGBColor(219, 68, 55));
        assert_eq!(colour(&cell("disagree", 0.3)), RGBColor(120, 20, 20));
        assert_eq!(colour(&cell("expected_failure", 4.3)), EXPECTED_FAILURE);
        assert_eq!(colour(&cell("expected_failure", f64::INFINITY)), EXPECTED_FAILURE);
        assert_eq!(colour(&cell("simulation_failed", 0.0)), RGBColor(160, 160, 160));
    }
}
