//! The adapter as a child process: started, handshaken, asked one request at a time, and never
//! left behind. Whatever the adapter does (exits, crashes, hangs, writes garbage, answers out of
//! order), a call returns an [`AdapterError`] that names the engine, the protocol step and the
//! adapter's last lines of stderr, within the timeout; an adapter that timed out is killed.
//! Dropping an [`Adapter`] kills its process group (the adapter and whatever it started) and
//! reaps it.
//!
//! Replies are read with a [`SpinningReader`], which enforces the call's deadline.

use super::protocol::{
    self, Hello, HelloReply, ProtocolError, RigDescription, SpinningReader, StepInput, StepState, BUILD,
    HELLO, PROTOCOL_VERSION, SHUTDOWN, STEP,
};
use std::collections::VecDeque;
use std::io::{BufRead, BufReader, BufWriter};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The longest wait for any answer, unless the caller gives another (issue 30: 30 s or less).
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(30);
/// Lines of the adapter's stderr kept for an error.
const STDERR_LINES: usize = 20;

/// A call that failed: which engine, at which protocol step, why, and what the adapter last said.
#[derive(Debug, thiserror::Error)]
#[error("engine {engine}: protocol step `{step}`: {error}{}", stderr_block(.stderr))]
pub struct AdapterError {
    pub engine: String,
    pub step: &'static str,
    pub error: ProtocolError,
    pub stderr: Vec<String>,
}

fn stderr_block(lines: &[String]) -> String {
    if lines.is_empty() {
        "\n  (the adapter wrote nothing to stderr)".into()
    } else {
        format!("\n  the adapter's last lines of stderr:\n    {}", lines.join("\n    "))
    }
}

/// A running adapter after a successful handshake.
pub struct Adapter {
    hello: HelloReply,
    child: Child,
    stdin: BufWriter<ChildStdin>,
    stdout: BufReader<SpinningReader<ChildStdout>>,
    stderr: Arc<Mutex<VecDeque<String>>>,
    timeout: Duration,
    /// The reply being read and the request being sent, reused; the blocks of the rig built.
    payload: Vec<u8>,
    request: Vec<u8>,
    blocks: usize,
    /// The last request's id.
    last_id: u32,
}

impl Adapter {
    /// Starts `command` as engine `engine` (its name until the handshake gives the engine's own)
    /// and shakes hands: protocol versions must match.
    pub fn spawn(engine: &str, command: &mut Command, timeout: Duration) -> Result<Adapter, AdapterError> {
        let fail = |error| AdapterError { engine: engine.into(), step: "start", error, stderr: Vec::new() };
        // Its own process group, so that whatever it starts is stopped with it.
        let mut child = std::os::unix::process::CommandExt::process_group(command, 0)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| fail(ProtocolError::Io(format!("cannot start {command:?}: {e}"))))?;
        let (stdin, stdout, stderr_pipe) = (
            child.stdin.take().expect("piped"),
            child.stdout.take().expect("piped"),
            child.stderr.take().expect("piped"),
        );
        let stdout = match SpinningReader::new(stdout) {
            Ok(stdout) => stdout,
            Err(e) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(fail(ProtocolError::Io(format!(
                    "cannot make the adapter's stdout non-blocking: {e}"
                ))));
            }
        };
        let stderr = Arc::new(Mutex::new(VecDeque::with_capacity(STDERR_LINES)));
        let tail = Arc::clone(&stderr);
        std::thread::spawn(move || {
            for line in BufReader::new(stderr_pipe).lines().map_while(Result::ok) {
                let mut tail = tail.lock().expect("stderr tail");
                if tail.len() == STDERR_LINES {
                    tail.pop_front();
                }
                tail.push_back(line);
            }
        });
        let mut adapter = Adapter {
            hello: HelloReply {
                protocol: 0,
                engine: engine.into(),
                engine_version: String::new(),
                supports: Vec::new(),
            },
            child,
            stdin: BufWriter::new(stdin),
            stdout: BufReader::new(stdout),
            stderr,
            timeout,
            payload: Vec::new(),
            request: Vec::new(),
            blocks: 0,
            last_id: 0,
        };
        let hello =
            Hello { protocol: PROTOCOL_VERSION, client: concat!("janus ", env!("CARGO_PKG_VERSION")).into() };
        let reply = adapter.call(HELLO, &protocol::to_json(&hello))?;
        let hello: HelloReply = protocol::from_json(reply).map_err(|e| adapter.error(HELLO, e))?;
        if hello.protocol != PROTOCOL_VERSION {
            let e = ProtocolError::Adapter(format!(
                "it speaks protocol version {}, janus speaks {PROTOCOL_VERSION}: update the adapter or janus",
                hello.protocol
            ));
            return Err(adapter.error(HELLO, e));
        }
        adapter.hello = hello;
        Ok(adapter)
    }

    /// What the adapter said in the handshake: its engine, the engine's release, what it supports.
    pub fn hello(&self) -> &HelloReply {
        &self.hello
    }

    /// The adapter's process id (while it runs).
    pub fn id(&self) -> u32 {
        self.child.id()
    }

    /// Sends request `kind` with `payload` and returns the reply's payload, once the reply is
    /// known to answer it. An adapter that does not answer within the timeout is killed.
    pub fn call(&mut self, kind: u8, payload: &[u8]) -> Result<&[u8], AdapterError> {
        self.stdout.get_mut().deadline = Some(Instant::now() + self.timeout);
        self.last_id = self.last_id.wrapping_add(1);
        let id = self.last_id;
        let answered = protocol::write_frame(&mut self.stdin, kind, id, payload)
            .and_then(|()| protocol::read_frame(&mut self.stdout, &mut self.payload))
            .and_then(|(reply, reply_id)| protocol::expect_reply(kind, id, reply, reply_id, &self.payload));
        match answered {
            Ok(()) => Ok(&self.payload),
            Err(e) => Err(self.error(kind, e)),
        }
    }

    /// Builds the rig in the adapter's engine.
    pub fn build(&mut self, rig: &RigDescription) -> Result<(), AdapterError> {
        self.call(BUILD, &protocol::to_json(rig))?;
        self.blocks = rig.blocks.len();
        Ok(())
    }

    /// One rig step: the adapter applies `input`'s forces, drives the slider and steps; the
    /// state after it.
    pub fn step(&mut self, input: &StepInput) -> Result<StepState, AdapterError> {
        let mut request = std::mem::take(&mut self.request);
        input.encode(&mut request);
        let reply = self.call(STEP, &request).map(|_| ());
        self.request = request;
        reply?;
        StepState::decode(&self.payload, self.blocks).map_err(|e| self.error(STEP, e))
    }

    /// An error at request `kind`, with the adapter's last words; an adapter that timed out or
    /// broke the protocol is stopped, so that nothing it does later is read as an answer.
    fn error(&mut self, kind: u8, error: ProtocolError) -> AdapterError {
        self.stop();
        // The stderr reader ends when the adapter's stderr closes; give it a moment to take them.
        std::thread::sleep(Duration::from_millis(50));
        AdapterError {
            engine: self.hello.engine.clone(),
            step: protocol::kind_name(kind),
            error,
            stderr: self.stderr.lock().expect("stderr tail").iter().cloned().collect(),
        }
    }

    /// Asks the adapter to exit, then reaps it (killed if it does not).
    pub fn shutdown(mut self) -> Result<(), AdapterError> {
        self.call(SHUTDOWN, &[]).map(|_| ())
    }

    /// Kills the adapter's process group (the adapter and whatever it started) and reaps it.
    fn stop(&mut self) {
        if let Some(group) = rustix::process::Pid::from_raw(self.child.id() as i32) {
            let _ = rustix::process::kill_process_group(group, rustix::process::Signal::KILL);
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Adapter {
    fn drop(&mut self) {
        // An adapter that answered shutdown may still be exiting: a moment, then kill.
        let patience = Instant::now() + Duration::from_millis(200);
        while matches!(self.child.try_wait(), Ok(None)) && Instant::now() < patience {
            std::thread::sleep(Duration::from_millis(2));
        }
        self.stop();
    }
}
