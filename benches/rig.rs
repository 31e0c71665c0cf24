//! One physics step of the rig (spring forces, slider target, health check, engine step) against
//! a bare engine step of the same bodies, in the same run, for both engine precisions; and one
//! whole stroke, whose rate is the rig's strokes per second.
//! Run: `cargo bench --profile dev --bench rig`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use janus::rapier_model::rig::EngineRig;
use janus::rapier_model::settings::RapierSettings;
use janus::rapier_model::{engine_f32, engine_f64};
use janus::scenario::Scenario;

const STEPS: u64 = 1000;

fn rig_in<R: EngineRig>(c: &mut Criterion, precision: &str) {
    let params = Scenario::table1().params();
    let settings = RapierSettings::default();
    let settled = || {
        let mut rig = R::new(&params, &settings);
        rig.set_worn_heights([0.0, 0.0]).expect("the rig settles");
        rig
    };
    let mut group = c.benchmark_group(format!("table1_rig_{precision}_1000_steps"));
    group.throughput(Throughput::Elements(STEPS));
    let mut with_rig = settled();
    group.bench_function("rig_step", |b| b.iter(|| with_rig.settle(STEPS).expect("the rig stays sound")));
    let mut bare = settled();
    group.bench_function("bare_engine_step", |b| {
        b.iter(|| {
            for _ in 0..STEPS {
                bare.step_engine_only();
            }
        })
    });
    group.finish();

    let mut group = c.benchmark_group(format!("table1_rig_{precision}_stroke"));
    group.throughput(Throughput::Elements(1));
    let mut stroking = settled();
    group.bench_function("stroke", |b| b.iter(|| stroking.stroke(None).expect("the rig stays sound")));
    group.finish();
}

fn rig(c: &mut Criterion) {
    rig_in::<engine_f64::RapierRig>(c, "f64");
    rig_in::<engine_f32::RapierRig>(c, "f32");
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = rig
}
criterion_main!(benches);
