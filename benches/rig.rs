//! One physics step of the rig (spring forces, slider target, health check, engine step) against
//! a bare engine step of the same bodies, in the same run, for both rapier precisions and avian
//! (ids `table1_rig_avian_*`) and MuJoCo with `--features mujoco` (`table1_rig_mujoco_*`); and one
//! whole stroke, whose rate is the rig's strokes per second; each for N = 2 (Table 1), 4 and 16
//! blocks on the rigid platen (the pair's ids unsuffixed, as before N blocks); and every installed
//! external engine of adapters/registry/ (ids `table1_rig_mujoco_py_3_17_*`).
//! Run: `cargo bench --profile dev --bench rig`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use janus::analytic::array::BlockArray;
use janus::process_model::rig::{ProcessExtras, ProcessRig};
use janus::rapier_model::{engine_f32, engine_f64};
use janus::rig::contract::EngineRig;
use janus::rig::settings::RigSettings;
use janus::scenario::Scenario;

const STEPS: u64 = 1000;

/// Table 1's rig, filled up to `blocks` with copies of block a (at the default positions).
fn array_of(blocks: usize) -> BlockArray {
    let mut s = Scenario::table1();
    s.blocks.resize(blocks, s.blocks[0].clone());
    BlockArray::from_scenario(&s)
}

/// `block_counts` beyond the pair: avian's rig blows up from 12 blocks on (docs/engine-findings.md,
/// avian 6), and in MuJoCo's sixteen blocks of 62.5 N one chatters through the slider (MuJoCo 3),
/// so those two are measured at 4 and 8.
fn rig_in<R: EngineRig>(c: &mut Criterion, precision: &str, block_counts: [usize; 2], extras: &R::Extras) {
    let array = array_of(2);
    let settings = RigSettings::default();
    let settled = |array: &BlockArray| {
        let mut rig = R::new(array, &settings, extras).expect("the rig builds");
        rig.set_worn_heights(&vec![0.0; array.len()]).expect("the rig settles");
        rig
    };
    let mut group = c.benchmark_group(format!("table1_rig_{precision}_1000_steps"));
    group.throughput(Throughput::Elements(STEPS));
    for blocks in std::iter::once(2).chain(block_counts) {
        let suffix = if blocks == 2 { String::new() } else { format!("_{blocks}_blocks") };
        let array = array_of(blocks);
        let mut with_rig = settled(&array);
        group.bench_function(format!("rig_step{suffix}"), |b| {
            b.iter(|| with_rig.settle(STEPS).expect("the rig stays sound"))
        });
        let mut bare = settled(&array);
        group.bench_function(format!("bare_engine_step{suffix}"), |b| {
            b.iter(|| {
                for _ in 0..STEPS {
                    bare.step_engine_only();
                }
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group(format!("table1_rig_{precision}_stroke"));
    group.throughput(Throughput::Elements(1));
    let mut stroking = settled(&array);
    group.bench_function("stroke", |b| b.iter(|| stroking.stroke(None).expect("the rig stays sound")));
    for blocks in block_counts {
        let mut stroking = settled(&array_of(blocks));
        group.bench_function(format!("stroke_{blocks}_blocks"), |b| {
            b.iter(|| stroking.stroke(None).expect("the rig stays sound"))
        });
    }
    group.finish();
}

fn rig(c: &mut Criterion) {
    rig_in::<engine_f64::RapierRig>(c, "f64", [4, 16], &Default::default());
    rig_in::<engine_f32::RapierRig>(c, "f32", [4, 16], &Default::default());
    #[cfg(feature = "avian")]
    rig_in::<janus::avian_model::engine::AvianRig>(c, "avian", [4, 8], &Default::default());
    #[cfg(feature = "mujoco")]
    rig_in::<janus::mujoco_model::engine::MujocoRig>(c, "mujoco", [4, 8], &Default::default());
    // Every installed external engine, over the engine protocol (`table1_rig_<name>_*`, the name's
    // dots and dashes as underscores): its share of the protocol is benches/protocol.rs's round
    // trip beside these.
    for external in janus::process_model::registry::shipped().expect("the registry reads") {
        if external.not_installed().is_none() {
            let extras = ProcessExtras::new(external.engine());
            // MuJoCo's sixteen blocks chatter through the slider through Python too (MuJoCo 3).
            let counts =
                if external.adapter().settings_block.as_deref() == Some("mujoco") { [4, 8] } else { [4, 16] };
            rig_in::<ProcessRig>(c, &external.name.as_str().replace(['.', '-'], "_"), counts, &extras);
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = rig
}
criterion_main!(benches);
