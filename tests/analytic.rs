//! The reduced model against itself: the dimensional map (Eqs. 1–5), its dimensionless form
//! (Eq. 12 generalised), and the closed forms (Sect. 2.3, Eqs. 23–24).

mod common;

use approx::assert_relative_eq;
use common::{table1, with_wear_potential};
use janus::analytic::dimensional::{self, load_split_n};
use janus::analytic::dimensionless::DimensionlessMap;
use janus::analytic::macro_steps::{MacroStepper, TOLERANCE_HEIGHT_DIFFERENCE};
use janus::analytic::{constrained, terminal};
use janus::outcome::{ModelId, Regime};
use janus::scenario::{Params, Scenario, Side};
use janus::trajectory::SampleSchedule;
use proptest::prelude::*;

/// A rig with arbitrary per-block parameters; Xs near `xs` so runs settle in ~1e4 cycles.
fn arbitrary_scenario(xs: f64) -> impl Strategy<Value = Scenario> {
    (
        (0.0..1.6f64, 0.0..1.6f64),
        0.5..4.0f64,                // FT / (L kL)
        (0.5..2.0f64, 0.5..2.0f64), // per-block wear-rate factors
        (50.0..200.0f64, 50.0..200.0f64),
        (-0.5..0.5f64, -0.5..0.5f64), // height offsets [mm]
    )
        .prop_map(move |((mu_a, mu_b), load_ratio, (ka, kb), (kna, knb), (oa, ob))| {
            let mut s = with_wear_potential(table1(mu_a, mu_b, 1), xs);
            s.rig.lateral_stiffness_n_per_mm = s.rig.total_load_n / (load_ratio * s.rig.stroke_mm);
            let k = s.rig.wear_rate_mm3_per_n_mm;
            s.blocks[0].wear_rate_mm3_per_n_mm = Some(k * ka);
            s.blocks[1].wear_rate_mm3_per_n_mm = Some(k * kb);
            s.blocks[0].normal_stiffness_n_per_mm = Some(kna);
            s.blocks[1].normal_stiffness_n_per_mm = Some(knb);
            s.blocks[0].height_offset_mm = oa;
            s.blocks[1].height_offset_mm = ob;
            s
        })
}

/// (H_a, H_b, H_a - H_b as iterated) after each cycle of the dimensionless map.
fn dimensionless_run(p: &Params, cycles: u64) -> Vec<(f64, f64, f64)> {
    let map = DimensionlessMap::new(p);
    let mut state = map.start();
    (0..cycles)
        .map(|_| {
            map.step(&mut state);
            (state.heights()[0], state.heights()[1], state.height_difference())
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Eqs. 1–5 iterated in mm and Eq. 12 iterated dimensionless give one trajectory.
    #[test]
    fn dimensional_and_dimensionless_forms_agree(s in arbitrary_scenario(2e-3)) {
        let p = s.params();
        let scale = p.height_scale_mm();
        let mut worn = [0.0; 2];
        for (cycle, (ha, hb, _)) in dimensionless_run(&p, 3000).into_iter().enumerate() {
            let stroke = dimensional::stroke(&p, worn);
            worn = [worn[0] + stroke.wear_mm[0], worn[1] + stroke.wear_mm[1]];
            prop_assert!((worn[0] / scale - ha).abs() <= 1e-9 * (1.0 + ha.abs()), "cycle {cycle}: H_a {} vs {ha}", worn[0] / scale);
            prop_assert!((worn[1] / scale - hb).abs() <= 1e-9 * (1.0 + hb.abs()), "cycle {cycle}: H_b {} vs {hb}", worn[1] / scale);
        }
    }

    /// FN_a + FN_b = FT, each in [0, FT]; slips in [0, L]; wear >= 0 (Eqs. 1–5 with clamps).
    #[test]
    fn loads_are_conserved_and_clamped(s in arbitrary_scenario(1e-3), ha in -20.0..20.0f64, hb in -20.0..20.0f64) {
        let p = s.params();
        let stroke = dimensional::stroke(&p, [ha, hb]);
        prop_assert!((stroke.load_n[0] + stroke.load_n[1] - p.total_load_n).abs() <= 1e-12 * p.total_load_n);
        for i in 0..2 {
            prop_assert!((0.0..=p.total_load_n).contains(&stroke.load_n[i]));
            prop_assert!((0.0..=p.stroke_mm).contains(&stroke.slip_mm[i]));
            prop_assert!(stroke.wear_mm[i] >= 0.0);
        }
    }

    /// Exchanging a and b exchanges the trajectories.
    #[test]
    fn swapping_the_blocks_swaps_the_trajectory(s in arbitrary_scenario(2e-3)) {
        let p = s.params();
        let straight = dimensionless_run(&p, 2000);
        let swapped = dimensionless_run(&p.swapped(), 2000);
        for ((ha, hb, _), (sa, sb, _)) in straight.into_iter().zip(swapped) {
            prop_assert!((ha - sb).abs() <= 1e-9 * (1.0 + ha.abs()));
            prop_assert!((hb - sa).abs() <= 1e-9 * (1.0 + hb.abs()));
        }
    }

    /// The height difference moves monotonically towards its terminal value and never past it,
    /// to within what the rounded iteration resolves there. The map iterates y as an origin plus a
    /// finely rounded offset (src/analytic/dimensionless.rs): reading origin + offset rounds once
    /// (an ulp of y), and near a fixed point the iteration comes to rest where the rounded
    /// increment c0 + c1 y + c2 y^2 vanishes, off the exact zero by its rounding over the growth
    /// rate g. That rounding is taken as two epsilons of the terms: two fused multiply-adds of
    /// half an epsilon each, and as much again for the coefficients' re-expansion about each
    /// origin. A steady state with g = -4.4e-3 and terms adding to 6.1e-3 (the regression case
    /// cc 0b6b48...) rests 2 ulps of y behind the furthest value it reached, within the 7.0 ulps
    /// this allows there; the claim before, one ulp of y, was wrong.
    #[test]
    fn the_approach_is_monotone(s in arbitrary_scenario(5e-3)) {
        let p = s.params();
        let map = DimensionlessMap::new(&p);
        let terminal = terminal::terminal_state(&p);
        let ys: Vec<f64> = dimensionless_run(&p, 20_000).into_iter().map(|(_, _, y)| y).collect();
        let direction = terminal.height_difference.signum();
        let resolved = |y: f64| {
            let (increment, _) = map.cycle_at(y);
            let terms = increment.c0.abs() + (increment.c1 * y).abs() + (increment.c2 * y * y).abs();
            // Where the map is flat (a zero-wear state: both blocks stuck or unloaded) nothing moves.
            let rest = if terms == 0.0 { 0.0 } else { 2.0 * f64::EPSILON * terms / map.growth_rate_per_cycle(y).abs() };
            f64::EPSILON * y.abs().max(f64::MIN_POSITIVE) + rest
        };
        let mut furthest = ys[0] * direction;
        for w in ys.windows(2) {
            let y = w[1] * direction;
            prop_assert!(y >= furthest - resolved(w[1]), "moved backwards: {} -> {}", w[0], w[1]);
            furthest = furthest.max(y);
        }
        let last = *ys.last().unwrap();
        prop_assert!((last - terminal.height_difference) * direction <= 1e-9, "overshot: {last} vs {}", terminal.height_difference);
    }

    /// The iterated map settles where the closed forms say, in the regime they say.
    #[test]
    fn the_map_settles_at_the_closed_form_terminal_state(s in arbitrary_scenario(1e-2)) {
        let mut s = s;
        s.cycles = 200_000.into();
        let run = common::run(ModelId::Map, &s);
        prop_assume!(run.outcome.regime != Regime::Undecided); // near-critical rigs settle slowly
        let terminal = terminal::terminal_state(&s.params());
        prop_assert_eq!(run.outcome.regime, terminal.regime);
        prop_assert!((run.outcome.final_load_fraction_a.unwrap() - terminal.load_fraction_a).abs() < 1e-3);
        prop_assert!((run.outcome.final_height_difference.unwrap() - terminal.height_difference).abs() < 1e-3);
    }

    /// Eq. 23 generalised follows the map, and its limit is the terminal state.
    #[test]
    fn the_constrained_closed_form_follows_the_map(s in arbitrary_scenario(1e-3), constrain_a in any::<bool>()) {
        let mut s = s;
        if constrain_a { s.blocks[0].constrained = true } else { s.blocks[1].constrained = true }
        let p = s.params();
        let solution = constrained::solve(&p);
        prop_assume!(solution.is_some());
        let solution = solution.unwrap();
        let map = DimensionlessMap::new(&p);
        let mut state = map.start();
        for n in [100u64, 1000, 3000, 10_000] {
            map.run_to(&mut state, n);
            prop_assert!((state.height_difference() - solution.height_difference(n as f64)).abs() < 2e-3,
                "n = {n}: map {} vs Eq. 23 {}", state.height_difference(), solution.height_difference(n as f64));
        }
        let terminal = terminal::terminal_state(&p);
        prop_assert!((solution.height_difference(1e9) - terminal.height_difference).abs() < 1e-9);
    }
}

#[test]
fn paper_table1_values_give_the_printed_first_cycle_slip() {
    // Eq. 7: So = L - mu FT / (2 kL); with Table 1, So* = 1 - mu (the paper's design assumption).
    for mu in [0.4, 0.9, 0.95] {
        let p = table1(mu, mu, 1).params();
        let stroke = dimensional::stroke(&p, [0.0, 0.0]);
        assert_relative_eq!(stroke.slip_mm[0] / p.stroke_mm, 1.0 - mu, max_relative = 1e-12);
    }
}

#[test]
fn a_one_mm_height_difference_splits_the_load_450_550() {
    // Eq. 5: FN_a = (FT + kN (h_b - h_a)) / 2 with h_a - h_b = 1 mm.
    let p = table1(0.9, 0.95, 1).params();
    let [a, b] = load_split_n(&p, [1.0, 0.0]);
    assert_relative_eq!(a, 450.0, max_relative = 1e-12);
    assert_relative_eq!(b, 550.0, max_relative = 1e-12);
}

#[test]
fn criterion_follows_full_load_traction_not_the_printed_ratio() {
    // Zero wear iff the block left with all the load sticks under it: mu_b FT >= kL L.
    // Rigs with FT/(L kL) = 1 and 4, where the paper's mu_b = 1/2 threshold does not apply.
    for (load_ratio, mu_b, expected) in [
        (1.0, 0.95, Regime::SteadyWear),
        (1.0, 1.05, Regime::ZeroWear),
        (4.0, 0.24, Regime::SteadyWear),
        (4.0, 0.26, Regime::ZeroWear),
    ] {
        let mut s = table1(mu_b - 0.05, mu_b, 1);
        s.rig.lateral_stiffness_n_per_mm = s.rig.total_load_n / (load_ratio * s.rig.stroke_mm);
        let t = terminal::terminal_state(&s.params());
        assert_eq!(t.regime, expected, "FT/(L kL) = {load_ratio}, mu_b = {mu_b}");
        let mut s = with_wear_potential(s, 1e-2);
        s.cycles = 300_000.into();
        let run = common::run(ModelId::Map, &s);
        assert_eq!(run.outcome.regime, expected, "map, FT/(L kL) = {load_ratio}, mu_b = {mu_b}");
    }
}

#[test]
fn the_printed_eq18_does_not_give_the_steady_split_and_the_rederived_one_does() {
    // Table 1 rig, mu_b = 0.4, dmu = 0.1: steady wear (mu_b < 1/2).
    let (mu_b, dmu) = (0.4, 0.1);
    let mut s = with_wear_potential(table1(mu_b - dmu, mu_b, 200_000), 1e-2);
    s.name = "steady".into();
    let run = common::run(ModelId::Map, &s);
    assert_eq!(run.outcome.regime, Regime::SteadyWear);
    let iterated = run.outcome.final_load_fraction_a.unwrap();

    let root_in_lower_half = |a: f64, b: f64, c: f64| {
        let d = (b * b - 4.0 * a * c).sqrt();
        [(-b + d) / (2.0 * a), (-b - d) / (2.0 * a)].into_iter().find(|f| (0.0..=0.5).contains(f))
    };
    let rederived = root_in_lower_half(dmu, 1.0 - 2.0 * mu_b, mu_b - 0.5).unwrap();
    assert!((rederived - iterated).abs() < 1e-6, "rederived Eq. 18: {rederived} vs map {iterated}");
    let printed = root_in_lower_half(2.0 * mu_b - dmu, 1.0 - 2.0 * mu_b, mu_b - 0.5);
    assert!(
        printed.is_none_or(|f| (f - iterated).abs() > 0.05),
        "printed Eq. 18 root {printed:?} vs map {iterated}"
    );
    assert_relative_eq!(terminal::equal_wear_roots(&s.params())[0], rederived, max_relative = 1e-12);
}

#[test]
fn eq24_matches_the_time_constant_of_the_iterated_map() {
    // Sect. 2.4 constrained case on the Table 1 rig, mu = 0.9: So* = 0.1, Xs = 5e-4.
    let mut s = table1(0.9, 0.95, 200_000);
    s.blocks[1].constrained = true;
    let closed = constrained::solve(&s.params()).unwrap();
    let printed_eq24 = -(2.0 / 5e-4) * (0.1f64.ln() - (std::f64::consts::E - 1.0 + 0.1).ln());
    assert_relative_eq!(closed.time_constant_cycles().unwrap(), printed_eq24, max_relative = 1e-12);
    let run = common::run(ModelId::Map, &s);
    let iterated = run.outcome.time_constant_cycles.unwrap();
    assert!((iterated / printed_eq24 - 1.0).abs() < 1e-3, "map {iterated} vs Eq. 24 {printed_eq24}");
}

#[test]
fn a_block_constrained_on_either_side_wears_the_other_to_lift_off() {
    for side in Side::BOTH {
        let mut s = table1(0.9, 0.9, 1);
        match side {
            Side::A => s.blocks[0].constrained = true,
            Side::B => s.blocks[1].constrained = true,
        }
        let t = terminal::terminal_state(&s.params());
        assert_eq!(t.regime, Regime::ZeroWear);
        let expected_load_a = if side == Side::A { 1.0 } else { 0.0 };
        assert_eq!(t.load_fraction_a, expected_load_a);
        assert_relative_eq!(t.height_difference.abs(), 1.0, max_relative = 1e-12);
    }
}

/// y + c0 + c1 y + c2 y^2 in double-double arithmetic (about 106 bits), the reference for the
/// map's rounding.
fn double_double_step(c: [f64; 3], y: (f64, f64)) -> (f64, f64) {
    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let v = s - a;
        (s, (a - (s - v)) + (b - v))
    }
    fn add(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        let (s, e) = two_sum(a.0, b.0);
        two_sum(s, e + a.1 + b.1)
    }
    fn mul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        let p = a.0 * b.0;
        two_sum(p, a.0.mul_add(b.0, -p) + a.0 * b.1 + a.1 * b.0)
    }
    let inner = add(mul((c[2], 0.0), y), (c[1], 0.0));
    add(y, add(mul(inner, y), (c[0], 0.0)))
}

#[test]
fn the_maps_rounding_error_stays_at_the_level_of_one_rounding_per_cycle() {
    // Steady wear at Fig. 4's smallest wear potential, where each cycle moves y by ~1e-9 of itself:
    // a form whose rounding is biased (for example (y + c0) rounded first, then the rest fused)
    // drifts by 1.3e-14 after 1e6 cycles (docs/errata.md, "The map's arithmetic"); the map's
    // fused Horner form plus one add stays at 7e-17. The reference is the same recurrence in
    // double-double; the limit, 1e-15, is 15 ulp of y ~ 2.5e-3.
    let mut s = with_wear_potential(Scenario::table1(), 5e-8);
    (s.blocks[0].friction, s.blocks[1].friction) = (0.30, 0.40);
    let p = s.params();
    let (xs, ra, rb) = (p.wear_potential(Side::A), p.traction_ratio(Side::A), p.traction_ratio(Side::B));
    // Equal blocks, both slipping: f = (1 - y)/2, dH_a - dH_b as a quadratic in y (Eq. 12).
    let c = [
        xs * (0.5 - ra * 0.25) - xs * (0.5 - rb * 0.25),
        xs * (-0.5 + ra * 0.5) + xs * (-0.5 + rb * 0.5),
        -xs * ra * 0.25 + xs * rb * 0.25,
    ];
    let map = DimensionlessMap::new(&p);
    let mut state = map.start();
    let mut reference = (0.0, 0.0);
    for _ in 0..1_000 {
        map.advance(&mut state, 1_000);
        for _ in 0..1_000 {
            reference = double_double_step(c, reference);
        }
    }
    let error = (state.height_difference() - (reference.0 + reference.1)).abs();
    // The map's stated dH error bound, which decides what change it resolves, must hold with room.
    let bound = janus::analytic::map_model::rounding_bound(state.cycle);
    assert!(error <= 1e-3 * bound, "error {error:e} against the stated bound {bound:e}");
    assert!(
        error <= 1e-15,
        "y = {:e}, off the double-double iteration by {error:e}",
        state.height_difference()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The map in macro steps (`exact: false`) stays within its |dH| tolerance of the map run
    /// cycle by cycle, on arbitrary rigs over a million cycles, compared at the map model's
    /// sample cycles.
    #[test]
    fn macro_steps_follow_the_exact_map_on_arbitrary_rigs(s in arbitrary_scenario(5e-4)) {
        let map = DimensionlessMap::new(&s.params());
        let cycles = 1_000_000;
        let mut stepper = MacroStepper::new(cycles);
        let (mut exact, mut stepped) = (map.start(), map.start());
        let schedule = SampleSchedule::default();
        while exact.cycle < cycles {
            let target = schedule.next_after(exact.cycle).min(cycles);
            map.run_to(&mut exact, target);
            while stepped.cycle < target {
                let left = target - stepped.cycle;
                stepper.advance(&map, &mut stepped, left);
            }
            let error = (stepped.height_difference() - exact.height_difference()).abs();
            prop_assert!(error <= TOLERANCE_HEIGHT_DIFFERENCE, "cycle {target}: |dH| error {error:e}");
        }
    }
}

#[test]
fn a_long_run_in_macro_steps_is_decided_with_the_exact_runs_regime_and_time_constant() {
    // Issue 15: mu 0.35/0.40 on the Table 1 rig to 1e8 cycles with exact: false came out
    // undecided with no time constant, because the resolved change grew with the cycles run;
    // the exact run says steady_wear, tau 8112. Resolution is now judged on dH and its error.
    let mut long = common::table1(0.35, 0.40, 100_000_000);
    long.exact = false;
    let exact = common::table1(0.35, 0.40, 1_000_000);
    let (stepped, every) =
        (common::run(ModelId::Map, &long).outcome, common::run(ModelId::Map, &exact).outcome);
    assert_eq!((stepped.regime, every.regime), (Regime::SteadyWear, Regime::SteadyWear));
    let (a, b) = (stepped.time_constant_cycles.unwrap(), every.time_constant_cycles.unwrap());
    assert!((a / b - 1.0).abs() < 1e-3, "time constants {a} (macro steps) and {b} (exact)");
    let (ya, yb) = (stepped.final_height_difference.unwrap(), every.final_height_difference.unwrap());
    assert!((ya - yb).abs() < 1e-6, "final dH {ya} and {yb}");
}
