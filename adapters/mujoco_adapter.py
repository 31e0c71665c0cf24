#!/usr/bin/env python3
"""The Janus rig in MuJoCo through its Python bindings, as an engine protocol adapter
(docs/engine-protocol.md). The same rig as janus's linked one (src/mujoco_model/engine.rs), so
that at MuJoCo 3.17.0 both give the same numbers; at another release, what the release changed.

Units mm, tonne, s, N (MuJoCo has none of its own; these make its forces newtons). The slider is
a heavy body on a slide joint along x with a box on top (y = 0 is its top face), its velocity
set before every step to the one that takes it to janus's target; each block is a body on slide
joints along x and y (a held block on y alone, a child of the slider), its origin at its top
face and its box hanging below; the platen a body on a slide joint along y (and a hinge about x
if it tilts). Each block meets the slider through an explicit contact pair; nothing else
collides. janus's springs arrive as generalised forces, held over the rig step's MuJoCo steps.

Run by janus (engines `mujoco-py-3.17`, `mujoco-py-4.2`: adapters/registry/); installed by
`bash scripts/install-mujoco-python.sh VERSION`.
"""
import platform
import struct

import mujoco
import numpy

from janus_protocol import SUPPORTS_ALL, serve

# The slider's mass [t], far above the rig's: the blocks' friction moves it by ~1e-7 mm a step.
SLIDER_MASS_T = 1e6
# Half the slider box's side [mm]: recentring keeps the rig within a stroke of x = 0.
SLIDER_HALF_SIZE_MM = 1e4

# MuJoCo's settings when the scenario's `mujoco:` block leaves them out: janus's linked rig's
# defaults (src/mujoco_model/settings.rs, measured in docs/mujoco-settings.md).
DEFAULTS = {
    "substeps": 2,
    "cone": "Elliptic",
    "impratio": 1.0,
    "noslip_iterations": 10,
    "contact_time_constant": 5e-4,
    "contact_damping_ratio": 1.0,
    "contact_impedance_at_touch": 0.7,
    "contact_impedance_deep": 0.95,
    "contact_impedance_width": 0.05,
}

WARNINGS = [
    "an inertia too small (mjWARN_INERTIA)",
    "too many contacts (mjWARN_CONTACTFULL)",
    "too many constraints (mjWARN_CNSTRFULL)",
    "a bad position and reset the simulation (mjWARN_BADQPOS)",
    "a bad velocity and reset the simulation (mjWARN_BADQVEL)",
    "a bad acceleration and reset the simulation (mjWARN_BADQACC)",
    "a bad control (mjWARN_BADCTRL)",
]


def mjcf(rig, settings):
    """The rig as MJCF: bodies at x = 0, each block's top face at its height, the platen at
    `platen_y_mm`. Masses and inertias are given, never derived from geoms."""
    blocks = rig["blocks"]
    block_mass = rig["block_mass_t"]

    def block(i, x_joint):
        b = blocks[i]
        h, hh = b["half_side_mm"], 0.5 * b["height_mm"]
        inertia = block_mass * (2 * h) ** 2 / 6.0  # any positive inertia: the blocks do not rotate
        x = f'<joint name="block{i}_x" type="slide" axis="1 0 0"/>' if x_joint else ""
        return (
            f'<body name="block{i}" pos="0 {b["height_mm"]!r} {b["offset_z_mm"]!r}">{x}'
            f'<joint name="block{i}_y" type="slide" axis="0 1 0"/>\n'
            f'<inertial pos="0 0 0" mass="{block_mass!r}" diaginertia="{inertia!r} {inertia!r} {inertia!r}"/>\n'
            f'<geom name="block{i}" type="box" size="{h!r} {hh!r} {h!r}" pos="0 {-hh!r} 0" contype="0" conaffinity="0"/></body>\n'
        )

    dt = rig["timestep_s"] / settings["substeps"]
    s = SLIDER_HALF_SIZE_MM
    xml = [
        '<mujoco model="janus">\n',
        f'<option timestep="{dt!r}" gravity="0 0 0" cone="{settings["cone"].lower()}" '
        f'impratio="{settings["impratio"]!r}" noslip_iterations="{settings["noslip_iterations"]}"/>\n',
        "<worldbody>\n",
        '<body name="slider"><joint name="slider_x" type="slide" axis="1 0 0"/>\n',
        f'<inertial pos="0 0 0" mass="{SLIDER_MASS_T!r}" diaginertia="1 1 1"/>\n',
        f'<geom name="slider" type="box" size="{s!r} {s!r} {s!r}" pos="0 {-s!r} 0" contype="0" conaffinity="0"/>\n',
    ]
    xml += [block(i, False) for i, b in enumerate(blocks) if b["held"]]
    xml.append("</body>\n")
    xml += [block(i, True) for i, b in enumerate(blocks) if not b["held"]]
    inertia = rig["platen_tilt_inertia_t_mm2"]
    tilt = '<joint name="platen_tilt" type="hinge" axis="1 0 0"/>' if inertia is not None else ""
    inertia = 1.0 if inertia is None else inertia
    xml += [
        f'<body name="platen" pos="0 {rig["platen_y_mm"]!r} 0"><joint name="platen_y" type="slide" axis="0 1 0"/>{tilt}\n',
        f'<inertial pos="0 0 0" mass="{rig["platen_mass_t"]!r}" diaginertia="{inertia!r} {inertia!r} {inertia!r}"/></body>\n',
        "</worldbody>\n<contact>\n",
    ]
    solref = f'{settings["contact_time_constant"]!r} {settings["contact_damping_ratio"]!r}'
    solimp = (
        f'{settings["contact_impedance_at_touch"]!r} {settings["contact_impedance_deep"]!r} '
        f'{settings["contact_impedance_width"]!r} 0.5 2'
    )
    for i, b in enumerate(blocks):
        mu = b["friction"]
        xml.append(
            f'<pair geom1="block{i}" geom2="slider" condim="3" friction="{mu!r} {mu!r} 0 0 0" '
            f'solref="{solref}" solimp="{solimp}"/>\n'
        )
    xml.append("</contact>\n</mujoco>\n")
    return "".join(xml)


class MujocoRig:
    def __init__(self, rig):
        given = rig.get("settings") or {}
        self.settings = {k: (given.get(k) if given.get(k) is not None else v) for k, v in DEFAULTS.items()}
        self.model = mujoco.MjModel.from_xml_string(mjcf(rig, self.settings))
        self.data = mujoco.MjData(self.model)
        self.dt = rig["timestep_s"]
        self.substeps = self.settings["substeps"]
        n = len(rig["blocks"])
        self.n = n

        def joint(name):
            return self.model.jnt_qposadr[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)]

        def geom(name):
            return mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, name)

        self.slider_x, self.slider_geom = joint("slider_x"), geom("slider")
        self.block_x = [None if rig["blocks"][i]["held"] else joint(f"block{i}_x") for i in range(n)]
        self.block_y = [joint(f"block{i}_y") for i in range(n)]
        self.block_geoms = [geom(f"block{i}") for i in range(n)]
        # Each geom's block, -1 for the others; indexed with -1 (no geom) too, so one longer.
        self.block_of_geom = numpy.full(self.model.ngeom + 1, -1)
        self.block_of_geom[self.block_geoms] = numpy.arange(n)
        self.block_y0 = [b["height_mm"] for b in rig["blocks"]]
        self.platen_y, self.platen_y0 = joint("platen_y"), rig["platen_y_mm"]
        self.platen_tilt = joint("platen_tilt") if rig["platen_tilt_inertia_t_mm2"] is not None else None
        self.warnings_seen = numpy.zeros(len(WARNINGS), dtype=int)
        self.last_target = 0.0
        self.step_input = struct.Struct(f"<{3 + 2 * n}d")
        self.step_state = struct.Struct(f"<{5 + 5 * n}d")
        self.force = numpy.zeros(6)
        mujoco.mj_forward(self.model, self.data)

    def step(self, payload):
        values = self.step_input.unpack(payload)
        target, platen_force, platen_torque = values[0], values[1], values[2]
        qpos, qvel, qfrc = self.data.qpos, self.data.qvel, self.data.qfrc_applied
        qvel[self.slider_x] = (target - qpos[self.slider_x]) / self.dt
        self.last_target = target
        for i in range(self.n):
            if self.block_x[i] is not None:
                qfrc[self.block_x[i]] = values[3 + 2 * i]
            qfrc[self.block_y[i]] = -values[4 + 2 * i]
        qfrc[self.platen_y] = platen_force
        if self.platen_tilt is not None:
            qfrc[self.platen_tilt] = platen_torque
        loads = [0.0] * self.n
        for _ in range(self.substeps):
            mujoco.mj_step(self.model, self.data)
            # The contacts' geoms as one array (an object per contact costs 1 us, 16 a step);
            # each block's load summed in contact order, as the linked rig sums it.
            geoms = self.data.contact.geom
            on_slider = numpy.where(geoms[:, 0] == self.slider_geom, geoms[:, 1], geoms[:, 0])
            on_slider[(geoms[:, 0] != self.slider_geom) & (geoms[:, 1] != self.slider_geom)] = -1
            for k, block in enumerate(self.block_of_geom[on_slider].tolist()):
                if block >= 0:
                    mujoco.mj_contactForce(self.model, self.data, k, self.force)
                    loads[block] += self.force[0] / self.substeps
        # As one array: a Python object per warning kind cost 60 us a step, more than the physics.
        counts = self.data.warning.number[: len(WARNINGS)]
        if (counts > self.warnings_seen).any():
            kind = int(numpy.argmax(counts > self.warnings_seen))
            self.warnings_seen = counts.copy()
            raise RuntimeError(f"MuJoCo warned of {WARNINGS[kind]}")
        out = [
            qpos[self.slider_x],
            self.platen_y0 + qpos[self.platen_y],
            qvel[self.platen_y],
            0.0 if self.platen_tilt is None else qpos[self.platen_tilt],
            0.0 if self.platen_tilt is None else qvel[self.platen_tilt],
        ]
        for i in range(self.n):
            x = self.slider_x if self.block_x[i] is None else self.block_x[i]
            y = self.block_y[i]
            out += [qpos[x], self.block_y0[i] + qpos[y], qvel[x], qvel[y], loads[i]]
        return self.step_state.pack(*out)

    def set_block_height(self, index, height_mm):
        """A shorter or taller box, its centre half its height below the top face, with the
        bounding sphere and box MuJoCo culls contacts by (computed at compile time) set too."""
        g = self.block_geoms[index]
        half_side, half_height = self.model.geom_size[g][0], 0.5 * height_mm
        self.model.geom_size[g] = [half_side, half_height, half_side]
        self.model.geom_pos[g] = [0.0, -half_height, 0.0]
        self.model.geom_aabb[g] = [0.0, 0.0, 0.0, half_side, half_height, half_side]
        self.model.geom_rbound[g] = (2.0 * half_side * half_side + half_height * half_height) ** 0.5

    def recentre(self):
        """The slider back by its last target, every block back to x = 0 (as the linked rig)."""
        shift = self.last_target
        qpos = self.data.qpos
        qpos[self.slider_x] -= shift
        shifts = [shift]
        for x in self.block_x:
            if x is None:
                shifts.append(shift)
            else:
                shifts.append(qpos[x])
                qpos[x] = 0.0
        self.last_target = 0.0
        mujoco.mj_forward(self.model, self.data)
        return struct.pack(f"<{1 + self.n}d", *shifts)


if __name__ == "__main__":
    hello = {
        "engine": "MuJoCo",
        "engine_version": f"{mujoco.mj_versionString()} (Python bindings {mujoco.__version__}, "
        f"Python {platform.python_version()})",
        "supports": SUPPORTS_ALL,
    }
    serve(hello, MujocoRig)
