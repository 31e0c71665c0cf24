//! The N-block map (`analytic::array`) per cycle: on the rigid platen against a hand-written loop
//! of the same recurrence in the same run (issue 14 asks for 1.5x at most, N = 4, 16, 64), and
//! the tilting platen and the lateral chain, measured and reported per cycle and N.
//! Run: `cargo bench --profile dev --bench array`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use janus::analytic::array::{default_positions_mm, BlockArray, Platen};
use janus::scenario::{BlockParams, Scenario};
use std::hint::black_box;

const CYCLES: u64 = 1 << 14;

/// N blocks of the Table 1 rig, 500 N each, frictions spread over 0.30..0.40: steady wear, every
/// block in contact throughout, so the hand-written loop computes the same recurrence.
fn array(blocks: usize, platen: Platen, chain: Option<f64>) -> BlockArray {
    let p = Scenario::table1().params();
    let mut array = BlockArray::of_pair(&p);
    array.total_load_n = 500.0 * blocks as f64;
    array.blocks = (0..blocks)
        .map(|i| BlockParams { friction: 0.30 + 0.10 * i as f64 / (blocks - 1) as f64, ..p.blocks[0] })
        .collect();
    array.positions_mm = default_positions_mm(blocks, p.contact_area_mm2);
    (array.platen, array.chain_stiffness_n_per_mm) = (platen, chain);
    array
}

/// The rigid platen's recurrence as a person would write it for blocks that all stay in contact.
fn hand_rigid(a: &BlockArray, worn_mm: &mut [f64], cycles: u64) {
    let k: Vec<f64> = a.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).collect();
    let offset: Vec<f64> = a.blocks.iter().map(|b| b.height_offset_mm).collect();
    let mu: Vec<f64> = a.blocks.iter().map(|b| b.friction).collect();
    let kl: Vec<f64> = a.blocks.iter().map(|b| b.lateral_stiffness_n_per_mm).collect();
    let wear: Vec<f64> = a.blocks.iter().map(|b| b.wear_rate_mm3_per_n_mm).collect();
    let (ft, l, area) = (a.total_load_n, a.stroke_mm, a.contact_area_mm2);
    for _ in 0..cycles {
        let (mut sk, mut skw) = (0.0, 0.0);
        for i in 0..k.len() {
            sk += k[i];
            skw += k[i] * (worn_mm[i] - offset[i]);
        }
        let z = (ft + skw) / sk;
        for i in 0..k.len() {
            let load = k[i] * (z - (worn_mm[i] - offset[i])).max(0.0);
            let slip = (l - mu[i] * load / kl[i]).clamp(0.0, l);
            worn_mm[i] += wear[i] * load * slip / area;
        }
    }
}

fn rigid_against_hand(c: &mut Criterion) {
    let mut group = c.benchmark_group("array_rigid_per_cycle");
    for n in [4, 16, 64] {
        let a = array(n, Platen::Rigid, None);
        let mut janus_state = a.start();
        a.run_to(&mut janus_state, CYCLES);
        let mut hand = vec![0.0; n];
        hand_rigid(&a, &mut hand, CYCLES);
        assert_eq!(janus_state.worn_mm, hand, "the hand loop must compute janus's run ({n} blocks)");
        group.throughput(Throughput::Elements(CYCLES));
        group.bench_with_input(BenchmarkId::new("janus", n), &a, |b, a| {
            b.iter(|| {
                let mut s = a.start();
                a.run_to(&mut s, CYCLES);
                black_box(s.worn_mm[0])
            })
        });
        group.bench_with_input(BenchmarkId::new("hand_written", n), &a, |b, a| {
            b.iter(|| {
                let mut h = vec![0.0; n];
                hand_rigid(a, &mut h, CYCLES);
                black_box(h[0])
            })
        });
    }
    group.finish();
}

fn other_couplings(c: &mut Criterion) {
    let mut group = c.benchmark_group("array_couplings_per_cycle");
    group.sample_size(10);
    let cycles = 1 << 10;
    for n in [4, 16, 64] {
        for (name, a) in [
            ("tilting", array(n, Platen::Tilting { rotational_stiffness_n_mm_per_rad: 1e6 }, None)),
            ("chain", array(n, Platen::Rigid, Some(5.0))),
        ] {
            group.throughput(Throughput::Elements(cycles));
            group.bench_with_input(BenchmarkId::new(name, n), &a, |b, a| {
                b.iter(|| {
                    let mut s = a.start();
                    a.run_to(&mut s, cycles);
                    black_box(s.worn_mm[0])
                })
            });
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = rigid_against_hand, other_couplings
}
criterion_main!(benches);
