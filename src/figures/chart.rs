//! One small chart type for every figure: panels side by side, each with line series, marker
//! series and filled cells (the regime map, histograms), drawn to SVG and PNG alike. Log axes
//! are drawn as log10 of the data on a linear axis with 1eK tick labels, so one coordinate type
//! serves every panel.

use plotters::coord::Shift;
pub use plotters::prelude::SeriesLabelPosition;
use plotters::prelude::*;
use std::path::Path;

/// The font built into the binary, so text renders on a machine without system fonts.
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Block a blue, block b orange (as in the recordings); further series in these.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(66, 133, 244),
    RGBColor(244, 160, 0),
    RGBColor(15, 157, 88),
    RGBColor(219, 68, 55),
    RGBColor(123, 31, 162),
    RGBColor(0, 172, 193),
    RGBColor(97, 97, 97),
];

#[derive(Debug, Clone, Copy)]
pub struct Axis {
    pub label: &'static str,
    pub range: (f64, f64),
    pub log: bool,
}

#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    pub mark: Mark,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark {
    Line,
    /// A wide line, drawn first so that it shows under lines on top of it: the reference (the
    /// map) a model's line should lie on.
    Reference,
    /// A dot per point.
    Dots,
    /// A cross per point: a simulated rapier stroke over the map's curves.
    Crosses,
    /// A hollow ring per point: set apart from [`Mark::Dots`] in the same colour.
    Rings,
}

/// A filled rectangle in data coordinates.
#[derive(Debug, Clone, Copy)]
pub struct Cell {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub color: RGBColor,
}

#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub cells: Vec<Cell>,
    pub series: Vec<Series>,
    /// A line of text drawn under the title (a note such as "no member ran away").
    pub note: Option<String>,
    pub legend: SeriesLabelPosition,
}

impl Panel {
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Panel {
        Panel {
            title: title.into(),
            x,
            y,
            cells: Vec::new(),
            series: Vec::new(),
            note: None,
            legend: SeriesLabelPosition::UpperLeft,
        }
    }
}

pub(super) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| ())
            .expect("the built-in font is a valid TrueType font");
    });
}

/// The drawing's size [px]: 560 x 440 per panel, side by side.
fn size(panels: &[Panel]) -> (u32, u32) {
    (560 * panels.len() as u32, 440)
}

/// Writes `<stem>.svg` and `<stem>.png`.
/// A failure is (the file, what plotters said): drawing into a file fails only when the file
/// cannot be written.
pub fn save(panels: &[Panel], dir: &Path, stem: &str) -> Result<(), (std::path::PathBuf, String)> {
    register_font();
    let size = size(panels);
    let svg = dir.join(format!("{stem}.svg"));
    draw(SVGBackend::new(&svg, size).into_drawing_area(), panels).map_err(|e| (svg.clone(), e))?;
    let png = dir.join(format!("{stem}.png"));
    draw(BitMapBackend::new(&png, size).into_drawing_area(), panels).map_err(|e| (png.clone(), e))
}

/// The panels as one SVG document in memory (to inline in a page); an error is what plotters said.
pub fn svg(panels: &[Panel]) -> Result<String, String> {
    register_font();
    let mut out = String::new();
    draw(SVGBackend::with_string(&mut out, size(panels)).into_drawing_area(), panels)?;
    Ok(out)
}

/// A tick label: powers of ten on log axes (other log ticks unlabelled); plain numbers with as
/// many digits as they need on linear ones.
fn tick_label(v: f64, log: bool) -> String {
    if log {
        return if (v - v.round()).abs() < 1e-9 { format!("1e{}", v.round()) } else { String::new() };
    }
    match v.abs() {
        0.0 => "0".into(),
        a if a >= 1000.0 => format!("{v:.0}"),
        a if a < 0.01 => format!("{v:.1e}"),
        _ => format!("{}", (v * 1000.0).round() / 1000.0),
    }
}

fn to_axis(axis: &Axis, v: f64) -> f64 {
    if axis.log {
        v.log10()
    } else {
        v
    }
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, panels: &[Panel]) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    for (area, panel) in root.split_evenly((1, panels.len())).iter().zip(panels) {
        let (x0, x1) = (to_axis(&panel.x, panel.x.range.0), to_axis(&panel.x, panel.x.range.1));
        let (y0, y1) = (to_axis(&panel.y, panel.y.range.0), to_axis(&panel.y, panel.y.range.1));
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        let ticks = |log: bool| move |v: &f64| tick_label(*v, log);
        chart
            .configure_mesh()
            .x_desc(panel.x.label)
            .y_desc(panel.y.label)
            .x_label_formatter(&ticks(panel.x.log))
            .y_label_formatter(&ticks(panel.y.log))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(e)?;
        chart
            .draw_series(panel.cells.iter().map(|c| {
                let corner = |x: f64, y: f64| (to_axis(&panel.x, x), to_axis(&panel.y, y));
                Rectangle::new([corner(c.x.0, c.y.0), corner(c.x.1, c.y.1)], c.color.filled())
            }))
            .map_err(e)?;
        for s in &panel.series {
            let points: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter(|(x, y)| (!panel.x.log || *x > 0.0) && (!panel.y.log || *y > 0.0))
                .map(|&(x, y)| (to_axis(&panel.x, x), to_axis(&panel.y, y)))
                .collect();
            let color = s.color;
            let drawn = match s.mark {
                Mark::Dots => chart
                    .draw_series(points.into_iter().map(move |p| Circle::new(p, 3, color.filled())))
                    .map_err(e)?,
                Mark::Crosses => chart
                    .draw_series(points.into_iter().map(move |p| Cross::new(p, 4, color.stroke_width(2))))
                    .map_err(e)?,
                Mark::Rings => chart
                    .draw_series(points.into_iter().map(move |p| Circle::new(p, 4, color.stroke_width(2))))
                    .map_err(e)?,
                Mark::Line => chart.draw_series(LineSeries::new(points, color.stroke_width(2))).map_err(e)?,
                Mark::Reference => {
                    chart.draw_series(LineSeries::new(points, color.stroke_width(6))).map_err(e)?
                }
            };
            if !s.label.is_empty() {
                let mark = s.mark;
                drawn.label(&s.label).legend(move |(x, y)| -> DynElement<'static, _, _> {
                    match mark {
                        Mark::Line => {
                            PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)).into_dyn()
                        }
                        Mark::Reference => {
                            PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(6)).into_dyn()
                        }
                        Mark::Dots => Circle::new((x + 8, y), 3, color.filled()).into_dyn(),
                        Mark::Crosses => Cross::new((x + 8, y), 4, color.stroke_width(2)).into_dyn(),
                        Mark::Rings => Circle::new((x + 8, y), 4, color.stroke_width(2)).into_dyn(),
                    }
                });
            }
        }
        if panel.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .position(panel.legend.clone())
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(e)?;
        }
        if let Some(note) = &panel.note {
            area.draw_text(note, &("sans-serif", 13).into_text_style(area), (80, 40)).map_err(e)?;
        }
    }
    root.present().map_err(e)
}
