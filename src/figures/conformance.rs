//! `janus conformance --figure DIR`: the scenario x engine table as a figure, each cell coloured
//! by the worst check's fraction of its tolerance (green at 0, amber at 1/2, red at 1, dark red
//! beyond or when the engine disagrees, grey when it did not finish) and labelled with the
//! verdict and that fraction, each engine's column headed by its name and release;
//! `conformance.csv` holds the same cells.

use super::{chart, write, FigureError};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One scenario on one engine, as the table shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ConformanceCell {
    pub scenario: String,
    pub engine: &'static str,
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
        out.write_record([c.scenario.as_str(), c.engine, &c.verdict, &fraction, &speed])
            .expect("writing to memory");
    }
    String::from_utf8(out.into_inner().expect("writing to memory")).expect("CSV of UTF-8 text")
}

/// The cell's colour: the fraction on green-amber-red while the engine agrees, dark red when it
/// does not, grey when the run did not finish.
fn colour(cell: &ConformanceCell) -> RGBColor {
    let mix = |a: RGBColor, b: RGBColor, t: f64| {
        let channel = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * t).round() as u8;
        RGBColor(channel(a.0, b.0), channel(a.1, b.1), channel(a.2, b.2))
    };
    let (green, amber, red) = (RGBColor(15, 157, 88), RGBColor(244, 180, 0), RGBColor(219, 68, 55));
    match cell.verdict.as_str() {
        "agree" | "expected_failure" if cell.worst_fraction_of_tolerance.is_finite() => {
            let f = cell.worst_fraction_of_tolerance.clamp(0.0, 1.0);
            if f < 0.5 {
                mix(green, amber, 2.0 * f)
            } else {
                mix(amber, red, 2.0 * f - 1.0)
            }
        }
        "disagree" => RGBColor(120, 20, 20),
        _ => RGBColor(160, 160, 160),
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
            let label = format!("{} {:.2}", cell.verdict.replace('_', " "), cell.worst_fraction_of_tolerance);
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
            engine: "e",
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
        assert_eq!(colour(&cell("simulation_failed", 0.0)), RGBColor(160, 160, 160));
    }
}
