#!/usr/bin/env python3
"""The engine protocol's do-nothing adapter in Python (docs/engine-protocol.md).

It answers every request correctly and simulates nothing, so that `cargo bench --bench protocol`
measures what the protocol costs a Python adapter: framing, struct packing and the pipes. Its
framing (Requests, write_frame) is the part every Python adapter needs; an engine's adapter
replaces `NullEngine` with bodies, joints and contacts. Standard library only.
"""
import json
import os
import select
import struct
import sys
import time

PROTOCOL_VERSION = 1
HELLO, BUILD, STEP, SET_BLOCK_HEIGHT, RECENTRE, SHUTDOWN = 0x01, 0x02, 0x03, 0x04, 0x05, 0x0F
REPLY, ERROR = 0x80, 0xFF
MAX_FRAME_BYTES = 1 << 20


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


class NullEngine:
    """No bodies: the slider stands where it is told, blocks and platen at rest, no load."""

    def __init__(self, rig):
        self.blocks = len(rig["blocks"])
        self.step_input = struct.Struct(f"<{3 + 2 * self.blocks}d")
        self.step_state = struct.Struct(f"<{5 + 5 * self.blocks}d")
        self.rest = [0.0] * (5 * self.blocks)

    def step(self, payload):
        slider_x_mm = self.step_input.unpack(payload)[0]
        return self.step_state.pack(slider_x_mm, 0.0, 0.0, 0.0, 0.0, *self.rest)

    def recentre(self):
        return struct.pack(f"<{1 + self.blocks}d", *([0.0] * (1 + self.blocks)))


def main():
    requests, stdout = Requests(sys.stdin.fileno()), sys.stdout.buffer
    engine = None
    while True:
        frame = requests.read_frame()
        if frame is None:
            return
        kind, request_id, payload = frame
        if kind == STEP:
            write_frame(stdout, STEP | REPLY, request_id, engine.step(payload))
        elif kind == HELLO:
            hello = {
                "protocol": PROTOCOL_VERSION,
                "engine": "null-python",
                "engine_version": f"null-python (Python {sys.version.split()[0]})",
                "supports": ["tilting_platen", "held_block", "chain"],
            }
            write_frame(stdout, HELLO | REPLY, request_id, json.dumps(hello).encode())
        elif kind == BUILD:
            engine = NullEngine(json.loads(payload))
            write_frame(stdout, BUILD | REPLY, request_id, b"{}")
        elif kind == SET_BLOCK_HEIGHT:
            write_frame(stdout, SET_BLOCK_HEIGHT | REPLY, request_id)
        elif kind == RECENTRE:
            write_frame(stdout, RECENTRE | REPLY, request_id, engine.recentre())
        elif kind == SHUTDOWN:
            write_frame(stdout, SHUTDOWN | REPLY, request_id)
            return
        else:
            message = {"message": f"unknown request kind {kind:#04x}"}
            write_frame(stdout, ERROR, request_id, json.dumps(message).encode())


if __name__ == "__main__":
    main()
