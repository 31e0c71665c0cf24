#!/usr/bin/env python3
"""The engine protocol's do-nothing adapter in Python (docs/engine-protocol.md).

It answers every request correctly and simulates nothing, so that `cargo bench --bench protocol`
measures what the protocol costs a Python adapter: framing (`janus_protocol`), struct packing and
the pipes. Standard library only.
"""
import struct
import sys

from janus_protocol import SUPPORTS_ALL, serve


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

    def set_block_height(self, index, height_mm):
        pass

    def recentre(self):
        return struct.pack(f"<{1 + self.blocks}d", *([0.0] * (1 + self.blocks)))


if __name__ == "__main__":
    hello = {
        "engine": "null-python",
        "engine_version": f"null-python (Python {sys.version.split()[0]})",
        "supports": SUPPORTS_ALL,
    }
    serve(hello, NullEngine)
