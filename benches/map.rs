//! Cycles per second of the reduced map, against hand-written loops in the same run.
//! Run: `cargo bench --profile dev --bench map` (the profile the tests use; see README).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use janus::analytic::dimensional;
use janus::analytic::dimensionless::{DimensionlessMap, Quadratic, ORIGIN_PERIOD};
use janus::analytic::lanes;
use janus::scenario::{Scenario, Side};
use janus::trajectory::SampleSchedule;
use std::hint::black_box;

/// 2^20 cycles: a whole number of origin periods, so that the bare loop ends where the map does.
const CYCLES: u64 = 1 << 20;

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

/// Runs `body` compiled for AVX2 and FMA where the CPU has them, as the map's own loops are
/// (`Quadratic::eval` is fused multiply-adds, a library call otherwise). The loops it runs are
/// `#[inline(always)]`, so they are compiled inside it.
fn with_fma<R>(body: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        #[target_feature(enable = "avx2,fma")]
        fn fused<R>(body: impl FnOnce() -> R) -> R {
            body()
        }
        // SAFETY: the CPU has both, checked just above.
        return unsafe { fused(body) };
    }
    body()
}

/// The map's recurrence with the clamp checks removed, one fixed piece: y as an origin plus an
/// offset, the origin moved every ORIGIN_PERIOD cycles (`MapState`). The floor for the map.
/// Returns y and the heights, which must be the map's to the bit on a run that stays in the piece.
#[inline(always)]
fn bare_loop(increment: Quadratic, wear_a: Quadratic, cycles: u64) -> [f64; 3] {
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
    [origin, height_a, height_b]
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

/// The map run alone over `cycles` cycles: y and the heights.
fn janus_map(p: &janus::scenario::Params, cycles: u64) -> [f64; 3] {
    let map = DimensionlessMap::new(p);
    let mut state = map.start();
    map.run_to(&mut state, cycles);
    let [height_a, height_b] = state.heights();
    [state.height_difference(), height_a, height_b]
}

/// The map against its bare loop on a run that never leaves its piece: Table 1's rig at
/// mu_b = 0.40 (steady wear), both blocks slipping throughout, so the bare loop is the map's
/// recurrence exactly (checked to the bit before timing).
fn map_against_bare(c: &mut Criterion) {
    let mut steady = Scenario::table1();
    (steady.blocks[1].friction, steady.blocks[0].friction) = (0.40, 0.35);
    let p = steady.params();
    let map = DimensionlessMap::new(&p);
    let (increment, wear_a) = map.cycle_at(0.0);
    let wear_b = wear_a.minus(increment);
    assert_eq!(
        janus_map(&p, CYCLES).map(f64::to_bits),
        with_fma(|| bare_loop(increment, wear_a, CYCLES)).map(f64::to_bits),
        "the bare loop must compute the map's run"
    );

    let mut group = c.benchmark_group("steady_wear_2e20_cycles");
    group.throughput(Throughput::Elements(CYCLES));
    group.bench_function("janus_map", |b| b.iter(|| janus_map(black_box(&p), CYCLES)));
    group.bench_function("hand_bare_same_recurrence", |b| {
        b.iter(|| with_fma(|| bare_loop(black_box(increment), black_box(wear_a), CYCLES)))
    });
    group.bench_function("hand_plain_y_plus_quadratic", |b| {
        b.iter(|| with_fma(|| plain_loop(black_box(increment), black_box(wear_a), black_box(wear_b), CYCLES)))
    });
    group.finish();
}

/// The map on Table 1 (zero wear: a clamp engages at cycle 2414) against whole models of the
/// same run written out by hand.
fn map_against_models(c: &mut Criterion) {
    let p = Scenario::table1().params();
    let xs = [p.wear_potential(Side::A), p.wear_potential(Side::B)];
    let traction = [p.traction_ratio(Side::A), p.traction_ratio(Side::B)];
    let mut group = c.benchmark_group("table1_2e20_cycles");
    group.throughput(Throughput::Elements(CYCLES));
    group.bench_function("janus_map", |b| b.iter(|| janus_map(black_box(&p), CYCLES)));
    group.bench_function("hand_eq12_with_clamps", |b| {
        b.iter(|| eq12_loop(black_box(xs), black_box(traction), CYCLES))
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

/// Fig. 4 as a `janus sweep`: its seven 1e9-cycle members (a LogRange over the wear rate) through
/// the sweep runner on every core, against one bare 1e9-cycle chain of the same recurrence on one
/// core (the floor of a single run). Issue 15 asks for the sweep within 1.4x of the chain.
const FIG4_SWEEP: &str = r#"Sweep(
    name: "fig4",
    base: Scenario(
        name: "fig4",
        rig: Rig(total_load: 1000.0, normal_stiffness: 100.0, lateral_stiffness: 10.0, stroke: 50.0,
                 contact_area: 100.0, wear_rate: 1.0e-5),
        a: Block(friction: 0.90),
        b: Block(friction: 0.95),
        cycles: 1000000000,
    ),
    grid: [Axis(parameter: "rig.wear_rate", values: LogRange(from: 1.0e-3, to: 1.0e-9, steps: 7))],
)"#;

fn fig4_sweep_against_one_bare_chain(c: &mut Criterion) {
    use janus::execute::StopFlag;
    use janus::outcome::ModelId;
    let sweep = janus::study::Sweep::from_ron(FIG4_SWEEP, "fig4 sweep").unwrap();
    let members: Vec<_> = sweep.members.iter().collect();
    let models = janus::cli::models::selection(&[ModelId::Map, ModelId::ClosedForm]).unwrap();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut steady = Scenario::table1();
    (steady.blocks[1].friction, steady.blocks[0].friction) = (0.40, 0.35);
    let map = DimensionlessMap::new(&steady.params());
    let (increment, wear_a) = map.cycle_at(0.0);
    let mut group = c.benchmark_group("fig4_sweep_7x1e9_against_bare_chain_1e9");
    group.sample_size(10);
    group.bench_function("bare_chain_one_core", |b| {
        b.iter(|| with_fma(|| bare_loop(black_box(increment), black_box(wear_a), 1_000_000_000)))
    });
    group.bench_function("janus_sweep_all_cores", |b| {
        b.iter(|| janus::study::run::run(&sweep, &members, &models, cores, &StopFlag::new(), |_| {}).len())
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = map_against_bare, map_against_models, lanes, fig4_sweep_against_one_bare_chain
}
criterion_main!(benches);
