//! `janus figures`: the paper's Figs. 3, 4 and 5, the regime map, the variability study and N pads
//! on one platen (`arrays`), each
//! as SVG and PNG with its data as CSV beside it. Every number comes from the models and studies
//! of this crate (the map, the closed forms, sweeps); nothing is drawn that was not computed.

mod arrays;
mod chart;
pub mod conformance;

use crate::analytic::constrained;
use crate::analytic::dimensionless::{DimensionlessMap, MapState};
use crate::analytic::lanes;
use crate::execute::{execute, pool, Model, StopFlag};
use crate::observe::Unobserved;
use crate::outcome::ModelFailure;
use crate::scenario::Scenario;
use crate::study::{self, report, run, SweepError};
use crate::trajectory::Sample;
use chart::{Axis, Cell, Mark, Panel, Series, PALETTE};
use plotters::style::RGBColor;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What a figure run produced and how long each part took.
pub struct Made {
    pub files: Vec<PathBuf>,
    /// (what, seconds).
    pub timings: Vec<(String, f64)>,
}

/// The figures by name, in the order `make_all` makes them.
pub const NAMES: [&str; 6] = ["fig3", "fig4", "fig5", "regime_map", "variability", "arrays"];

/// What the figures run on.
pub struct Inputs<'a> {
    /// Threads for independent runs.
    pub threads: usize,
    /// The models the studies run: the map first, then the closed forms (the command line's
    /// registry).
    pub models: &'a [Box<dyn Model>],
    /// The rapier rig, if its simulated strokes are to be drawn over Figs. 3 and 5 and the arrays cascade.
    pub rig: Option<&'a dyn Model>,
}

/// Why a figure could not be made, each mapped to an exit status by the command line.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error("no figure named {0:?}; the figures are {names}", names = NAMES.join(", "))]
    Unknown(String),
    /// A built-in sweep file did not parse or validate.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A model's simulation blew up.
    #[error("{figure}: {failure}")]
    Simulation { figure: &'static str, failure: ModelFailure },
    #[error("{}: cannot write: {source} (free space or fix permissions, then run again)", path.display())]
    Write { path: PathBuf, source: std::io::Error },
    #[error("{}: cannot draw: {message} (free space or fix permissions, then run again)", path.display())]
    Draw { path: PathBuf, message: String },
}

type Maker = fn(&Path, &Inputs) -> Result<Vec<String>, FigureError>;

fn maker(name: &str) -> Option<Maker> {
    Some(match name {
        "fig3" => fig3,
        "fig4" => fig4,
        "fig5" => fig5,
        "regime_map" => regime_map,
        "variability" => variability,
        "arrays" => arrays::arrays,
        _ => return None,
    })
}

/// Makes one figure (see [`NAMES`]) in `dir` and returns the files it wrote.
pub fn make(name: &str, dir: &Path, inputs: &Inputs) -> Result<Vec<PathBuf>, FigureError> {
    let make = maker(name).ok_or_else(|| FigureError::Unknown(name.to_string()))?;
    std::fs::create_dir_all(dir).map_err(|source| FigureError::Write { path: dir.to_path_buf(), source })?;
    Ok(make(dir, inputs)?.into_iter().map(|f| dir.join(f)).collect())
}

/// The figures in two lanes made at the same time: the arrays cascade's rig run (one scenario,
/// one thread, ~25 s) and Fig. 5's left a core idle while they ran one after another; the other
/// lane's maps and sweeps fill it. About as much work in each (measured one after another here:
/// fig5 + arrays 33 s, the rest 39 s).
const FIGURE_LANES: [&[&str]; 2] = [&["fig5", "arrays"], &["fig3", "fig4", "regime_map", "variability"]];

/// Makes every figure in `dir`, the two [`FIGURE_LANES`] at once; files and timings come in [`NAMES`]
/// order whatever finishes first. `progress` is told each figure's name as it starts. On a failure
/// the other lane still finishes what it started; the first failure in [`NAMES`] order is returned.
pub fn make_all(dir: &Path, inputs: &Inputs, progress: impl FnMut(&str) + Send) -> Result<Made, FigureError> {
    let progress = std::sync::Mutex::new(progress);
    let made_in_lanes = std::thread::scope(|scope| {
        let lanes = FIGURE_LANES.map(|names| {
            let progress = &progress;
            scope.spawn(move || {
                let mut made = Vec::new();
                for &name in names {
                    (progress.lock().expect("no lane panics holding it"))(name);
                    let started = Instant::now();
                    let files = make(name, dir, inputs);
                    let failed = files.is_err();
                    made.push((name, files, started.elapsed().as_secs_f64()));
                    if failed {
                        break;
                    }
                }
                made
            })
        });
        lanes.map(|lane| lane.join().expect("a figure lane does not panic"))
    });
    let mut by_name: Vec<_> = made_in_lanes.into_iter().flatten().collect();
    by_name.sort_by_key(|(name, ..)| NAMES.iter().position(|n| n == name));
    let mut made = Made { files: Vec::new(), timings: Vec::new() };
    for (name, files, seconds) in by_name {
        made.files.extend(files?);
        made.timings.push((name.to_string(), seconds));
    }
    Ok(made)
}

fn write(dir: &Path, name: &str, text: String) -> Result<String, FigureError> {
    crate::report::write_atomically(&dir.join(name), |out| out.write_all(text.as_bytes()))
        .map_err(|source| FigureError::Write { path: dir.join(name), source })?;
    Ok(name.to_string())
}

fn save(panels: &[Panel], dir: &Path, stem: &str) -> Result<Vec<String>, FigureError> {
    chart::save(panels, dir, stem).map_err(|(path, message)| FigureError::Draw { path, message })?;
    Ok(vec![format!("{stem}.svg"), format!("{stem}.png")])
}

/// The Table 1 rig with a friction pair and a wear rate.
fn table1(mu_b: f64, dmu: f64, wear_rate: f64) -> Scenario {
    let mut s = Scenario::table1();
    (s.blocks[0].friction, s.blocks[1].friction) = (mu_b - dmu, mu_b);
    s.rig.wear_rate_mm3_per_n_mm = wear_rate;
    s
}

const BILLION: u64 = 1_000_000_000;
/// How far the rig's strokes are drawn on Fig. 3.
const RIG_CYCLES: u64 = 300_000;

/// Fig. 3: H_a, H_b and the load split on the Table 1 rig (Xs = 5e-4) for mu_b below, at and
/// above 1/2, a billion exact cycles each.
fn fig3(dir: &Path, inputs: &Inputs) -> Result<Vec<String>, FigureError> {
    let cases = [(0.40, 0.05), (0.50, 0.05), (0.60, 0.05)];
    let scenarios: Vec<Scenario> = cases
        .iter()
        .map(|&(mu_b, dmu)| Scenario { cycles: BILLION.into(), ..table1(mu_b, dmu, 1e-5) })
        .collect();
    let maps: Vec<DimensionlessMap> = scenarios.iter().map(|s| DimensionlessMap::new(&s.params())).collect();
    let runs = lanes::run_all(&maps, BILLION, inputs.threads);
    // The rig to RIG_CYCLES only: spread over 1e9 cycles, cycle jumping's error budget leaves a
    // steady-wear rig's batches at a few cycles (its per-stroke rate scatter exceeds the share),
    // so a billion cycles would take about as many strokes. By 3e5 cycles every case has
    // bifurcated.
    let rig_scenarios: Vec<Scenario> =
        scenarios.iter().map(|s| Scenario { cycles: RIG_CYCLES.into(), ..s.clone() }).collect();
    let rig_runs = run_rig(inputs, &rig_scenarios, "fig3")?;
    let mut csv = String::from("friction_b,friction_difference,cycle,height_a,height_b,load_fraction_a\n");
    let cycles = Axis { label: "cycles", range: (1.0, 1e9), log: true };
    let mut heights = Panel::new(
        "Fig. 3a: H_a (solid) and H_b",
        cycles,
        Axis { label: "H = kN h / FT", range: (1e-4, 1e6), log: true },
    );
    let mut loads = Panel::new(
        "Fig. 3b: FN_a/FT (line) and FN_b/FT",
        cycles,
        Axis { label: "load fraction", range: (0.0, 1.0), log: false },
    );
    loads.legend = chart::SeriesLabelPosition::MiddleLeft;
    for (k, ((mu_b, dmu), states)) in cases.iter().zip(&runs).enumerate() {
        let load = |s: &MapState| maps[k].load_fraction_a(s.height_difference());
        for s in states {
            csv += &format!("{mu_b},{dmu},{},{},{},{}\n", s.cycle, s.heights()[0], s.heights()[1], load(s));
        }
        let color = PALETTE[k];
        let series = |label: String, f: &dyn Fn(&MapState) -> f64, mark| Series {
            label,
            points: states.iter().map(|s| (s.cycle as f64, f(s))).collect(),
            color,
            mark,
        };
        heights.series.push(series(format!("mu_b = {mu_b}: H_a"), &|s| s.heights()[0], Mark::Line));
        heights.series.push(series(String::new(), &|s| s.heights()[1], Mark::Dots));
        loads.series.push(series(format!("mu_b = {mu_b}: FN_a/FT"), &load, Mark::Line));
        loads.series.push(series(String::new(), &|s| 1.0 - load(s), Mark::Dots));
    }
    let mut rig_csv =
        String::from("friction_b,friction_difference,cycle,height_a,height_b,load_fraction_a\n");
    for (k, ((mu_b, dmu), strokes)) in cases.iter().zip(&rig_runs).enumerate() {
        for s in strokes {
            rig_csv += &format!(
                "{mu_b},{dmu},{},{},{},{}\n",
                s.cycle,
                s.blocks[0].height,
                s.blocks[1].height,
                s.load_fraction_a()
            );
        }
        let label = if k == 0 { "rapier strokes to 3e5 cycles (crosses)".to_string() } else { String::new() };
        let crosses = |label: String, f: &dyn Fn(&Sample) -> f64| Series {
            label,
            points: strokes.iter().map(|s| (s.cycle as f64, f(s))).collect(),
            color: PALETTE[k],
            mark: Mark::Crosses,
        };
        heights.series.push(crosses(label.clone(), &|s| s.blocks[0].height));
        heights.series.push(crosses(String::new(), &|s| s.blocks[1].height));
        loads.series.push(crosses(label, &|s| s.load_fraction_a()));
        loads.series.push(crosses(String::new(), &|s| 1.0 - s.load_fraction_a()));
    }
    let mut files = save(&[heights, loads], dir, "fig3")?;
    files.push(write(dir, "fig3.csv", csv)?);
    if inputs.rig.is_some() {
        files.push(write(dir, "fig3_rapier.csv", rig_csv)?);
    }
    Ok(files)
}

/// Fig. 4: mu_b = 0.95, dmu = 0.05, K from 1e-3 to 1e-9 mm^3/(N mm), a billion exact cycles each.
fn fig4(dir: &Path, inputs: &Inputs) -> Result<Vec<String>, FigureError> {
    let rates: Vec<f64> = (3..=9).map(|k| 10f64.powi(-k)).collect();
    let maps: Vec<DimensionlessMap> =
        rates.iter().map(|&k| DimensionlessMap::new(&table1(0.95, 0.05, k).params())).collect();
    let runs = lanes::run_all(&maps, BILLION, inputs.threads);
    let mut csv = String::from("wear_rate,cycle,height_a,height_b\n");
    let mut panel = Panel::new(
        "Fig. 4: H_a (line) and H_b (markers), K = 1e-3 .. 1e-9",
        Axis { label: "cycles", range: (1.0, 1e9), log: true },
        Axis { label: "H = kN h / FT", range: (1e-9, 10.0), log: true },
    );
    for (k, (rate, states)) in rates.iter().zip(&runs).enumerate() {
        for s in states {
            csv += &format!("{rate:e},{},{},{}\n", s.cycle, s.heights()[0], s.heights()[1]);
        }
        let points = |h: usize| states.iter().map(|s| (s.cycle as f64, s.heights()[h])).collect();
        let color = PALETTE[k % PALETTE.len()];
        panel.series.push(Series {
            label: format!("K = {rate:e}"),
            points: points(0),
            color,
            mark: Mark::Line,
        });
        panel.series.push(Series { label: String::new(), points: points(1), color, mark: Mark::Dots });
    }
    panel.legend = chart::SeriesLabelPosition::LowerRight;
    let mut files = save(&[panel], dir, "fig4")?;
    files.push(write(dir, "fig4.csv", csv)?);
    Ok(files)
}

/// Fig. 5: block b constrained (Sect. 2.4): (a) block a's wear per cycle and (b) H_a, map and
/// Eq. 23; (c) Ns against So* for three Xs, Eq. 24 as curves and the map as points.
fn fig5(dir: &Path, inputs: &Inputs) -> Result<Vec<String>, FigureError> {
    let map_model = inputs.models.first().expect("the map is the first model").as_ref();
    let constrained_scenario = |mu_a: f64, wear_rate: f64, cycles: u64| {
        let mut s = table1(0.95, 0.95 - mu_a, wear_rate);
        s.blocks[1].constrained = true;
        s.cycles = cycles.into();
        s
    };
    let run_map =
        |s: &Scenario| execute(map_model, s, &mut Unobserved, &StopFlag::new()).map_err(simulation("fig5"));
    let s = constrained_scenario(0.90, 1e-5, 60_000);
    let run = run_map(&s)?;
    let rig_strokes = run_rig(inputs, std::slice::from_ref(&s), "fig5")?.pop().unwrap_or_default();
    let solution = constrained::solve(&s.params()).expect("one block is constrained");
    let samples = run.trajectory.as_ref().expect("the map has a trajectory").samples().to_vec();
    let cycles = Axis { label: "cycles", range: (0.0, 60_000.0), log: false };
    let mut wear = Panel::new(
        "Fig. 5a: wear of block a per cycle (dH_a)",
        cycles,
        Axis { label: "dH_a per cycle", range: (0.0, 2e-4), log: false },
    );
    wear.series.push(Series {
        label: "map".into(),
        points: samples.iter().map(|p| (p.cycle as f64, p.blocks[0].wear_per_cycle)).collect(),
        color: PALETTE[0],
        mark: Mark::Line,
    });
    let mut height = Panel::new(
        "Fig. 5b: H_a, block b constrained",
        cycles,
        Axis { label: "H_a", range: (0.0, 1.05), log: false },
    );
    height.series.push(Series {
        label: "map".into(),
        points: samples.iter().map(|p| (p.cycle as f64, p.blocks[0].height)).collect(),
        color: PALETTE[0],
        mark: Mark::Line,
    });
    height.series.push(Series {
        label: "Eq. 23".into(),
        points: (0..=60)
            .map(|k| (k as f64 * 1000.0, solution.height_difference(k as f64 * 1000.0)))
            .collect(),
        color: PALETTE[1],
        mark: Mark::Dots,
    });
    let mut rig_csv = String::from("cycle,wear_per_cycle_a,height_a\n");
    for p in &rig_strokes {
        rig_csv += &format!("{},{},{}\n", p.cycle, p.blocks[0].wear_per_cycle, p.blocks[0].height);
    }
    if !rig_strokes.is_empty() {
        let crosses = |f: fn(&Sample) -> f64| Series {
            label: "rapier strokes".into(),
            points: rig_strokes.iter().map(|p| (p.cycle as f64, f(p))).collect(),
            color: PALETTE[2],
            mark: Mark::Crosses,
        };
        wear.series.push(crosses(|p| p.blocks[0].wear_per_cycle));
        height.series.push(crosses(|p| p.blocks[0].height));
    }
    let mut csv = String::from("so_star,xs,time_constant_cycles_eq24,time_constant_cycles_map\n");
    let mut ns = Panel::new(
        "Fig. 5c: Ns against So* (Eq. 24 lines, map points)",
        Axis { label: "So*", range: (0.0, 1.0), log: false },
        Axis { label: "Ns [cycles]", range: (1e1, 1e6), log: true },
    );
    for (k, xs) in [5e-4, 5e-3, 5e-2].into_iter().enumerate() {
        let wear_rate = xs * 100.0 / (100.0 * 50.0); // K = Xs A / (kN L) on the Table 1 rig
        let (mut curve, mut points) = (Vec::new(), Vec::new());
        for i in 1..=19 {
            let so_star = i as f64 * 0.05; // FT/(L kL) = 2, so So* = 1 - mu_a
            let s0 = constrained_scenario(1.0 - so_star, wear_rate, 1);
            let eq24 = constrained::solve(&s0.params())
                .and_then(|c| c.time_constant_cycles())
                .expect("block a slips");
            let run = run_map(&constrained_scenario(1.0 - so_star, wear_rate, (20.0 * eq24) as u64 + 100))?;
            let map_ns = run.outcome.time_constant_cycles.unwrap_or(f64::NAN);
            csv += &format!("{so_star},{xs},{eq24},{map_ns}\n");
            curve.push((so_star, eq24));
            points.push((so_star, map_ns));
        }
        ns.series.push(Series {
            label: format!("Xs = {xs:e}"),
            points: curve,
            color: PALETTE[k],
            mark: Mark::Line,
        });
        ns.series.push(Series { label: String::new(), points, color: PALETTE[k], mark: Mark::Dots });
    }
    (wear.legend, height.legend, ns.legend) = (
        chart::SeriesLabelPosition::UpperRight,
        chart::SeriesLabelPosition::LowerRight,
        chart::SeriesLabelPosition::UpperRight,
    );
    let mut files = save(&[wear, height, ns], dir, "fig5")?;
    files.push(write(dir, "fig5.csv", csv)?);
    if inputs.rig.is_some() {
        files.push(write(dir, "fig5_rapier.csv", rig_csv)?);
    }
    Ok(files)
}

/// A model failure inside `figure`.
fn simulation(figure: &'static str) -> impl Fn(ModelFailure) -> FigureError {
    move |failure| FigureError::Simulation { figure, failure }
}

/// The rig's simulated strokes on each scenario, run side by side on up to `inputs.threads`
/// threads; none without a rig.
fn run_rig(
    inputs: &Inputs,
    scenarios: &[Scenario],
    figure: &'static str,
) -> Result<Vec<Vec<Sample>>, FigureError> {
    let Some(rig) = inputs.rig else { return Ok(Vec::new()) };
    pool::map_in_order(inputs.threads, scenarios, |s| {
        execute(rig, s, &mut Unobserved, &StopFlag::new())
            .map(|r| r.trajectory.map(|t| t.samples().to_vec()).unwrap_or_default())
            .map_err(simulation(figure))
    })
    .into_iter()
    .collect()
}

/// Runs a sweep and returns its members' records and CSV text.
fn sweep(
    sweep: &study::Sweep,
    threads: usize,
    models: &[Box<dyn Model>],
) -> Result<(Vec<report::MemberRecord>, String), FigureError> {
    let members: Vec<&study::definition::Member> = sweep.members.iter().collect();
    let results = run::run(sweep, &members, models, threads, &StopFlag::new(), |_| {});
    let records: Vec<report::MemberRecord> = results
        .iter()
        .map(|r| report::MemberRecord::parse(&report::member_line(r)).expect("a member line parses back"))
        .collect();
    let names: Vec<String> = models.iter().map(|m| m.id().name().to_string()).collect();
    let mut csv = Vec::new();
    report::write_csv(&sweep.parameter_paths, &names, &records, &mut csv)
        .expect("writing to memory cannot fail");
    Ok((records, String::from_utf8(csv).expect("CSV is UTF-8")))
}

/// Blue for steady wear, orange for zero wear, green for unbounded wear, darker the longer the
/// time constant; grey when the map had not settled.
fn regime_color(r: &report::MemberRecord) -> RGBColor {
    let Some(map) = r.models.get("map") else { return RGBColor(200, 200, 200) };
    let shade = map.time_constant_cycles.map_or(0.5, |t| ((t.log10() - 3.0) / 3.0).clamp(0.0, 1.0));
    let mix = |light: f64, dark: f64| (light + (dark - light) * shade) as u8;
    match map.regime {
        crate::outcome::Regime::SteadyWear => RGBColor(mix(180.0, 20.0), mix(205.0, 70.0), mix(250.0, 170.0)),
        crate::outcome::Regime::ZeroWear => RGBColor(mix(255.0, 170.0), mix(215.0, 90.0), mix(160.0, 0.0)),
        crate::outcome::Regime::UnboundedWear => {
            RGBColor(mix(170.0, 20.0), mix(230.0, 120.0), mix(170.0, 40.0))
        }
        crate::outcome::Regime::Undecided => RGBColor(200, 200, 200),
    }
}

fn number(r: &report::MemberRecord, path: &str) -> f64 {
    r.parameters.get(path).and_then(|v| v.as_f64()).expect("the sweep sets this path")
}

const REGIME_MAP: &str = include_str!("../../scenarios/regime_map.ron");

/// The regime map's sweep moved to FT/(L kL) from 0.5 to 4 through kL (FT = 1000 N, L = 50 mm)
/// at dmu = 0.05, with 41 values of mu_b over the same range: built from the parsed sweep, so a
/// reformatted file cannot change what is plotted.
fn over_load_ratio(mut file: study::definition::SweepFile) -> study::definition::SweepFile {
    use study::definition::{Axis as SweepAxis, Values};
    let rig = file.base.rig.clone();
    let stiffness: Vec<f64> =
        (0..15).map(|i| rig.total_load_n / (rig.stroke_mm * (0.5 + 0.25 * i as f64))).collect();
    let friction_b = file
        .grid
        .as_ref()
        .and_then(|axes| axes.iter().find(|a| a.parameter == "b.friction"))
        .map(|a| match a.values {
            Values::Range { from, to, .. } => Values::Range { from, to, steps: 41 },
            ref other => other.clone(),
        })
        .expect("regime_map.ron has a b.friction axis");
    file.name = "regime_map_load_ratio".into();
    file.grid = Some(vec![
        SweepAxis { parameter: "b.friction".into(), values: friction_b },
        SweepAxis { parameter: "rig.lateral_stiffness".into(), values: Values::List(stiffness) },
        SweepAxis { parameter: "friction_difference".into(), values: Values::List(vec![0.05]) },
    ]);
    file
}

/// The regime map: regime per (mu_b, dmu) cell shaded by time constant, with the criterion
/// mu_b FT = kL L; and the same over FT/(L kL), where the criterion moves (mu_b = L kL / FT).
fn regime_map(dir: &Path, inputs: &Inputs) -> Result<Vec<String>, FigureError> {
    let (threads, models) = (inputs.threads, inputs.models);
    let shipped = study::Sweep::from_ron(REGIME_MAP, "scenarios/regime_map.ron")?;
    let (records, csv) = sweep(&shipped, threads, models)?;
    let mut grid = Panel::new(
        "Regime map (blue steady, orange zero wear; darker: longer Ns)",
        Axis { label: "mu_b", range: (0.1, 1.0), log: false },
        Axis { label: "dmu", range: (0.0, 0.12), log: false },
    );
    let dmus = [0.01, 0.05, 0.10];
    for r in &records {
        let (mu_b, dmu) = (number(r, "b.friction"), number(r, "friction_difference"));
        let row = dmus.iter().position(|d| (d - dmu).abs() < 1e-9).unwrap_or(0) as f64;
        grid.cells.push(Cell {
            x: (mu_b - 0.005, mu_b + 0.005),
            y: (0.01 + 0.035 * row, 0.04 + 0.035 * row),
            color: regime_color(r),
        });
    }
    grid.series.push(Series {
        label: "criterion mu_b FT = kL L".into(),
        points: vec![(0.5, 0.0), (0.5, 0.12)],
        color: RGBColor(0, 0, 0),
        mark: Mark::Line,
    });
    grid.note = Some("rows: dmu = 0.01, 0.05, 0.10".into());
    grid.legend = chart::SeriesLabelPosition::UpperRight;

    let load_ratio =
        study::Sweep::from_definition(over_load_ratio(shipped.file), "regime map over FT/(L kL)")?;
    let (moved, moved_csv) = sweep(&load_ratio, threads, models)?;
    let mut over_ratio = Panel::new(
        "The criterion moves with FT/(L kL) (dmu = 0.05)",
        Axis { label: "FT/(L kL)", range: (0.4, 4.1), log: false },
        Axis { label: "mu_b", range: (0.1, 1.0), log: false },
    );
    for r in &moved {
        let ratio = 1000.0 / (50.0 * number(r, "rig.lateral_stiffness"));
        let mu_b = number(r, "b.friction");
        over_ratio.cells.push(Cell {
            x: (ratio - 0.125, ratio + 0.125),
            y: (mu_b - 0.01, mu_b + 0.01),
            color: regime_color(r),
        });
    }
    over_ratio.series.push(Series {
        label: "criterion mu_b = L kL / FT".into(),
        points: (0..=100)
            .map(|i| 0.5 + 0.035 * i as f64)
            .map(|x| (x, 1.0 / x))
            .filter(|p| p.1 <= 1.0)
            .collect(),
        color: RGBColor(0, 0, 0),
        mark: Mark::Line,
    });
    over_ratio.legend = chart::SeriesLabelPosition::UpperRight;
    let mut files = save(&[grid, over_ratio], dir, "regime_map")?;
    files.push(write(dir, "regime_map.csv", csv)?);
    files.push(write(dir, "regime_map_load_ratio.csv", moved_csv)?);
    Ok(files)
}

/// Sect. 4: histograms of runaway_cycles over 1000 scattered rigs above the criterion, beside the
/// same scatter below it, where no rig runs away: there, the histogram of the steady splits the
/// scattered rigs settle at (FN_a/FT).
fn variability(dir: &Path, inputs: &Inputs) -> Result<Vec<String>, FigureError> {
    let (threads, models) = (inputs.threads, inputs.models);
    let mut panels = Vec::new();
    let mut files = Vec::new();
    for (text, name) in [
        (include_str!("../../scenarios/variability.ron"), "variability"),
        (include_str!("../../scenarios/variability_below.ron"), "variability_below"),
    ] {
        let study_sweep = study::Sweep::from_ron(text, &format!("scenarios/{name}.ron"))?;
        let (records, csv) = sweep(&study_sweep, threads, models)?;
        files.push(write(dir, &format!("{name}.csv"), csv)?);
        let map_outcomes: Vec<&crate::outcome::Outcome> =
            records.iter().filter_map(|r| r.models.get("map")).collect();
        let runaway: Vec<f64> =
            map_outcomes.iter().filter_map(|m| m.runaway_cycles).map(|c| c as f64).collect();
        let mu = study_sweep.file.base.blocks[1].friction;
        let panel = if runaway.is_empty() {
            let steady: Vec<f64> = map_outcomes
                .iter()
                .filter(|m| m.regime == crate::outcome::Regime::SteadyWear)
                .filter_map(|m| m.final_load_fraction_a)
                .collect();
            let mut panel = histogram(
                format!("steady splits, mu = {mu} both, {} rigs", records.len()),
                "final FN_a/FT",
                &steady,
                (0.15, 0.85),
            );
            panel.note =
                Some(format!("no rig ran away; {} of {} in steady wear", steady.len(), records.len()));
            panel
        } else {
            histogram(
                format!("runaway cycles, mu = {mu} both, {} rigs", records.len()),
                "runaway_cycles",
                &runaway,
                (0.0, 50_000.0),
            )
        };
        panels.push(panel);
    }
    let (panel, csv) = carrying_pads(threads, models)?;
    panels.push(panel);
    files.push(write(dir, "variability_array.csv", csv)?);
    files.extend(save(&panels, dir, "variability")?);
    Ok(files)
}

/// The array case: how many of `scenarios/variability_array.ron`'s eight scattered pads carry
/// load at the end (the map's `carrying_blocks`), one bar per count.
fn carrying_pads(threads: usize, models: &[Box<dyn Model>]) -> Result<(Panel, String), FigureError> {
    let text = include_str!("../../scenarios/variability_array.ron");
    let study_sweep = study::Sweep::from_ron(text, "scenarios/variability_array.ron")?;
    let (records, csv) = sweep(&study_sweep, threads, models)?;
    let pads = study_sweep.file.base.blocks.len();
    let carrying: Vec<usize> = records.iter().filter_map(|r| r.models.get("map")?.carrying_blocks).collect();
    let counts: Vec<usize> = (0..=pads).map(|n| carrying.iter().filter(|&&c| c == n).count()).collect();
    let fullest = counts.iter().copied().max().unwrap_or(0) as f64;
    let cycles = study_sweep.file.base.cycles.count();
    let mut panel = Panel::new(
        format!("{pads} scattered pads (mu 0.95), {} carriers: after {cycles:e} cycles", records.len()),
        Axis { label: "carrying pads", range: (0.5, pads as f64 + 0.5), log: false },
        Axis { label: "carriers", range: (0.0, (1.15 * fullest).max(10.0).ceil()), log: false },
    );
    for (n, &count) in counts.iter().enumerate().skip(1) {
        let x = n as f64;
        panel.cells.push(Cell { x: (x - 0.35, x + 0.35), y: (0.0, count as f64), color: PALETTE[0] });
    }
    let most = counts.iter().enumerate().max_by_key(|(_, c)| **c).map_or(0, |(n, _)| n);
    panel.note = Some(format!("{} of {} with {most} pads carrying", counts[most], records.len()));
    Ok((panel, csv))
}

/// 25 bins over `range`, the count of rigs per bin; the count axis fits the fullest bin.
fn histogram(title: String, label: &'static str, values: &[f64], range: (f64, f64)) -> Panel {
    let width = (range.1 - range.0) / 25.0;
    let bins: Vec<(f64, f64)> = (0..25)
        .map(|bin| {
            let lo = range.0 + bin as f64 * width;
            (lo, values.iter().filter(|&&c| c >= lo && c < lo + width).count() as f64)
        })
        .collect();
    let fullest = bins.iter().map(|b| b.1).fold(0.0, f64::max);
    let rigs = Axis { label: "rigs", range: (0.0, (1.15 * fullest).max(10.0).ceil()), log: false };
    let mut panel = Panel::new(title, Axis { label, range, log: false }, rigs);
    for (lo, count) in bins {
        panel.cells.push(Cell { x: (lo, lo + width * 0.9), y: (0.0, count), color: PALETTE[0] });
    }
    panel
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_figure_is_made_in_exactly_one_lane() {
        let mut in_lanes: Vec<&str> = FIGURE_LANES.concat();
        in_lanes.sort();
        let mut names = NAMES.to_vec();
        names.sort();
        assert_eq!(in_lanes, names);
    }

    #[test]
    fn the_load_ratio_panel_sweeps_the_parsed_regime_map_over_lateral_stiffness() {
        let shipped = study::Sweep::from_ron(REGIME_MAP, "regime_map.ron").unwrap();
        let moved = study::Sweep::from_definition(over_load_ratio(shipped.file.clone()), "t").unwrap();
        assert_eq!(moved.parameter_paths, ["b.friction", "rig.lateral_stiffness", "friction_difference"]);
        assert_eq!(moved.members.len(), 41 * 15);
        let first = &moved.members[0].scenario;
        assert_eq!(
            first.blocks[1].friction, shipped.members[0].scenario.blocks[1].friction,
            "same mu_b range"
        );
        let ratio = |s: &Scenario| s.rig.total_load_n / (s.rig.stroke_mm * s.rig.lateral_stiffness_n_per_mm);
        assert!(
            (ratio(first) - 0.5).abs() < 1e-12 && (ratio(&moved.members[14].scenario) - 4.0).abs() < 1e-12
        );
        assert!((first.blocks[1].friction - first.blocks[0].friction - 0.05).abs() < 1e-12, "dmu = 0.05");
    }
}
