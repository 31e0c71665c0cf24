//! The engine protocol's messages and their encoding (docs/engine-protocol.md, version
//! [`PROTOCOL_VERSION`]): janus sends requests on the adapter's stdin, the adapter answers each
//! with one reply on its stdout, in order. A frame is a little-endian u32 length, then that many
//! bytes: a kind byte and its payload. The handshake and the rig's description are JSON (sent
//! once, readable in any language); the per-step messages are fixed runs of little-endian f64
//! (no parsing on the path that runs every rig step). Every frame carries a request id (u32)
//! after its kind; a reply carries its request's id and its kind with the high bit set, so that
//! an answer out of order or repeated is caught at once (as JSON-RPC's ids do for the Language
//! Server Protocol). [`ERROR`] answers any request the adapter could not carry out.

use std::io::{Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The protocol version janus speaks; an adapter that answers the handshake with another fails
/// it.
pub const PROTOCOL_VERSION: u32 = 1;

/// A frame's bytes before its payload, after the length: kind (u8) and id (u32).
pub const FRAME_HEADER_BYTES: usize = 5;

/// The longest frame either side may send (1 MiB): far above any message of a rig of a hundred
/// blocks, and short enough that a length read from garbage cannot make janus allocate much.
pub const MAX_FRAME_BYTES: usize = 1 << 20;

/// Request kinds; the reply to each is `kind | REPLY`.
pub const HELLO: u8 = 0x01;
pub const BUILD: u8 = 0x02;
pub const STEP: u8 = 0x03;
pub const SET_BLOCK_HEIGHT: u8 = 0x04;
pub const RECENTRE: u8 = 0x05;
pub const SHUTDOWN: u8 = 0x0F;
/// Set on a reply's kind.
pub const REPLY: u8 = 0x80;
/// The reply to a request the adapter could not carry out: a JSON `{"message": "..."}`.
pub const ERROR: u8 = 0xFF;

/// A request kind's name in the protocol's docs, for errors.
pub fn kind_name(kind: u8) -> &'static str {
    match kind & !REPLY {
        HELLO => "hello",
        BUILD => "build",
        STEP => "step",
        SET_BLOCK_HEIGHT => "set_block_height",
        RECENTRE => "recentre",
        SHUTDOWN => "shutdown",
        _ => "unknown",
    }
}

/// Values in a [`STEP`] request before the blocks' (slider target, platen force and torque).
pub const STEP_HEADER_VALUES: usize = 3;
/// Values per block in a [`STEP`] request (lateral and normal spring force).
pub const STEP_BLOCK_VALUES: usize = 2;
/// Values in a [`STEP`] reply before the blocks' (slider x; platen y, vy, tilt, spin).
pub const STATE_HEADER_VALUES: usize = 5;
/// Values per block in a [`STEP`] reply (x, y, vx, vy of its top face; its contact load).
pub const STATE_BLOCK_VALUES: usize = 5;

/// What went wrong on the wire, said so that the user knows which side to look at.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ProtocolError {
    #[error("the adapter closed its stdout (it exited or crashed)")]
    Closed,
    #[error("reading or writing the adapter's pipes failed: {0}")]
    Io(String),
    #[error("a frame of {0} bytes is outside {FRAME_HEADER_BYTES} to {MAX_FRAME_BYTES} bytes: the adapter wrote something that is not a frame")]
    FrameLength(usize),
    #[error("expected the reply to request {expected}, got one to {got}: the adapter answered out of order or twice")]
    UnexpectedId { expected: u32, got: u32 },
    #[error("expected reply kind {expected:#04x}, got {got:#04x}: the adapter answered out of order or wrote garbage")]
    UnexpectedKind { expected: u8, got: u8 },
    #[error("reply kind {kind:#04x} carries {got} bytes where {expected} were expected")]
    PayloadLength { kind: u8, expected: usize, got: usize },
    #[error("the adapter's reply is not the JSON the protocol asks for: {0}")]
    Json(String),
    #[error("the adapter reported an error: {0}")]
    Adapter(String),
    #[error("no answer within the timeout (the adapter hangs or is far too slow); it was stopped")]
    TimedOut,
    #[error("janus was asked to stop (Ctrl-C or a signal) while it waited for the adapter; it was stopped")]
    Abandoned,
}

impl From<std::io::Error> for ProtocolError {
    fn from(e: std::io::Error) -> Self {
        if e.kind() == std::io::ErrorKind::UnexpectedEof {
            ProtocolError::Closed
        } else if e.kind() == std::io::ErrorKind::TimedOut {
            ProtocolError::TimedOut
        } else if e.kind() == std::io::ErrorKind::Other && e.to_string() == ABANDONED_MESSAGE {
            ProtocolError::Abandoned
        } else {
            ProtocolError::Io(e.to_string())
        }
    }
}

/// The handshake's request: the protocol version janus speaks and janus's own version.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Hello {
    pub protocol: u32,
    pub client: String,
}

/// The handshake's reply: the protocol version the adapter speaks, the engine it runs and that
/// engine's release, and which rigs it can build.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HelloReply {
    pub protocol: u32,
    pub engine: String,
    pub engine_version: String,
    /// Any of [`Capability`]'s names.
    #[serde(default)]
    pub supports: Vec<String>,
}

/// What a rig may need beyond two blocks on a rigid platen, as the handshake names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Capability {
    TiltingPlaten,
    HeldBlock,
    Chain,
}

impl Capability {
    pub const ALL: [Capability; 3] = [Capability::TiltingPlaten, Capability::HeldBlock, Capability::Chain];

    pub fn name(self) -> &'static str {
        match self {
            Capability::TiltingPlaten => "tilting_platen",
            Capability::HeldBlock => "held_block",
            Capability::Chain => "chain",
        }
    }
}

/// One rig step's input: where the slider must stand at its end and the spring forces janus
/// computed from the state before it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepInput {
    pub slider_x_mm: f64,
    /// The load and normal springs' net force on the platen along y [N].
    pub platen_force_n: f64,
    /// The torsional spring's torque on a tilting platen about the sliding axis [N mm].
    pub platen_torque_n_mm: f64,
    /// Each block's lateral spring force along x [N].
    pub lateral_n: Vec<f64>,
    /// Each block's normal spring force, down on the block and up on the platen [N].
    pub normal_n: Vec<f64>,
}

/// The rig's state after a step, as the next step's spring forces and the stroke need it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepState {
    pub slider_x_mm: f64,
    pub platen_y_mm: f64,
    pub platen_vy_mm_per_s: f64,
    pub platen_tilt_rad: f64,
    pub platen_spin_rad_per_s: f64,
    /// Per block: its top face's x and y [mm] and their rates [mm/s].
    pub top_mm: Vec<[f64; 2]>,
    pub velocity_mm_per_s: Vec<[f64; 2]>,
    /// Per block: its normal force on the slider over the step [N].
    pub load_n: Vec<f64>,
}

/// How long a read spins on its pipe before sleeping in poll(2): longer than a do-nothing round
/// trip, short beside an engine step of a millisecond.
pub const SPIN: Duration = Duration::from_micros(200);

/// The longest one poll(2) waits before the reader looks whether janus is stopping.
const STOP_CHECK: Duration = Duration::from_millis(50);

/// How long a wait for an answer may go on once janus is stopping: an adapter that works answers
/// a step within microseconds, so its run stops at its next sample as any run does; one that
/// hangs is given up on after this, not after its timeout.
pub const STOP_GRACE: Duration = Duration::from_secs(1);

/// Set once janus is asked to stop ([`stopping`]).
static STOPPING: AtomicBool = AtomicBool::new(false);
const ABANDONED_MESSAGE: &str = "janus is stopping";

/// Says that janus is stopping (Ctrl-C, SIGTERM): from now on a wait for an adapter's answer that
/// has lasted [`STOP_GRACE`] ends as [`ProtocolError::Abandoned`], so that a hung adapter holds
/// janus for about a second, not for its timeout.
pub fn stopping() {
    STOPPING.store(true, Ordering::SeqCst);
}

/// A pipe read without sleeping at first: non-blocking, spun on for [`SPIN`], then waited on in
/// poll(2), until `deadline` if there is one (then `TimedOut`). On this 2-core virtual machine a
/// process woken from a blocking read costs some 70 us (two processes ping-ponging a byte through
/// pipes: median 72 to 81 us blocking on both sides, 7.4 us with one side spinning, 4.6 us with
/// both), more than the protocol's whole budget; both ends of the protocol spin.
pub struct SpinningReader<R> {
    inner: R,
    pub deadline: Option<Instant>,
}

impl<R: Read + std::os::fd::AsFd> SpinningReader<R> {
    /// Makes `inner`'s file non-blocking.
    pub fn new(inner: R) -> std::io::Result<SpinningReader<R>> {
        let flags = rustix::fs::fcntl_getfl(&inner)?;
        rustix::fs::fcntl_setfl(&inner, flags | rustix::fs::OFlags::NONBLOCK)?;
        Ok(SpinningReader { inner, deadline: None })
    }
}

impl<R: Read + std::os::fd::AsFd> Read for SpinningReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let waiting_since = Instant::now();
        let spin_until = waiting_since + SPIN;
        loop {
            match self.inner.read(buf) {
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::Interrupted
                    ) => {}
                done => return done,
            }
            let now = Instant::now();
            if self.deadline.is_some_and(|d| now >= d) {
                return Err(std::io::ErrorKind::TimedOut.into());
            }
            if STOPPING.load(Ordering::Relaxed) && now >= waiting_since + STOP_GRACE {
                // Not `Interrupted`: `read_exact` retries those.
                return Err(std::io::Error::other(ABANDONED_MESSAGE));
            }
            if now < spin_until {
                // Yield rather than spin: with more busy processes than cores (two runs, each
                // janus and its adapter, on two cores) a spinning reader takes the core its
                // peer needs to answer; measured in docs/engine-protocol.md, "Cost".
                std::thread::yield_now();
                continue;
            }
            let wait = self.deadline.map_or(STOP_CHECK, |d| (d - now).min(STOP_CHECK));
            let wait = rustix::event::Timespec::try_from(wait).ok();
            let mut fds = [rustix::event::PollFd::new(&self.inner, rustix::event::PollFlags::IN)];
            match rustix::event::poll(&mut fds, wait.as_ref()) {
                Ok(_) | Err(rustix::io::Errno::INTR) => {}
                Err(e) => return Err(e.into()),
            }
        }
    }
}

/// Writes one frame: its length, `kind`, `id` and `payload`, then flushes. `out` should be
/// buffered (both ends use a `BufWriter`): the header and payload then leave in one write.
pub fn write_frame(out: &mut impl Write, kind: u8, id: u32, payload: &[u8]) -> Result<(), ProtocolError> {
    let length = payload.len() + FRAME_HEADER_BYTES;
    let length32 = u32::try_from(length).map_err(|_| ProtocolError::FrameLength(length))?;
    let mut header = [0u8; 4 + FRAME_HEADER_BYTES];
    header[..4].copy_from_slice(&length32.to_le_bytes());
    header[4] = kind;
    header[5..].copy_from_slice(&id.to_le_bytes());
    out.write_all(&header)?;
    out.write_all(payload)?;
    out.flush()?;
    Ok(())
}

/// Reads one frame into `payload` (reused, to keep the per-step path free of allocations) and
/// returns its kind and id.
pub fn read_frame(input: &mut impl Read, payload: &mut Vec<u8>) -> Result<(u8, u32), ProtocolError> {
    let mut length = [0u8; 4];
    input.read_exact(&mut length)?;
    let length = u32::from_le_bytes(length) as usize;
    if !(FRAME_HEADER_BYTES..=MAX_FRAME_BYTES).contains(&length) {
        return Err(ProtocolError::FrameLength(length));
    }
    let mut header = [0u8; FRAME_HEADER_BYTES];
    input.read_exact(&mut header)?;
    payload.resize(length - FRAME_HEADER_BYTES, 0);
    input.read_exact(payload)?;
    Ok((header[0], u32::from_le_bytes([header[1], header[2], header[3], header[4]])))
}

/// Checks that a reply (`kind`, `id`) answers request `request` of id `request_id`, passing an
/// adapter's error on as one.
pub fn expect_reply(
    request: u8,
    request_id: u32,
    kind: u8,
    id: u32,
    payload: &[u8],
) -> Result<(), ProtocolError> {
    if id != request_id {
        return Err(ProtocolError::UnexpectedId { expected: request_id, got: id });
    }
    if kind == ERROR {
        let message = serde_json::from_slice::<serde_json::Value>(payload)
            .ok()
            .and_then(|v| v.get("message").and_then(|m| m.as_str()).map(str::to_owned))
            .unwrap_or_else(|| String::from_utf8_lossy(payload).into_owned());
        return Err(ProtocolError::Adapter(message));
    }
    if kind != request | REPLY {
        return Err(ProtocolError::UnexpectedKind { expected: request | REPLY, got: kind });
    }
    Ok(())
}

/// A JSON payload.
pub fn to_json(value: &impl serde::Serialize) -> Vec<u8> {
    serde_json::to_vec(value).expect("protocol messages serialise")
}

/// A JSON reply's payload as `T`.
pub fn from_json<T: serde::de::DeserializeOwned>(payload: &[u8]) -> Result<T, ProtocolError> {
    serde_json::from_slice(payload).map_err(|e| ProtocolError::Json(e.to_string()))
}

/// A run of little-endian f64.
pub fn put_f64s(out: &mut Vec<u8>, values: impl IntoIterator<Item = f64>) {
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// `payload` as exactly `count` little-endian f64 (reply `kind`, for the error).
pub fn get_f64s(kind: u8, payload: &[u8], count: usize) -> Result<Vec<f64>, ProtocolError> {
    if payload.len() != 8 * count {
        return Err(ProtocolError::PayloadLength { kind, expected: 8 * count, got: payload.len() });
    }
    Ok(payload.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes"))).collect())
}

/// The [`SET_BLOCK_HEIGHT`] request's payload: block `index` (u32) and its collider's new
/// height [mm] (f64), top face kept where it is.
pub fn encode_block_height(out: &mut Vec<u8>, index: u32, height_mm: f64) {
    out.clear();
    out.extend_from_slice(&index.to_le_bytes());
    out.extend_from_slice(&height_mm.to_le_bytes());
}

/// A [`SET_BLOCK_HEIGHT`] request's block index and height.
pub fn decode_block_height(payload: &[u8]) -> Result<(u32, f64), ProtocolError> {
    let [i0, i1, i2, i3, h @ ..] = payload else {
        return Err(ProtocolError::PayloadLength {
            kind: SET_BLOCK_HEIGHT,
            expected: 12,
            got: payload.len(),
        });
    };
    let height: [u8; 8] = h.try_into().map_err(|_| ProtocolError::PayloadLength {
        kind: SET_BLOCK_HEIGHT,
        expected: 12,
        got: payload.len(),
    })?;
    Ok((u32::from_le_bytes([*i0, *i1, *i2, *i3]), f64::from_le_bytes(height)))
}

impl StepInput {
    /// The [`STEP`] request's payload.
    pub fn encode(&self, out: &mut Vec<u8>) {
        out.clear();
        put_f64s(out, [self.slider_x_mm, self.platen_force_n, self.platen_torque_n_mm]);
        for (lateral, normal) in self.lateral_n.iter().zip(&self.normal_n) {
            put_f64s(out, [*lateral, *normal]);
        }
    }

    /// A [`STEP`] request's payload for a rig of `blocks` blocks (what an adapter reads).
    pub fn decode(payload: &[u8], blocks: usize) -> Result<StepInput, ProtocolError> {
        let v = get_f64s(STEP, payload, STEP_HEADER_VALUES + STEP_BLOCK_VALUES * blocks)?;
        let block = |i: usize, j: usize| v[STEP_HEADER_VALUES + STEP_BLOCK_VALUES * i + j];
        Ok(StepInput {
            slider_x_mm: v[0],
            platen_force_n: v[1],
            platen_torque_n_mm: v[2],
            lateral_n: (0..blocks).map(|i| block(i, 0)).collect(),
            normal_n: (0..blocks).map(|i| block(i, 1)).collect(),
        })
    }
}

impl StepState {
    /// The [`STEP`] reply's payload (what an adapter writes).
    pub fn encode(&self, out: &mut Vec<u8>) {
        out.clear();
        put_f64s(
            out,
            [
                self.slider_x_mm,
                self.platen_y_mm,
                self.platen_vy_mm_per_s,
                self.platen_tilt_rad,
                self.platen_spin_rad_per_s,
            ],
        );
        for i in 0..self.load_n.len() {
            let ([x, y], [vx, vy]) = (self.top_mm[i], self.velocity_mm_per_s[i]);
            put_f64s(out, [x, y, vx, vy, self.load_n[i]]);
        }
    }

    /// A [`STEP`] reply's payload for a rig of `blocks` blocks.
    pub fn decode(payload: &[u8], blocks: usize) -> Result<StepState, ProtocolError> {
        let kind = STEP | REPLY;
        let v = get_f64s(kind, payload, STATE_HEADER_VALUES + STATE_BLOCK_VALUES * blocks)?;
        let block = |i: usize| &v[STATE_HEADER_VALUES + STATE_BLOCK_VALUES * i..][..STATE_BLOCK_VALUES];
        Ok(StepState {
            slider_x_mm: v[0],
            platen_y_mm: v[1],
            platen_vy_mm_per_s: v[2],
            platen_tilt_rad: v[3],
            platen_spin_rad_per_s: v[4],
            top_mm: (0..blocks).map(|i| [block(i)[0], block(i)[1]]).collect(),
            velocity_mm_per_s: (0..blocks).map(|i| [block(i)[2], block(i)[3]]).collect(),
            load_n: (0..blocks).map(|i| block(i)[4]).collect(),
        })
    }
}

/// The [`BUILD`] request: the rig in physical terms (docs/engine-protocol.md, "build"). janus
/// keeps the springs, the stroke and wear; the adapter builds bodies, joints and contacts.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RigDescription {
    /// In the scenario's order.
    pub blocks: Vec<BlockDescription>,
    pub block_mass_t: f64,
    pub platen_mass_t: f64,
    /// The platen's moment of inertia about the sliding axis [t mm^2] if it tilts, else `None`.
    pub platen_tilt_inertia_t_mm2: Option<f64>,
    /// One rig step [s]; the adapter may take several engine steps within it.
    pub timestep_s: f64,
    /// How stiff the contacts should be, as the natural frequency of a block on its contact
    /// [Hz] (rapier's and avian's `contact_frequency`): an adapter maps it to its engine's terms,
    /// or uses its own settings and says so in its findings.
    pub contact_frequency_hz: f64,
    /// Where the platen's origin is built [mm]; each block is built at rest with its contact face
    /// on the slider's top face (y = 0), so its top face at its `height_mm`, and the slider at
    /// x = 0.
    pub platen_y_mm: f64,
    /// The engine's own settings from the scenario's block for it (MuJoCo's adapters: the
    /// `mujoco:` block), as JSON; an absent or null value is the adapter's default.
    #[serde(default)]
    pub settings: serde_json::Value,
}

/// One block: where it sits across the sliding direction, how it meets the slider.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BlockDescription {
    /// Its offset from the load point across the sliding direction, along z [mm].
    pub offset_z_mm: f64,
    /// Coulomb friction against the slider.
    pub friction: f64,
    /// The collider's height [mm] and half its square contact face's side [mm].
    pub height_mm: f64,
    pub half_side_mm: f64,
    /// Held to the slider (never slips), paper Sect. 2.4.
    pub held: bool,
}
