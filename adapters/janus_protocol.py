"""The engine protocol's framing for Python adapters (docs/engine-protocol.md), standard library
only: read janus's requests, answer each with one reply. An adapter is an engine class and one
call, `serve(hello, Engine)`:

    class Engine:
        def __init__(self, rig): ...            # build: rig is the build request's JSON
        def step(self, payload): ...            # bytes in, bytes out (little-endian f64 runs)
        def set_block_height(self, index, height_mm): ...
        def recentre(self): ...                 # bytes: how far the slider and each block moved

Anything an engine raises is answered with an error frame that quotes it (and its traceback
goes to stderr, which janus shows), so that janus ends the run with the reason instead of
waiting for a reply that never comes.
"""
import json
import os
import select
import struct
import sys
import time
import traceback

PROTOCOL_VERSION = 1
HELLO, BUILD, STEP, SET_BLOCK_HEIGHT, RECENTRE, SHUTDOWN = 0x01, 0x02, 0x03, 0x04, 0x05, 0x0F
REPLY, ERROR = 0x80, 0xFF
MAX_FRAME_BYTES = 1 << 20
SUPPORTS_ALL = ["tilting_platen", "held_block", "chain"]

SPIN_S = 1e-3


class Requests:
    """janus's requests from a non-blocking stdin, spun on for SPIN_S before sleeping in
    select(2): on a small virtual machine a process woken from a blocking read costs tens of
    microseconds, more than the protocol's whole budget (docs/engine-protocol.md, "cost")."""

    def __init__(self, fd):
        self.fd, self.buffer = fd, bytearray()
        os.set_blocking(fd, False)

    def _fill(self, needed):
        spin_until = time.perf_counter() + SPIN_S
        while len(self.buffer) < needed:
            try:
                chunk = os.read(self.fd, 1 << 16)
            except BlockingIOError:
                if time.perf_counter() > spin_until:
                    select.select([self.fd], [], [])
                else:
                    os.sched_yield()  # a core-starved janus must get to run (engine-protocol.md, "Cost")
                continue
            if not chunk:
                return False
            self.buffer += chunk
        return True

    def read_frame(self):
        """One request: (kind, id, payload), or None when janus has closed the pipe."""
        if not self._fill(4):
            return None
        (length,) = struct.unpack_from("<I", self.buffer)
        if not 5 <= length <= MAX_FRAME_BYTES:
            raise ValueError(f"frame of {length} bytes")
        if not self._fill(4 + length):
            return None
        kind, request_id = struct.unpack_from("<BI", self.buffer, 4)
        payload = bytes(self.buffer[9 : 4 + length])
        del self.buffer[: 4 + length]
        return kind, request_id, payload


def write_frame(stream, kind, request_id, payload=b""):
    """One reply: its kind and the id of the request it answers."""
    stream.write(struct.pack("<IBI", len(payload) + 5, kind, request_id) + payload)
    stream.flush()


def serve(hello, engine_class):
    """Answers janus's requests until it sends shutdown or closes stdin. `hello` is the
    handshake's reply without the protocol version: engine, engine_version, supports."""
    requests, stdout = Requests(sys.stdin.fileno()), sys.stdout.buffer
    engine = None
    while True:
        frame = requests.read_frame()
        if frame is None:
            return
        kind, request_id, payload = frame
        try:
            if kind == STEP:
                reply = engine.step(payload)
            elif kind == HELLO:
                reply = json.dumps({"protocol": PROTOCOL_VERSION, **hello}).encode()
            elif kind == BUILD:
                engine = engine_class(json.loads(payload))
                reply = b"{}"
            elif kind == SET_BLOCK_HEIGHT:
                engine.set_block_height(*struct.unpack("<Id", payload))
                reply = b""
            elif kind == RECENTRE:
                reply = engine.recentre()
            elif kind == SHUTDOWN:
                write_frame(stdout, SHUTDOWN | REPLY, request_id)
                return
            else:
                raise ValueError(f"unknown request kind {kind:#04x}")
        except Exception as e:  # noqa: BLE001 - every failure is answered, none kills the adapter
            traceback.print_exc(file=sys.stderr)
            sys.stderr.flush()
            message = {"message": f"{type(e).__name__}: {e}"}
            write_frame(stdout, ERROR, request_id, json.dumps(message).encode())
            continue
        write_frame(stdout, kind | REPLY, request_id, reply)
