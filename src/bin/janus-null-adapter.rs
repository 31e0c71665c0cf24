//! The engine protocol's do-nothing adapter (docs/engine-protocol.md): it answers every request
//! correctly and simulates nothing (the slider stands where it is told, the blocks and platen at
//! rest, no load). It is what the protocol's own cost is measured against (`benches/protocol.rs`)
//! and what the client's tests talk to. With `--misbehave MODE` it does one thing wrong, for
//! those tests: `exit-at-step`, `hang-at-step`, `garbage-at-step`, `wrong-kind-at-step`,
//! `stale-id-at-step` (answers the step as if it were the request before), `old-protocol`.

use janus::process_model::protocol::{self, HelloReply, RigDescription, StepInput, StepState};
use std::io::{BufReader, BufWriter, Write};

fn main() {
    let mode = std::env::args().skip_while(|a| a != "--misbehave").nth(1).unwrap_or_default();
    let stdin =
        protocol::SpinningReader::new(std::io::stdin()).unwrap_or_else(|e| fail(&format!("stdin: {e}")));
    let (mut input, mut output) = (BufReader::new(stdin), BufWriter::new(std::io::stdout().lock()));
    let (mut payload, mut reply, mut blocks) = (Vec::new(), Vec::new(), 0);
    loop {
        let (kind, id) = match protocol::read_frame(&mut input, &mut payload) {
            Ok(frame) => frame,
            Err(protocol::ProtocolError::Closed) => return,
            Err(e) => fail(&format!("reading a request: {e}")),
        };
        reply.clear();
        match kind {
            protocol::HELLO => {
                let version = if mode == "old-protocol" { 0 } else { protocol::PROTOCOL_VERSION };
                let supports = protocol::Capability::ALL.iter().map(|c| c.name().to_string()).collect();
                let hello = HelloReply {
                    protocol: version,
                    engine: "null".into(),
                    engine_version: concat!("null ", env!("CARGO_PKG_VERSION")).into(),
                    supports,
                };
                reply = protocol::to_json(&hello);
            }
            protocol::BUILD => match protocol::from_json::<RigDescription>(&payload) {
                Ok(rig) => {
                    blocks = rig.blocks.len();
                    reply = b"{}".to_vec();
                }
                Err(e) => {
                    let message = protocol::to_json(&serde_json::json!({ "message": e.to_string() }));
                    write(&mut output, protocol::ERROR, id, &message);
                    continue;
                }
            },
            protocol::STEP => {
                match mode.as_str() {
                    "exit-at-step" => fail("exiting at the first step, as asked"),
                    "hang-at-step" => loop {
                        std::thread::sleep(std::time::Duration::from_secs(60));
                    },
                    "garbage-at-step" => {
                        let _ = output.write_all(&[0xFF; 64]);
                        let _ = output.flush();
                        continue;
                    }
                    "wrong-kind-at-step" => {
                        write(&mut output, protocol::HELLO | protocol::REPLY, id, b"{}");
                        continue;
                    }
                    _ => {}
                }
                let step = StepInput::decode(&payload, blocks).unwrap_or_else(|e| fail(&e.to_string()));
                let state = StepState {
                    slider_x_mm: step.slider_x_mm,
                    top_mm: vec![[0.0; 2]; blocks],
                    velocity_mm_per_s: vec![[0.0; 2]; blocks],
                    load_n: vec![0.0; blocks],
                    ..StepState::default()
                };
                state.encode(&mut reply);
            }
            protocol::SET_BLOCK_HEIGHT => {
                protocol::decode_block_height(&payload).unwrap_or_else(|e| fail(&e.to_string()));
            }
            protocol::RECENTRE => protocol::put_f64s(&mut reply, std::iter::repeat_n(0.0, 1 + blocks)),
            protocol::SHUTDOWN => {
                write(&mut output, kind | protocol::REPLY, id, &[]);
                return;
            }
            other => {
                let message = format!("unknown request kind {other:#04x}");
                write(
                    &mut output,
                    protocol::ERROR,
                    id,
                    &protocol::to_json(&serde_json::json!({ "message": message })),
                );
                continue;
            }
        }
        let id = if kind == protocol::STEP && mode == "stale-id-at-step" { id.wrapping_sub(1) } else { id };
        write(&mut output, kind | protocol::REPLY, id, &reply);
    }
}

fn write(output: &mut impl Write, kind: u8, id: u32, payload: &[u8]) {
    protocol::write_frame(output, kind, id, payload)
        .unwrap_or_else(|e| fail(&format!("writing a reply: {e}")));
}

fn fail(message: &str) -> ! {
    eprintln!("null adapter: {message}");
    std::process::exit(2)
}
