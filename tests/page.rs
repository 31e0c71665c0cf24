//! The conformance page (`janus conformance --html DIR --baseline OLD.json`, src/page): which cells
//! it marks against a baseline, its errors, and (ignored: it needs Debian's Chromium,
//! `bash scripts/install-chromium.sh`; .ci/run installs it) that a real browser renders its
//! tables and figures with nothing fetched and no console errors.

use janus::figures::conformance::{colour, model_colour, ConformanceCell};
use serde_json::Value;
use std::path::Path;

mod common;
use common::{janus, text};

/// `janus conformance --engines rapier` on the fixtures, with a report and a page in `dir`.
fn conformance(dir: &Path, page: &str, extra: &[&str]) -> std::process::Output {
    let report = dir.join(format!("{page}.json"));
    let html = dir.join(page);
    let mut args = vec![
        "conformance",
        "--engines",
        "rapier",
        "tests/fixtures/fast_wear.ron",
        "scenarios/tilting_pair.ron",
        "--report",
        report.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
    ];
    args.extend(extra);
    janus(&args)
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_page_marks_exactly_the_cells_whose_verdict_changed_or_moved_past_a_tenth_of_a_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let first = conformance(dir.path(), "first", &[]);
    assert_eq!(first.status.code(), Some(0), "{}{}", text(&first.stdout), text(&first.stderr));
    let page = read(&dir.path().join("first/index.html"));
    assert!(page.contains(r#"id="routine-table""#) && page.contains(r#"id="scenario-table""#), "{page}");
    assert_eq!(page.matches("<svg").count(), 2, "a figure per scenario");
    assert!(page.contains(r#"id="s-fast_wear""#) && page.contains(r##"href="#s-tilting_pair""##));
    assert!(!page.contains(r#"class="cell changed""#), "nothing is marked without a baseline");

    // The baseline: the first run's report with three cells edited as an earlier release's might
    // read. The scenario's verdict differs; a case's worst check moved by 0.3 of its tolerance;
    // another's by 0.05, under the tenth that marks it.
    let mut baseline: Value = serde_json::from_str(&read(&dir.path().join("first.json"))).unwrap();
    baseline["scenarios"][0]["verdict"] = "disagree".into();
    baseline["scenarios"][0]["worst_fraction_of_tolerance"] = 1.5.into();
    let cases = baseline["engines"][0]["cases"].as_array_mut().unwrap();
    let moved = cases[0]["case"].as_str().unwrap().to_string();
    let was = cases[0]["worst_fraction_of_tolerance"].as_f64().unwrap();
    cases[0]["worst_fraction_of_tolerance"] = (was + 0.3).into();
    let nudged = cases[1]["worst_fraction_of_tolerance"].as_f64().unwrap();
    cases[1]["worst_fraction_of_tolerance"] = (nudged + 0.05).into();
    let baseline_path = dir.path().join("baseline.json");
    std::fs::write(&baseline_path, serde_json::to_string(&baseline).unwrap()).unwrap();

    let second = conformance(dir.path(), "second", &["--baseline", baseline_path.to_str().unwrap()]);
    assert_eq!(second.status.code(), Some(0), "{}", text(&second.stderr));
    let page = read(&dir.path().join("second/index.html"));
    assert_eq!(page.matches(r#"class="cell changed""#).count(), 2, "{page}");
    assert!(page.contains("2 cells changed"), "{page}");
    assert!(page.contains("fast_wear on rapier: now agree") && page.contains("was disagree 1.500"), "{page}");
    assert!(page.contains(&format!("routine, {moved} on rapier: now pass")), "{page}");
    assert!(page.contains(&format!("worst check was {:.3} of its tolerance", was + 0.3)), "{page}");
}

#[test]
fn a_baseline_that_is_not_a_report_or_comes_without_a_page_is_refused_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, "{\n  \"engines\": [],\n  \"scenarios\": 3\n}\n").unwrap();
    let out = conformance(dir.path(), "page", &["--baseline", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("bad.json:3:") && stderr.contains("not a conformance report"), "{stderr}");
    assert!(!dir.path().join("page/index.html").exists(), "nothing written");
    assert!(out.stdout.is_empty(), "no run started: {}", text(&out.stdout));

    let out = janus(&["conformance", "--baseline", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--html"), "{}", text(&out.stderr));
}

/// Chromium, headless, on `page` in a window `width` x `height`: its screenshot (RGBA rows) and
/// every console line it logged.
fn chromium(page: &Path, width: u32, height: u32, dir: &Path) -> (png_image::Image, Vec<String>) {
    let shot = dir.join(format!("{}.png", page.file_stem().unwrap().to_string_lossy()));
    let out = std::process::Command::new("timeout")
        .args(["120", "chromium", "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars"])
        .arg(format!("--user-data-dir={}", dir.join("profile").display()))
        .arg(format!("--window-size={width},{height}"))
        .arg(format!("--screenshot={}", shot.display()))
        .args(["--enable-logging=stderr", "--v=0"])
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs (bash scripts/install-chromium.sh)");
    assert!(out.status.success(), "chromium: {}", text(&out.stderr));
    let console = text(&out.stderr).lines().filter(|l| l.contains(":CONSOLE")).map(str::to_string).collect();
    (png_image::read(&shot), console)
}

/// Decoding Chromium's screenshots.
mod png_image {
    pub struct Image {
        pub pixels: Vec<[u8; 3]>,
    }

    impl Image {
        pub fn count(&self, rgb: (u8, u8, u8)) -> usize {
            self.pixels.iter().filter(|p| **p == [rgb.0, rgb.1, rgb.2]).count()
        }
    }

    pub fn read(path: &std::path::Path) -> Image {
        let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut buffer = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buffer).unwrap();
        let channels = info.color_type.samples();
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        let pixels = buffer[..info.buffer_size()].chunks(channels).map(|p| [p[0], p[1], p[2]]).collect();
        Image { pixels }
    }
}

#[test]
#[ignore = "needs Debian's Chromium: bash scripts/install-chromium.sh, then cargo test --test page -- --ignored"]
fn chromium_renders_the_page_with_nothing_fetched_and_no_console_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = conformance(dir.path(), "run", &[]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let page = dir.path().join("run/index.html");
    let html = read(&page);
    let report: Value = serde_json::from_str(&read(&dir.path().join("run.json"))).unwrap();

    let (shot, console) = chromium(&page, 1600, 5000, dir.path());
    assert!(console.is_empty(), "console errors: {console:#?}");
    // The tables: each scenario cell's colour, computed from the report as the figure colours it,
    // fills its cell (a cell is about 130 x 40 px, its text aside).
    for run in report["scenarios"].as_array().unwrap() {
        let cell = colour(&ConformanceCell {
            scenario: String::new(),
            engine: String::new(),
            verdict: run["verdict"].as_str().unwrap().into(),
            worst_fraction_of_tolerance: run["worst_fraction_of_tolerance"].as_f64().unwrap(),
            strokes_per_second: None,
        });
        assert!(shot.count((cell.0, cell.1, cell.2)) > 1500, "{run}: cell colour {cell:?} not drawn");
    }
    // The figures: the page without its SVGs shows the engine's colour only in its swatches; with
    // them, in every line drawn, the map's likewise.
    let without_figures = dir.path().join("run/without.html");
    let mut stripped = html.clone();
    while let Some(start) = stripped.find("<svg") {
        let end = stripped[start..].find("</svg>").unwrap() + start + "</svg>".len();
        stripped.replace_range(start..end, "");
    }
    std::fs::write(&without_figures, stripped).unwrap();
    let (bare, console) = chromium(&without_figures, 1600, 5000, dir.path());
    assert!(console.is_empty(), "{console:#?}");
    for model in ["rapier", "map"] {
        let c = model_colour(model);
        let (with, without) = (shot.count((c.0, c.1, c.2)), bare.count((c.0, c.1, c.2)));
        assert!(with > without + 1000, "{model}: {with} pixels with the figures, {without} without");
    }

    // The check can fail: a page that fetches an image is logged as a console error (the page's
    // Content-Security-Policy blocks it).
    let fetching = dir.path().join("run/fetching.html");
    std::fs::write(&fetching, html.replace("<h1>", r#"<img src="https://example.com/x.png"><h1>"#)).unwrap();
    let (_, console) = chromium(&fetching, 800, 600, dir.path());
    assert!(console.iter().any(|l| l.contains("Content Security Policy")), "{console:#?}");
}
