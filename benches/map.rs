//! Cycles per second of the reduced map, against hand-written loops in the same run.
//! Run: `cargo bench --profile dev --bench map` (the profile the tests use; see README).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use janus::analytic::dimensional;
use janus::analytic::dimensionless::{DimensionlessMap, Quadratic, ORIGIN_PERIOD};
use janus::analytic::lanes;
use janus::scenario::{Scenario, Side};
use janus::trajectory::SampleSchedule;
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

/// Runs `body` compiled for FMA where the CPU has it, as the map's own loops are
/// (`Quadratic::eval` is fused multiply-adds, a library call otherwise). The loops it runs are
/// `#[inline(always)]`, so they are compiled inside it.
fn with_fma(body: impl FnOnce() -> f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        #[target_feature(enable = "fma")]
        fn fused(body: impl FnOnce() -> f64) -> f64 {
            body()
        }
        // SAFETY: the CPU has FMA, checked just above.
        return unsafe { fused(body) };
    }
    body()
}

/// The map's recurrence with the clamp checks removed, one fixed piece: y as an origin plus an
/// offset, the origin moved every ORIGIN_PERIOD cycles (`MapState`). The floor for the map.
#[inline(always)]
fn bare_loop(increment: Quadratic, wear_a: Quadratic, cycles: u64) -> f64 {
    let (mut origin, mut height_a, mut height_b) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..cycles / ORIGIN_PERIOD {
        let mut next_offset = increment.about(origin);
        next_offset.c1 += 1.0;
        let wear = wear_a.about(origin);
        let (mut z, mut worn_a) = (0.0f64, 0.0f64);
        for _ in 0..ORIGIN_PERIOD {
            worn_a += wear.eval(z);
            z = next_offset.eval(z);
        }
        (height_a, height_b, origin) = (height_a + worn_a, height_b + (worn_a - z), origin + z);
    }
    origin + height_a - height_b
}

/// The plain form of the step, y + q(y) with fused q, and both heights summed every cycle: one
/// add longer per cycle (12 clock cycles), y rounded every cycle (docs/errata.md).
#[inline(always)]
fn plain_loop(increment: Quadratic, wear_a: Quadratic, wear_b: Quadratic, cycles: u64) -> f64 {
    let (mut y, mut ha, mut hb) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..cycles {
        ha += wear_a.eval(y);
        hb += wear_b.eval(y);
        y += increment.eval(y);
    }
    y + ha - hb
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
            state.height_difference()
        })
    });
    group.bench_function("hand_eq12_with_clamps", |b| {
        b.iter(|| eq12_loop(black_box(xs), black_box(traction), CYCLES))
    });
    group.bench_function("hand_bare_same_recurrence", |b| {
        b.iter(|| with_fma(|| bare_loop(black_box(increment), black_box(wa), CYCLES)))
    });
    group.bench_function("hand_plain_y_plus_quadratic", |b| {
        b.iter(|| with_fma(|| plain_loop(black_box(increment), black_box(wa), black_box(wb), CYCLES)))
    });
    group.bench_function("dimensional_eqs1_5", |b| b.iter(|| dimensional::iterate(black_box(&p), CYCLES)));
    group.finish();
}

/// Cycles per member in the lanes group: enough that, as in a billion-cycle run, most cycles fall
/// in sample intervals of more than ORIGIN_PERIOD cycles (the lanes' fast path).
const LANE_CYCLES: u64 = 10_000_000;

/// Fig. 4's seven members (mu_b = 0.95, dmu = 0.05, K over six decades), 1e7 cycles each, sampled
/// on the map model's schedule: one chain after another against interleaved lanes on one thread,
/// per chain-cycle.
fn lanes(c: &mut Criterion) {
    let maps: Vec<DimensionlessMap> = (0..7)
        .map(|k| {
            let mut s = Scenario::table1();
            s.rig.wear_rate_mm3_per_n_mm = 10f64.powi(-3 - k);
            DimensionlessMap::new(&s.params())
        })
        .collect();
    let schedule = SampleSchedule::default();
    let mut group = c.benchmark_group("fig4_7_members_1e7_cycles");
    group.throughput(Throughput::Elements(7 * LANE_CYCLES));
    group.sample_size(10);
    group.bench_function("single_chains", |b| {
        b.iter(|| {
            maps.iter()
                .map(|map| {
                    let mut state = map.start();
                    while state.cycle < LANE_CYCLES {
                        let cycles = schedule.next_after(state.cycle).min(LANE_CYCLES) - state.cycle;
                        map.advance(&mut state, cycles);
                    }
                    state.height_difference()
                })
                .sum::<f64>()
        })
    });
    group.bench_function("lanes_one_thread", |b| {
        b.iter(|| lanes::run_all(black_box(&maps), LANE_CYCLES, 1).len())
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = map, lanes
}
criterion_main!(benches);
