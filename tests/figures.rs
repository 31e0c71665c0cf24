//! `janus figures` at small size: the chart renders (text included, from the built-in font), and
//! Fig. 5's map points agree with Eq. 24 as the closed-form comparison requires. The whole
//! command (every figure, billion-cycle runs) is a user command: README "Figures".
mod common;

use janus::cli::models::model;
use janus::outcome::ModelId;

#[test]
fn fig5_writes_svg_png_and_csv_and_its_map_points_follow_eq24() {
    let dir = tempfile::tempdir().unwrap();
    let models = vec![model(ModelId::Map), model(ModelId::ClosedForm)];
    let inputs = janus::figures::Inputs { threads: 2, models: &models, rig: None };
    let files = janus::figures::make("fig5", dir.path(), &inputs).unwrap();
    let names: Vec<String> =
        files.iter().map(|f| f.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["fig5.svg", "fig5.png", "fig5.csv"]);
    let svg = std::fs::read_to_string(dir.path().join("fig5.svg")).unwrap();
    assert!(svg.contains("Fig. 5c: Ns against So*"), "the SVG carries its text");
    let png = std::fs::read(dir.path().join("fig5.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let csv = std::fs::read_to_string(dir.path().join("fig5.csv")).unwrap();
    let mut rows = 0;
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (xs, eq24, map) = (v[1], v[2], v[3]);
        // The map steps whole cycles with explicit Euler: O(Xs/2) relative from the ODE of Eq. 20
        // (compare/tolerance.rs), plus the closed-form tolerance of 0.5 %.
        let tolerance = 0.5 * xs + 5e-3;
        assert!(((map - eq24) / eq24).abs() <= tolerance, "{line}: map {map} vs Eq. 24 {eq24}");
        rows += 1;
    }
    assert_eq!(rows, 3 * 19);
}

#[test]
fn an_unknown_figure_is_named_with_the_ones_there_are() {
    let dir = tempfile::tempdir().unwrap();
    let e = janus::figures::make(
        "fig9",
        dir.path(),
        &janus::figures::Inputs { threads: 1, models: &[], rig: None },
    )
    .unwrap_err();
    assert!(matches!(e, janus::figures::FigureError::Unknown(_)), "{e:?}");
    assert!(e.to_string().contains("fig3, fig4, fig5, regime_map, variability"), "{e}");
}

#[test]
fn an_output_folder_that_cannot_be_made_is_a_write_failure_exit_4() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a_file");
    std::fs::write(&file, "").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(["figures", "--no-rig", "--out", file.join("figures").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(4), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write"));
}

/// Figure `name` made with the map, the closed forms and the f64 rig into a fresh folder, and the
/// files it wrote.
fn made_with_rig(name: &str) -> (tempfile::TempDir, Vec<std::path::PathBuf>) {
    let dir = tempfile::tempdir().unwrap();
    let models = vec![model(ModelId::Map), model(ModelId::ClosedForm)];
    let rig = model(ModelId::Rapier);
    let inputs = janus::figures::Inputs { threads: 2, models: &models, rig: Some(rig.as_ref()) };
    let files = janus::figures::make(name, dir.path(), &inputs).unwrap();
    (dir, files)
}

/// Figure `name` made with the map and the closed forms (no rig) into a fresh folder.
fn made_without_rig(name: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let models = vec![model(ModelId::Map), model(ModelId::ClosedForm)];
    let inputs = janus::figures::Inputs { threads: 2, models: &models, rig: None };
    janus::figures::make(name, dir.path(), &inputs).unwrap();
    dir
}

#[test]
fn the_variability_figure_shows_the_steady_splits_where_no_rig_runs_away() {
    let dir = made_without_rig("variability");
    let svg = std::fs::read_to_string(dir.path().join("variability.svg")).unwrap();
    assert!(svg.contains("runaway cycles, mu = 0.95"), "the panel above the criterion");
    assert!(svg.contains("steady splits, mu = 0.4") && svg.contains("final FN_a/FT"), "the panel below it");
    assert!(svg.contains("1000 of 1000 in steady wear"));
    // The array case: every carrier's carrying set within the sticking bound of its 8 pads
    // (mu FT / (kL L) = 7.6), at least one pad carrying.
    assert!(svg.contains("8 scattered pads (mu 0.95), 500 carriers: after 1e6 cycles"), "the array panel");
    let csv = std::fs::read_to_string(dir.path().join("variability_array.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = header.iter().position(|h| *h == "map.carrying_blocks").unwrap();
    let carrying: Vec<usize> = lines.map(|l| l.split(',').nth(column).unwrap().parse().unwrap()).collect();
    assert_eq!(carrying.len(), 500);
    assert!(carrying.iter().all(|c| (1..=7).contains(c)), "{carrying:?}");
}

/// The rig's strokes over Fig. 5 (ignored by plain `cargo test` for its ~5 s of rapier; `.ci/run`
/// runs it): every stroke's H_a lies on the map's curve within the rig's trajectory tolerance.
#[test]
#[ignore]
fn fig5_draws_the_rigs_strokes_and_they_follow_the_map() {
    use janus::analytic::dimensionless::DimensionlessMap;
    let (dir, files) = made_with_rig("fig5");
    assert!(files.iter().any(|f| f.ends_with("fig5_rapier.csv")), "{files:?}");

    // Fig. 5a/b's scenario: Table 1, mu_a = 0.90, block b constrained, K = 1e-5.
    let mut s = janus::scenario::Scenario::table1();
    (s.blocks[0].friction, s.blocks[1].constrained) = (0.90, true);
    let map = DimensionlessMap::new(&s.params());
    let mut state = map.start();
    let csv = std::fs::read_to_string(dir.path().join("fig5_rapier.csv")).unwrap();
    let mut strokes = 0;
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        map.run_to(&mut state, v[0] as u64);
        let tolerance = janus::compare::tolerance::RAPIER.trajectory_height_difference;
        assert!((v[2] - state.heights()[0]).abs() <= tolerance, "{line}: map H_a {}", state.heights()[0]);
        strokes += 1;
    }
    assert!(strokes > 100, "{strokes} strokes drawn");
}

/// The rig's strokes over the arrays figure's cascade (ignored by plain `cargo test` for its
/// rapier run of array4.ron; `.ci/run` runs it): every stroke's load fractions lie on the
/// N-block map's within the rig's trajectory tolerance, and the rig too ends on one carrier.
#[test]
#[ignore]
fn the_arrays_cascade_draws_the_rigs_strokes_and_they_follow_the_map() {
    use janus::analytic::array::BlockArray;
    let (dir, files) = made_with_rig("arrays");
    assert!(files.iter().any(|f| f.ends_with("arrays_cascade_rapier.csv")), "{files:?}");
    let array4 = common::scenario("scenarios/array4.ron").scenario;
    let array = BlockArray::from_scenario(&array4);
    let mut state = array.start();
    let csv = std::fs::read_to_string(dir.path().join("arrays_cascade_rapier.csv")).unwrap();
    // The gate's `<model>.<block>.trajectory_load_fraction` tolerance: the final load fraction's.
    let tolerance = janus::compare::tolerance::RAPIER.load_fraction;
    let mut last = Vec::new();
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        array.run_to(&mut state, v[0] as u64);
        let loads = array.stroke(&state.worn_mm).load_n;
        for (i, fraction) in v[1..].iter().enumerate() {
            let map = loads[i] / array.total_load_n;
            assert!((fraction - map).abs() <= tolerance, "{line}: pad {i}: map {map}");
        }
        last = v;
    }
    assert!(last[4] > 0.999, "the rig's last stroke: {last:?}");
}

#[test]
fn the_arrays_figure_counts_carrying_pads_within_the_sticking_bound_and_the_four_pad_cascade_ends_on_one() {
    let dir = made_without_rig("arrays");
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    let mut rows = 0;
    for line in read("arrays.csv").lines().skip(1) {
        let (numbers, regime) = line.rsplit_once(',').unwrap();
        let v: Vec<f64> = numbers.split(',').map(|x| x.parse().unwrap()).collect();
        let (blocks, ratio, carrying) = (v[0], v[1], v[2]);
        // Steady wear keeps every pad wearing, so every pad carries; a zero-wear end state is a
        // set of pads that stick, which the bound limits (the figure marks the two apart).
        match regime {
            "steady_wear" => assert_eq!(carrying, blocks, "{line}"),
            "zero_wear" => assert!(carrying <= ratio, "{line}"),
            other => panic!("a member that did not settle: {other} in {line}"),
        }
        assert!(carrying >= 1.0, "{line}");
        rows += 1;
    }
    assert_eq!(rows, 4 * 21);
    let last = read("arrays_cascade.csv").lines().last().unwrap().to_string();
    let fractions: Vec<f64> = last.split(',').skip(1).map(|x| x.parse().unwrap()).collect();
    assert!(
        fractions[3] > 0.999 && fractions[..3].iter().all(|f| *f < 1e-3),
        "the mu 0.96 pad carries it all: {last}"
    );
    let couplings = read("arrays_couplings.csv");
    let fraction = |coupling: &str, pad: usize| -> f64 {
        let row = couplings.lines().find(|l| l.starts_with(&format!("{coupling},{pad},"))).unwrap();
        row.rsplit(',').next().unwrap().parse().unwrap()
    };
    // On a free hinge the outer pads at -60 and +60 mm balance the moment with half each.
    assert!((fraction("free hinge", 1) - 0.5).abs() < 1e-6 && (fraction("free hinge", 4) - 0.5).abs() < 1e-6);
    assert!(fraction("rigid", 4) > 0.999);
}
