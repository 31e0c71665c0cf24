//! `janus conformance --html DIR`: the conformance report as one self-contained static page,
//! `DIR/index.html`, in the spirit of criterion's report: the engines with their releases and
//! colours, the routine's table and the scenario x engine table coloured as the figure
//! (`figures::conformance`), every expected failure linked to its finding, and per scenario every
//! model's trajectory against the map as inline SVG. With a baseline (an earlier run's report)
//! each cell whose verdict changed or whose worst check moved by more than a tenth of its
//! tolerance is outlined and listed ([`baseline`]).
//!
//! Nothing is fetched when the page is opened: styles and figures are inline, and the page's
//! Content-Security-Policy forbids every fetch, so a browser reports any that slips in as a
//! console error (the browser test looks for them). The HTML is built with maud: a compile-time
//! template checked by rustc, which escapes every interpolated string (scenario names, findings,
//! adapter messages) unless marked pre-escaped, as only the SVG plotters drew is.

pub mod baseline;

use crate::figures::conformance::{colour, fraction_label, model_colour, ConformanceCell, ModelCurves};
use crate::report::conformance::{CaseReport, ConformanceReport, ScenarioRun};
use baseline::Change;
use maud::{html, Markup, PreEscaped, DOCTYPE};
use plotters::style::RGBColor;
use std::path::{Path, PathBuf};

/// Every fetch forbidden; inline styles (the page's own and the SVG's) allowed.
const CONTENT_SECURITY_POLICY: &str = "default-src 'none'; style-src 'unsafe-inline'";

const STYLE: &str = "
body { font-family: sans-serif; margin: 1.5em; color: #212121; }
table { border-collapse: separate; border-spacing: 3px; }
th { text-align: left; font-weight: 600; padding: 4px 8px; vertical-align: bottom; max-width: 14em; }
th small { display: block; font-weight: normal; color: #616161; }
td small { display: block; opacity: 0.8; }
td { padding: 4px 8px; white-space: nowrap; }
td.cell { text-align: right; font-variant-numeric: tabular-nums; }
td.cell a { color: inherit; }
td.changed { outline: 3px solid #6a1b9a; outline-offset: -3px; }
td.changed::after { content: ' \\0394'; font-weight: bold; }
.swatch { display: inline-block; width: 1.6em; height: 0.7em; margin-right: 0.4em; vertical-align: middle; }
.key span { margin-right: 1.2em; white-space: nowrap; }
section.scenario { margin: 1.5em 0; }
section.scenario svg { max-width: 100%; height: auto; }
";

/// What the page shows.
pub struct PageInput<'a> {
    pub report: &'a ConformanceReport,
    /// Per scenario of the report, in its order: the scenario's name and every model's curves,
    /// the map's first (empty when no model iterated cycles).
    pub trajectories: &'a [(String, Vec<ModelCurves>)],
    /// The report of an earlier run and the file it came from.
    pub baseline: Option<(&'a Path, &'a ConformanceReport)>,
}

/// Writes `dir/index.html` (atomically: an earlier page stays whole if this fails) and returns
/// its path; an error says what failed and what to do.
pub fn write(dir: &Path, input: &PageInput) -> Result<PathBuf, String> {
    let page = render(input)?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create the folder: {e}", dir.display()))?;
    let path = dir.join("index.html");
    let failed = |e: std::io::Error| {
        format!("{}: cannot write the page: {e} (free space or fix permissions)", path.display())
    };
    crate::report::write_atomically(&path, |out| out.write_all(page.as_bytes())).map_err(failed)?;
    // Readable by all, as a page to publish is (the temporary file it was renamed from is 0600).
    std::fs::set_permissions(&path, std::os::unix::fs::PermissionsExt::from_mode(0o644)).map_err(failed)?;
    Ok(path)
}

/// The page as HTML text; an error is a trajectory plot plotters could not draw.
pub fn render(input: &PageInput) -> Result<String, String> {
    let report = input.report;
    let figures = input
        .trajectories
        .iter()
        .map(|(scenario, curves)| {
            let svg = if curves.is_empty() {
                None
            } else {
                Some(crate::figures::conformance::trajectories_svg(scenario, curves)?)
            };
            Ok((scenario.as_str(), curves.as_slice(), svg))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let changes = Changes::new(input);
    let findings: Vec<&ScenarioRun> = report.scenarios.iter().filter(|r| r.finding.is_some()).collect();
    let scenario_count = report.scenarios.len() / report.engines.len().max(1);
    let markup = html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                meta http-equiv="Content-Security-Policy" content=(CONTENT_SECURITY_POLICY);
                title { "janus conformance" }
                style { (PreEscaped(STYLE)) }
            }
            body {
                h1 { "janus conformance" }
                p {
                    "janus " (env!("CARGO_PKG_VERSION")) ": the conformance routine and "
                    (scenario_count) " scenarios on " (report.engines.len()) " engines, each against the paper's per-cycle map. "
                    "A number is the worst check as a fraction of its tolerance (above 1 fails)."
                }
                @if let Some((path, _)) = input.baseline {
                    p #baseline {
                        "Baseline: " code { (path.display()) } ". "
                        (changes.marked.len()) " cells changed (outlined, \u{394}): the verdict, or the worst check by more than "
                        (baseline::MOVED_FRACTION_OF_TOLERANCE) " of its tolerance."
                    }
                }
                h2 #engines { "Engines" }
                table {
                    tr { th { "colour" } th { "model" } th { "release" } th { "routine [s]" } }
                    tr { td { (swatch(model_colour("map"))) } td { "map" } td { "the paper's per-cycle map (the reference)" } td { "-" } }
                    @for engine in &report.engines {
                        tr {
                            td { (swatch(model_colour(&engine.engine))) }
                            td { (engine.engine) }
                            td { (engine.engine_version) }
                            td { (format!("{:.1}", engine.seconds)) }
                        }
                    }
                }
                h2 #routine { "The conformance routine" }
                p { "Each case's worst check as a fraction of its tolerance (src/rig/conformance.rs)." }
                table #routine-table {
                    tr { th { "case" } @for engine in &report.engines { th { (engine.engine) } } }
                    @for (k, case) in case_names(report).iter().enumerate() {
                        tr {
                            td { (case) }
                            @for (j, engine) in report.engines.iter().enumerate() {
                                @match engine.cases.get(k) {
                                    Some(c) => (case_cell(c, changes.of_case(j, k))),
                                    None => td.cell style=(cell_style(RGBColor(160, 160, 160))) title=[engine.failure.as_deref()] { "rig failed" },
                                }
                            }
                        }
                    }
                }
                h2 #scenarios { "Scenarios against the map" }
                p { "Verdict, the worst check as a fraction of its tolerance, and strokes simulated per second. "
                    "An expected failure links to its finding." }
                table #scenario-table {
                    tr {
                        th { "scenario" }
                        @for engine in &report.engines {
                            th { (swatch(model_colour(&engine.engine))) (engine.engine) small { (engine.engine_version) } }
                        }
                    }
                    @for (i, row) in report.scenarios.chunks(report.engines.len().max(1)).enumerate() {
                        tr {
                            td { a href=(format!("#s-{}", row[0].scenario)) { (row[0].scenario) } }
                            @for (j, run) in row.iter().enumerate() {
                                (scenario_cell(run, &findings, changes.of_scenario(i, j)))
                            }
                        }
                    }
                }
                @if !findings.is_empty() {
                    h2 #findings { "Expected failures" }
                    p { "Each is a named finding of docs/engine-findings.md with a test that passes while the defect is there "
                        "(src/compare/expected_failures.ron)." }
                    ol {
                        @for (k, run) in findings.iter().enumerate() {
                            li id=(format!("finding-{k}")) {
                                b { (run.engine) " on " (run.scenario) } ": " (run.finding.as_deref().unwrap_or_default())
                                @if let Some(check) = &run.worst_check {
                                    " Worst check " code { (check) } ", " (fraction_label(run.worst_fraction_of_tolerance, 3)) " of its tolerance."
                                }
                            }
                        }
                    }
                }
                @if input.baseline.is_some() {
                    h2 #changes { "Changes since the baseline" }
                    @if changes.marked.is_empty() { p { "None." } }
                    ul { @for line in &changes.marked { li { (line) } } }
                }
                h2 #trajectories { "Trajectories" }
                p { "Per scenario, dH (the height coordinate, Eq. 9: H_a - H_b for a pair, the spread for N blocks) "
                    "and the first block's load fraction against cycles, every model in its colour." }
                @for (scenario, curves, svg) in &figures {
                    section.scenario id=(format!("s-{scenario}")) {
                        h3 { (scenario) }
                        @match svg {
                            Some(svg) => {
                                p.key { @for c in *curves { span { (swatch(c.colour)) (c.model) } } }
                                (PreEscaped(svg))
                            }
                            None => p { "No model iterated cycles here." },
                        }
                    }
                }
            }
        }
    };
    Ok(markup.into_string())
}

/// The routine's case names, from the first engine that ran it.
fn case_names(report: &ConformanceReport) -> Vec<&str> {
    report
        .engines
        .iter()
        .find(|e| !e.cases.is_empty())
        .map_or(Vec::new(), |e| e.cases.iter().map(|c| c.case.as_str()).collect())
}

fn swatch(colour: RGBColor) -> Markup {
    html! { span.swatch style=(format!("background: {}", hex(colour))) {} }
}

fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// A cell's background, with black or white text, whichever reads better on it (WCAG luminance).
fn cell_style(background: RGBColor) -> String {
    let linear = |x: u8| {
        let c = f64::from(x) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let luminance =
        0.2126 * linear(background.0) + 0.7152 * linear(background.1) + 0.0722 * linear(background.2);
    let text = if luminance > 0.18 { "#000" } else { "#fff" };
    format!("background: {}; color: {text}", hex(background))
}

fn case_cell(case: &CaseReport, change: Option<Change>) -> Markup {
    let verdict = match case.status() {
        "pass" => "agree",
        "FAIL" => "disagree",
        _ => "unsupported",
    };
    let background = colour(&ConformanceCell {
        scenario: String::new(),
        engine: String::new(),
        verdict: verdict.into(),
        worst_fraction_of_tolerance: case.worst_fraction_of_tolerance,
        strokes_per_second: None,
    });
    let marked = change.as_ref().is_some_and(Change::is_marked);
    let title = case.unsupported.clone().or_else(|| change.filter(Change::is_marked).map(|c| c.describe()));
    html! {
        td.cell.changed[marked] style=(cell_style(background)) title=[title] {
            @if case.unsupported.is_some() { "unsupported" } @else {
                (case.status()) " " (fraction_label(case.worst_fraction_of_tolerance, 3))
            }
        }
    }
}

fn scenario_cell(run: &ScenarioRun, findings: &[&ScenarioRun], change: Option<Change>) -> Markup {
    let background = colour(&ConformanceCell {
        scenario: run.scenario.clone(),
        engine: run.engine.clone(),
        verdict: run.verdict_name(),
        worst_fraction_of_tolerance: run.worst_fraction_of_tolerance,
        strokes_per_second: run.strokes_per_second,
    });
    let marked = change.as_ref().is_some_and(Change::is_marked);
    let mut title = run.worst_check.clone().unwrap_or_default();
    if let Some(change) = change.filter(Change::is_marked) {
        title = format!("{title} ({})", change.describe());
    }
    let finding = findings.iter().position(|f| std::ptr::eq(*f, run));
    let label = format!(
        "{} {}",
        run.verdict_name().replace('_', " "),
        fraction_label(run.worst_fraction_of_tolerance, 3)
    );
    let speed = run.strokes_per_second.map_or("-".to_string(), |s| format!("{s:.1}/s"));
    html! {
        td.cell.changed[marked] style=(cell_style(background)) title=(title) {
            @match finding {
                Some(k) => a href=(format!("#finding-{k}")) { (label) },
                None => (label),
            }
            small { (speed) }
        }
    }
}

/// Every cell's change against the baseline (none without one), and a line per marked cell.
struct Changes {
    cases: Vec<Vec<Change>>,
    scenarios: Vec<Vec<Change>>,
    marked: Vec<String>,
}

impl Changes {
    fn new(input: &PageInput) -> Changes {
        let Some((_, old)) = input.baseline else {
            return Changes { cases: Vec::new(), scenarios: Vec::new(), marked: Vec::new() };
        };
        let report = input.report;
        let mut marked = Vec::new();
        let cases = report
            .engines
            .iter()
            .map(|e| {
                e.cases
                    .iter()
                    .map(|c| {
                        let change = baseline::of_case(old, &e.engine, c);
                        if change.is_marked() {
                            marked.push(format!(
                                "routine, {} on {}: now {} {:.3}, {}",
                                c.case,
                                e.engine,
                                c.status(),
                                c.worst_fraction_of_tolerance,
                                change.describe()
                            ));
                        }
                        change
                    })
                    .collect()
            })
            .collect();
        let scenarios = report
            .scenarios
            .chunks(report.engines.len().max(1))
            .map(|row| {
                row.iter()
                    .map(|r| {
                        let change = baseline::of_scenario(old, r);
                        if change.is_marked() {
                            marked.push(format!(
                                "{} on {}: now {} {:.3}, {}",
                                r.scenario,
                                r.engine,
                                r.verdict_name().replace('_', " "),
                                r.worst_fraction_of_tolerance,
                                change.describe()
                            ));
                        }
                        change
                    })
                    .collect()
            })
            .collect();
        Changes { cases, scenarios, marked }
    }

    /// Engine `engine`'s case `case` (`None` without a baseline).
    fn of_case(&self, engine: usize, case: usize) -> Option<Change> {
        self.cases.get(engine)?.get(case).cloned()
    }

    /// Scenario row `row`, engine column `engine` (`None` without a baseline).
    fn of_scenario(&self, row: usize, engine: usize) -> Option<Change> {
        self.scenarios.get(row)?.get(engine).cloned()
    }
}
