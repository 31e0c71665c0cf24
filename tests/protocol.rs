//! The engine protocol (docs/engine-protocol.md) against its do-nothing adapters
//! (`janus-null-adapter`, `adapters/null_adapter.py`): a whole conversation with each; each way an adapter can misbehave ending the
//! call with an error that names the engine, the step and the adapter's stderr, within the
//! timeout, with no child left behind; and the decoders fuzzed (proptest): any bytes decode to a
//! message or an error, never a panic.

mod common;

use common::{janus, sigterm_once_its_adapter_runs, text};
use janus::process_model::adapter::{Adapter, AdapterError};
use janus::process_model::protocol::{
    self, BlockDescription, HelloReply, ProtocolError, RigDescription, StepInput, StepState, RECENTRE,
    SET_BLOCK_HEIGHT,
};
use proptest::prelude::*;
use std::process::Command;
use std::time::{Duration, Instant};

fn null_adapter(misbehave: Option<&str>) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_janus-null-adapter"));
    if let Some(mode) = misbehave {
        command.args(["--misbehave", mode]);
    }
    command
}

fn rig(blocks: usize) -> RigDescription {
    let block = |i: usize| BlockDescription {
        offset_z_mm: 10.0 * i as f64,
        friction: 0.3,
        height_mm: 30.0,
        half_side_mm: 5.0,
        held: false,
    };
    RigDescription {
        blocks: (0..blocks).map(block).collect(),
        block_mass_t: 1e-4,
        platen_mass_t: 1e-3,
        platen_tilt_inertia_t_mm2: None,
        timestep_s: 1e-3,
        contact_frequency_hz: 1e4,
        platen_y_mm: 60.0,
        settings: serde_json::Value::Null,
    }
}

fn step_input(blocks: usize) -> StepInput {
    StepInput {
        slider_x_mm: 1.25,
        platen_force_n: -1000.0,
        platen_torque_n_mm: 0.0,
        lateral_n: vec![1.0; blocks],
        normal_n: vec![500.0; blocks],
    }
}

/// Whether process `pid` is gone (reaped, not a zombie).
fn gone(pid: u32) -> bool {
    !std::path::Path::new(&format!("/proc/{pid}")).exists()
}

/// Whether process `pid` has stopped running: gone, or dead and waiting for a parent that is not
/// janus to reap it (state Z in /proc/PID/stat).
fn dead(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .map_or(true, |stat| stat.rsplit(')').next().is_some_and(|rest| rest.trim_start().starts_with('Z')))
}

/// A whole conversation with a do-nothing adapter started by `command` that calls its engine
/// `engine`: the same for the Rust and the Python one.
fn whole_conversation(engine: &str, command: &mut Command) {
    let mut adapter = Adapter::spawn(engine, command, Duration::from_secs(10)).unwrap();
    let hello = adapter.hello().clone();
    assert_eq!((hello.protocol, hello.engine.as_str()), (protocol::PROTOCOL_VERSION, engine));
    assert_eq!(hello.supports, ["tilting_platen", "held_block", "chain"]);
    adapter.build(&rig(3)).unwrap();
    let state = adapter.step(&step_input(3)).unwrap();
    // The null engine puts the slider where it was told and the three blocks at rest.
    assert_eq!(state.slider_x_mm, 1.25);
    assert_eq!((state.load_n.len(), state.top_mm.len()), (3, 3));
    let mut request = Vec::new();
    protocol::encode_block_height(&mut request, 1, 29.5);
    assert!(adapter.call(SET_BLOCK_HEIGHT, &request).unwrap().is_empty());
    let moved = adapter.call(RECENTRE, &[]).unwrap();
    assert_eq!(protocol::get_f64s(RECENTRE, moved, 4).unwrap(), [0.0; 4]);
    let pid = adapter.id();
    adapter.shutdown().unwrap();
    assert!(gone(pid), "the adapter is reaped after shutdown");
}

#[test]
fn a_whole_conversation_with_the_null_adapter() {
    whole_conversation("null", &mut null_adapter(None));
}

#[test]
fn a_whole_conversation_with_the_python_null_adapter() {
    let mut command = Command::new("python3");
    command.arg(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("adapters/null_adapter.py"));
    whole_conversation("null-python", &mut command);
}

/// Runs the null adapter misbehaving in `mode` up to its first step: the error and the time.
fn misbehaving_step(mode: &str, timeout: Duration) -> (AdapterError, Duration, u32) {
    let mut adapter = Adapter::spawn("null", &mut null_adapter(Some(mode)), timeout).unwrap();
    adapter.build(&rig(2)).unwrap();
    let pid = adapter.id();
    let started = Instant::now();
    let error = adapter.step(&step_input(2)).unwrap_err();
    let took = started.elapsed();
    drop(adapter);
    (error, took, pid)
}

#[test]
fn an_adapter_that_exits_is_a_failure_that_quotes_its_stderr() {
    let (e, _, pid) = misbehaving_step("exit-at-step", Duration::from_secs(10));
    assert_eq!((e.engine.as_str(), e.step), ("null", "step"));
    assert_eq!(e.error, ProtocolError::Closed);
    assert!(e.stderr.iter().any(|l| l.contains("exiting at the first step")), "{e}");
    assert!(e.to_string().contains("exiting at the first step"), "{e}");
    assert!(gone(pid));
}

#[test]
fn an_adapter_that_hangs_is_stopped_at_the_timeout() {
    let (e, took, pid) = misbehaving_step("hang-at-step", Duration::from_millis(500));
    assert_eq!((e.step, &e.error), ("step", &ProtocolError::TimedOut));
    assert!(took >= Duration::from_millis(500) && took < Duration::from_secs(5), "{took:?}");
    assert!(gone(pid), "the hung adapter is killed and reaped");
}

#[test]
fn garbage_and_answers_out_of_order_are_failures_not_answers() {
    let (garbage, _, pid) = misbehaving_step("garbage-at-step", Duration::from_secs(10));
    assert_eq!(garbage.error, ProtocolError::FrameLength(u32::MAX as usize), "{garbage}");
    assert!(gone(pid));
    let (wrong, _, pid) = misbehaving_step("wrong-kind-at-step", Duration::from_secs(10));
    assert_eq!(wrong.error, ProtocolError::UnexpectedKind { expected: 0x83, got: 0x81 }, "{wrong}");
    assert!(gone(pid));
    let (stale, _, pid) = misbehaving_step("stale-id-at-step", Duration::from_secs(10));
    // The step is the third request (hello, build, step): answered as if it were the second.
    assert_eq!(stale.error, ProtocolError::UnexpectedId { expected: 3, got: 2 }, "{stale}");
    assert!(gone(pid));
}

/// An adapter started through a shell that starts the real one: dropping it must stop both (the
/// adapter's process group is killed, not only the child janus started).
#[test]
fn what_an_adapter_starts_is_stopped_with_it() {
    let null = env!("CARGO_BIN_EXE_janus-null-adapter");
    // (A background job's stdin is /dev/null unless redirected: hand it the shell's own.)
    let script = format!("exec 3<&0; {null} --misbehave hang-at-step <&3 & echo $! >&2; wait");
    let mut command = Command::new("sh");
    command.args(["-c", &script]);
    let mut adapter = Adapter::spawn("null", &mut command, Duration::from_millis(500)).unwrap();
    adapter.build(&rig(2)).unwrap();
    let e = adapter.step(&step_input(2)).unwrap_err();
    assert_eq!(e.error, ProtocolError::TimedOut, "{e}");
    let grandchild: u32 =
        e.stderr.first().and_then(|l| l.trim().parse().ok()).expect("the shell printed the pid");
    drop(adapter);
    std::thread::sleep(Duration::from_millis(100));
    assert!(dead(grandchild), "the adapter the shell started is still running");
}

#[test]
fn an_adapter_of_another_protocol_version_fails_the_handshake() {
    let Err(e) = Adapter::spawn("null", &mut null_adapter(Some("old-protocol")), Duration::from_secs(10))
    else {
        panic!("a version-0 adapter was accepted");
    };
    assert_eq!(e.step, "hello");
    assert!(e.to_string().contains("protocol version 0, janus speaks 1"), "{e}");
}

#[test]
fn an_adapter_that_cannot_start_says_which_command() {
    let Err(e) = Adapter::spawn("nowhere", &mut Command::new("/nonexistent/adapter"), Duration::from_secs(1))
    else {
        panic!("a missing adapter started");
    };
    assert_eq!((e.engine.as_str(), e.step), ("nowhere", "start"));
    assert!(e.to_string().contains("/nonexistent/adapter"), "{e}");
}

proptest! {
    #[test]
    fn step_messages_round_trip(
        values in prop::collection::vec(-1e9f64..1e9, 3 + 2 * 5),
        blocks in 0usize..=5,
    ) {
        let input = StepInput {
            slider_x_mm: values[0],
            platen_force_n: values[1],
            platen_torque_n_mm: values[2],
            lateral_n: values[3..3 + blocks].to_vec(),
            normal_n: values[8..8 + blocks].to_vec(),
        };
        let mut payload = Vec::new();
        input.encode(&mut payload);
        prop_assert_eq!(StepInput::decode(&payload, blocks).unwrap(), input);
        let state = StepState {
            slider_x_mm: values[0],
            top_mm: (0..blocks).map(|i| [values[i], values[i + 1]]).collect(),
            velocity_mm_per_s: (0..blocks).map(|i| [values[i + 2], -values[i]]).collect(),
            load_n: values[3..3 + blocks].to_vec(),
            ..StepState::default()
        };
        state.encode(&mut payload);
        prop_assert_eq!(StepState::decode(&payload, blocks).unwrap(), state);
    }

    /// Whatever an adapter writes, reading it gives a frame or an error: never a panic, never
    /// an allocation beyond the frame limit.
    #[test]
    fn any_bytes_decode_to_a_message_or_an_error(bytes in prop::collection::vec(any::<u8>(), 0..64), blocks in 0usize..4) {
        let mut payload = Vec::new();
        if let Ok((kind, id)) = protocol::read_frame(&mut bytes.as_slice(), &mut payload) {
            prop_assert!(payload.len() < protocol::MAX_FRAME_BYTES);
            let _ = protocol::expect_reply(protocol::STEP, 7, kind, id, &payload);
        }
        let _ = StepState::decode(&bytes, blocks);
        let _ = protocol::decode_block_height(&bytes);
        let _ = protocol::from_json::<HelloReply>(&bytes);
    }
}

/// `--engine NAME=COMMAND` runs a user's adapter as a model beside the built-in ones: one that
/// crashes at its first step ends its own run as a rig failure (exit 3) that names the model, the
/// engine, the protocol step and the adapter's stderr, and the other models' results are kept
/// in the report.
#[test]
fn a_user_engine_that_crashes_ends_its_run_with_exit_3_and_the_other_models_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report.json");
    let engine = format!("crashy={} --misbehave exit-at-step", env!("CARGO_BIN_EXE_janus-null-adapter"));
    let out = janus(&[
        "validate",
        "scenarios/steady_wear.ron",
        "--models",
        "map,closed-form",
        "--engine",
        &engine,
        "--report",
        report.to_str().unwrap(),
    ]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(3), "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("crashy failed at cycle 0"), "{stdout}");
    assert!(
        stdout.contains("protocol step `step`") && stdout.contains("exiting at the first step"),
        "{stdout}"
    );
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let models = &report["scenarios"][0]["models"];
    assert_eq!(models["closed-form"]["regime"], "steady_wear", "{models}");
    assert_eq!(models["map"]["regime"], "steady_wear", "{models}");
}

/// Naming an engine janus cannot start is a usage error (exit 2, nothing run) that says what to
/// do: an unknown name lists the models and `--engine`; a registered one whose program is missing
/// gives its install command; `--engine` without `=` shows the form.
#[test]
fn an_engine_janus_cannot_start_is_refused_before_anything_runs_with_what_to_do() {
    let unknown = janus(&["validate", "scenarios/steady_wear.ron", "--models", "map,no-such-engine"]);
    assert_eq!(unknown.status.code(), Some(2));
    let why = text(&unknown.stderr);
    assert!(
        why.contains("no model or engine is named no-such-engine") && why.contains("--engine NAME=COMMAND"),
        "{why}"
    );
    assert!(text(&unknown.stdout).is_empty(), "nothing ran: {}", text(&unknown.stdout));

    let missing = janus(&[
        "validate",
        "scenarios/steady_wear.ron",
        "--models",
        "map",
        "--engine",
        "ghost=no/such/adapter",
    ]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(
        text(&missing.stderr).contains("engine ghost: its adapter's program no/such/adapter is missing"),
        "{}",
        text(&missing.stderr)
    );

    let malformed = janus(&["conformance", "--engine", "python3 adapter.py"]);
    assert_eq!(malformed.status.code(), Some(2));
    assert!(text(&malformed.stderr).contains("NAME=COMMAND"), "{}", text(&malformed.stderr));
}

/// SIGTERM (or Ctrl-C) while an external engine's adapter hangs: janus gives up on it about a
/// second after the signal (`protocol::STOP_GRACE`), not at its 30 s timeout, exits 130 as a
/// stopped run does, and the adapter is gone with it.
#[test]
fn a_signal_while_an_adapter_hangs_stops_janus_within_seconds() {
    let engine = format!("hung={} --misbehave hang-at-step", env!("CARGO_BIN_EXE_janus-null-adapter"));
    let args = ["validate", "scenarios/steady_wear.ron", "--models", "map", "--engine", &engine];
    // Half a second after the adapter started it hangs at its first step.
    let (status, took, adapter) = sigterm_once_its_adapter_runs(&args, Duration::from_millis(500));
    assert_eq!(status.code(), Some(130), "stopped by SIGTERM");
    assert!(took < 4.0, "stopped {took:.1} s after the signal");
    std::thread::sleep(Duration::from_millis(200));
    assert!(dead(adapter), "the adapter outlived janus");
}
