//! The engine protocol's round trip per rig step (docs/engine-protocol.md): one `step` request
//! and its reply through a child process that does nothing else, the compiled do-nothing adapter
//! (`janus-null-adapter`) and the Python one (`adapters/null_adapter.py`, skipped if `python3` is
//! missing), for 2 blocks (ids `compiled`, `python`), 4 and 16 (`compiled_4_blocks`, ...): the
//! protocol's share of an external engine's rig step at each size of benches/rig.rs. The
//! protocol's targets (issue 30), two blocks: at most 20 us median compiled, 60 us Python. Medians: `target/criterion/protocol_step_round_trip/*/new/estimates.json`.
//! Run: `cargo bench --profile dev --bench protocol`.

use criterion::{criterion_group, criterion_main, Criterion};
use janus::process_model::adapter::{Adapter, DEFAULT_TIMEOUT};
use janus::process_model::protocol::{BlockDescription, RigDescription, StepInput};
use std::process::Command;

/// Table 1's rig with `blocks` blocks in protocol terms (the null adapters read only the count).
fn rig_of(blocks: usize) -> RigDescription {
    let block = |offset_z_mm, friction| BlockDescription {
        offset_z_mm,
        friction,
        height_mm: 30.0,
        half_side_mm: 5.0,
        held: false,
    };
    RigDescription {
        blocks: (0..blocks).map(|i| block(10.0 * i as f64 - 10.0, 0.3)).collect(),
        block_mass_t: 1e-4,
        platen_mass_t: 1e-3,
        platen_tilt_inertia_t_mm2: None,
        timestep_s: 1e-3,
        contact_frequency_hz: 1e4,
        platen_y_mm: 60.0,
        settings: serde_json::Value::Null,
    }
}

fn round_trip(c: &mut Criterion) {
    let mut group = c.benchmark_group("protocol_step_round_trip");
    let python = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("adapters/null_adapter.py");
    let adapters = [
        ("compiled", Command::new(env!("CARGO_BIN_EXE_janus-null-adapter"))),
        ("python", {
            let mut command = Command::new("python3");
            command.arg(python);
            command
        }),
    ];
    for (name, mut command) in adapters {
        for blocks in [2, 4, 16] {
            let mut adapter = match Adapter::spawn(name, &mut command, DEFAULT_TIMEOUT) {
                Ok(adapter) => adapter,
                Err(e) => {
                    eprintln!("skipping the {name} adapter: {e}");
                    break;
                }
            };
            adapter.build(&rig_of(blocks)).expect("the null adapter builds any rig");
            let input = StepInput {
                slider_x_mm: 1.0,
                platen_force_n: -1000.0,
                platen_torque_n_mm: 0.0,
                lateral_n: vec![1.0; blocks],
                normal_n: vec![500.0; blocks],
            };
            let id = if blocks == 2 { name.to_string() } else { format!("{name}_{blocks}_blocks") };
            group.bench_function(id, |b| b.iter(|| adapter.step(&input).expect("the null adapter steps")));
            adapter.shutdown().expect("the null adapter shuts down");
        }
    }
    group.finish();
}

criterion_group!(benches, round_trip);
criterion_main!(benches);
