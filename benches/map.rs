//! Cycles per second of the reduced map, against hand-written loops in the same run.
//! Run: `cargo bench --profile dev --bench map` (the profile the tests use; see README).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use janus::analytic::dimensional;
use janus::analytic::dimensionless::{DimensionlessMap, Quadratic};
use janus::analytic::lanes;
use janus::scenario::{Scenario, Side};
use std::hint::black_box;

const CYCLES: u64 = 1_000_000;

/// Eq. 12 as a person would write it: loads and slips with their clamps, every cycle.
fn eq12_loop(xs: [f64; 2], traction: [f64; 2], cycles: u64) -> f64 {
    let (mut ha, mut hb) = (0.0f64, 0.0f64);
    for _ in 0..cycles {
        let load_a = (0.5 * (1.0 - (ha - hb))).clamp(0.0, 1.0);
        let slip_a = (1.0 - traction[0] * load_a).max(0.0);
        let slip_b = (1.0 - traction[1] * (1.0 - load_a)).max(0.0);
        ha += xs[0] * load_a * slip_a;
        hb += xs[1] * (1.0 - load_a) * slip_b;
    }
    ha - hb
}

/// The map's inner loop with the clamp checks removed: one fixed piece, the floor for this form.
/// Compiled for FMA where the CPU has it, as the map's own loop is (`Quadratic::eval` is fused
/// multiply-adds, a library call otherwise).
fn bare_quadratic_loop(increment: Quadratic, wear_a: Quadratic, wear_b: Quadratic, cycles: u64) -> f64 {
    #[inline(always)]
    fn bare(increment: Quadratic, wear_a: Quadratic, wear_b: Quadratic, cycles: u64) -> f64 {
        let (mut y, mut ha, mut hb) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..cycles {
            ha += wear_a.eval(y);
            hb += wear_b.eval(y);
            y += increment.eval(y);
        }
        y + ha - hb
    }
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        #[target_feature(enable = "fma")]
        fn fused(increment: Quadratic, wear_a: Quadratic, wear_b: Quadratic, cycles: u64) -> f64 {
            bare(increment, wear_a, wear_b, cycles)
        }
        // SAFETY: the CPU has FMA, checked just above.
        return unsafe { fused(increment, wear_a, wear_b, cycles) };
    }
    bare(increment, wear_a, wear_b, cycles)
}

/// The same step with the add of y folded into a three-term sum, ((y + c0) + c1 y) + c2 y^2: one
/// dependent add shorter, but each of the three adds rounds at ulp(y), so near a fixed point the
/// step can go backwards by an ulp. Measured to show what the precise form costs.
fn three_term_sum_loop(increment: Quadratic, cycles: u64) -> f64 {
    let mut y = 0.0f64;
    for _ in 0..cycles {
        y = ((y + increment.c0) + increment.c1 * y) + increment.c2 * (y * y);
    }
    y
}

fn map(c: &mut Criterion) {
    let p = Scenario::table1().params();
    let xs = [p.wear_potential(Side::A), p.wear_potential(Side::B)];
    let traction = [p.traction_ratio(Side::A), p.traction_ratio(Side::B)];
    // Table 1, both blocks slipping: f = (1 - y)/2, dH = Xs f (1 - r f).
    let wear = |x: f64, r: f64, sign: f64| Quadratic {
        c0: x * (0.5 - r * 0.25),
        c1: sign * x * (-0.5 + r * 0.5),
        c2: -x * r * 0.25,
    };
    let (wa, wb) = (wear(xs[0], traction[0], 1.0), wear(xs[1], traction[1], -1.0));
    let increment = Quadratic { c0: wa.c0 - wb.c0, c1: wa.c1 - wb.c1, c2: wa.c2 - wb.c2 };

    let mut group = c.benchmark_group("table1_1e6_cycles");
    group.throughput(Throughput::Elements(CYCLES));
    group.bench_function("janus_map", |b| {
        b.iter(|| {
            let map = DimensionlessMap::new(black_box(&p));
            let mut state = map.start();
            map.run_to(&mut state, CYCLES);
            state.height_difference
        })
    });
    group.bench_function("hand_eq12_with_clamps", |b| {
        b.iter(|| eq12_loop(black_box(xs), black_box(traction), CYCLES))
    });
    group.bench_function("hand_bare_quadratic", |b| {
        b.iter(|| bare_quadratic_loop(black_box(increment), black_box(wa), black_box(wb), CYCLES))
    });
    group.bench_function("hand_three_term_sum", |b| {
        b.iter(|| three_term_sum_loop(black_box(increment), CYCLES))
    });
    group.bench_function("dimensional_eqs1_5", |b| b.iter(|| dimensional::iterate(black_box(&p), CYCLES)));
    group.finish();
}

/// Fig. 4's seven members (mu_b = 0.95, dmu = 0.05, K over six decades), 1e6 cycles each: one
/// chain after another against interleaved lanes on one thread, per chain-cycle.
fn lanes(c: &mut Criterion) {
    let maps: Vec<DimensionlessMap> = (0..7)
        .map(|k| {
            let mut s = Scenario::table1();
            s.rig.wear_rate_mm3_per_n_mm = 10f64.powi(-3 - k);
            DimensionlessMap::new(&s.params())
        })
        .collect();
    let mut group = c.benchmark_group("fig4_7_members_1e6_cycles");
    group.throughput(Throughput::Elements(7 * CYCLES));
    group.bench_function("single_chains", |b| {
        b.iter(|| {
            maps.iter()
                .map(|map| {
                    let mut state = map.start();
                    map.run_to(&mut state, CYCLES);
                    state.height_difference
                })
                .sum::<f64>()
        })
    });
    group
        .bench_function("lanes_one_thread", |b| b.iter(|| lanes::run_all(black_box(&maps), CYCLES, 1).len()));
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = map, lanes
}
criterion_main!(benches);
