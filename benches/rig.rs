//! One physics step of the rig (spring forces, slider target, health check, engine step) against
//! a bare engine step of the same bodies, in the same run. Run: `cargo bench --profile dev --bench rig`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use janus::rapier_model::rig::RapierRig;
use janus::rapier_model::settings::RapierSettings;
use janus::scenario::Scenario;

const STEPS: u64 = 1000;

fn rig(c: &mut Criterion) {
    let params = Scenario::table1().params();
    let settings = RapierSettings::default();
    let mut group = c.benchmark_group("table1_rig_1000_steps");
    group.throughput(Throughput::Elements(STEPS));
    let mut with_rig = RapierRig::new(&params, &settings);
    with_rig.set_worn_heights([0.0, 0.0]).expect("the rig settles");
    group.bench_function("rig_step", |b| b.iter(|| with_rig.settle(STEPS).expect("the rig stays sound")));
    let mut bare = RapierRig::new(&params, &settings);
    bare.set_worn_heights([0.0, 0.0]).expect("the rig settles");
    group.bench_function("bare_engine_step", |b| {
        b.iter(|| {
            for _ in 0..STEPS {
                bare.step_engine_only();
            }
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = rig
}
criterion_main!(benches);
