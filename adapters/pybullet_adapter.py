#!/usr/bin/env python3
"""The Janus rig in Bullet through PyBullet, as an engine protocol adapter
(docs/engine-protocol.md): Bullet's multibodies, its sequential-impulse solver, its own
collision detection.

Units mm, tonne, s, N, as janus's (Bullet has none of its own), so every length default of
Bullet's that is not scale-free is named and set here. The slider is a heavy link on a prismatic
joint along x with a box below y = 0, its joint velocity set before every step to the one that
takes it to janus's target; each block is a fixed-base multibody of two links, a massless-ish
carriage on a prismatic joint along x and the block on a prismatic joint along y, its frame at its
top face and its box hanging below (a held block's carriage is driven with the slider, as the
slider is); the platen a link on a prismatic joint along y (and, if it tilts, a second link on a
hinge about x), with no shape. Only the blocks and the slider have shapes. janus's springs
arrive as joint forces, applied at every Bullet step of the rig step (Bullet clears them after
each); a chain's springs are among them, so a chain needs nothing here.

PyBullet cannot resize a box: a height change rebuilds that block's body, its joints' positions
and velocities carried over.

Run by janus (engine `pybullet`: adapters/registry/pybullet.ron); installed by
`bash scripts/install-pybullet.sh`.
"""
import ctypes
import importlib.metadata
import os
import struct

from janus_protocol import SUPPORTS_ALL, serve

# PyBullet's import prints its build time to stdout from C, which is janus's frame stream: import
# it with stdout pointed at stderr, and flush C's buffers before pointing it back.
_stdout = os.dup(1)
os.dup2(2, 1)
try:
    import pybullet
finally:
    ctypes.CDLL(None).fflush(None)
    os.dup2(_stdout, 1)
    os.close(_stdout)

# The slider's mass [t], far above the rig's (as in the MuJoCo adapter).
SLIDER_MASS_T = 1e6
# Half the slider box's side [mm]: recentring keeps the rig within a stroke of x = 0.
SLIDER_HALF_SIZE_MM = 1e4
# The carriage under a block (along x) or the tilting platen (along y), as a fraction of what it
# carries: Bullet needs a link per joint, so its mass adds to that one direction only (0.1 %).
CARRIAGE_MASS_FRACTION = 1e-3
# Bullet clamps every joint's speed at 100 units/s by default: 100 mm/s is the slider's own
# speed here, so the clamp is lifted far above anything the rig reaches.
MAX_JOINT_SPEED_MM_S = 1e9

# Bullet's settings: a scenario's `pybullet:` block (janus checks each key's range) overrides
# each by name; an unset key arrives as null. Why each default: docs/pybullet-settings.md. A
# contact stiffness [N/mm] and damping [N s/mm] make Bullet's contacts soft (both or neither).
DEFAULTS = {
    "substeps": 1,
    "solver_iterations": 10,
    "contact_erp": 0.08,
    "friction_erp": 0.2,
    "cone_friction": True,
    "contact_stiffness": None,
    "contact_damping": None,
}


class BulletRig:
    def __init__(self, rig):
        given = rig.get("settings") or {}
        unknown = set(given) - set(DEFAULTS)
        if unknown:
            raise ValueError(f"unknown PyBullet settings {sorted(unknown)}; known: {sorted(DEFAULTS)}")
        self.settings = {k: v if given.get(k) is None else given[k] for k, v in DEFAULTS.items()}
        self.client = pybullet.connect(pybullet.DIRECT)
        self.dt = rig["timestep_s"]
        self.substeps = self.settings["substeps"]
        pybullet.setGravity(0, 0, 0, physicsClientId=self.client)
        pybullet.setPhysicsEngineParameter(
            fixedTimeStep=self.dt / self.substeps,
            numSubSteps=0,
            numSolverIterations=self.settings["solver_iterations"],
            contactERP=self.settings["contact_erp"],
            frictionERP=self.settings["friction_erp"],
            enableConeFriction=int(self.settings["cone_friction"]),
            physicsClientId=self.client,
        )
        self.rig = rig
        self.n = len(rig["blocks"])
        s = SLIDER_HALF_SIZE_MM
        slider_box = self.box([s, s, s], [0.0, -s, 0.0])
        self.slider = self.jointed_body([0.0, 0.0, 0.0], [(SLIDER_MASS_T, slider_box, [1, 0, 0])])
        self.set_friction(self.slider, 0, 1.0)  # Bullet multiplies the pair's coefficients
        platen_mass, inertia = rig["platen_mass_t"], rig["platen_tilt_inertia_t_mm2"]
        self.tilts = inertia is not None
        platen_links = [(platen_mass, -1, [0, 1, 0])]
        if self.tilts:
            platen_links = [(CARRIAGE_MASS_FRACTION * platen_mass, -1, [0, 1, 0]), (platen_mass, -1, [1, 0, 0])]
        self.platen = self.jointed_body([0.0, rig["platen_y_mm"], 0.0], platen_links, hinge_last=self.tilts)
        if self.tilts:
            pybullet.changeDynamics(self.platen, 1, localInertiaDiagonal=[inertia, inertia, inertia], physicsClientId=self.client)
        self.held = [b["held"] for b in rig["blocks"]]
        self.platen_y0 = rig["platen_y_mm"]
        self.block_y0 = [b["height_mm"] for b in rig["blocks"]]
        self.blocks = [self.block(i, b["height_mm"]) for i, b in enumerate(rig["blocks"])]
        self.last_target = 0.0
        self.step_input = struct.Struct(f"<{3 + 2 * self.n}d")
        self.step_state = struct.Struct(f"<{5 + 5 * self.n}d")

    def box(self, half_extents, centre):
        return pybullet.createCollisionShape(
            pybullet.GEOM_BOX,
            halfExtents=half_extents,
            collisionFramePosition=centre,
            physicsClientId=self.client,
        )

    def jointed_body(self, position, links, hinge_last=False):
        """A fixed base at `position` with a chain of links, each (mass, shape, joint axis) on a
        prismatic joint (the last on a hinge if `hinge_last`); no damping, no sleeping, no speed
        clamp, no joint motors."""
        count = len(links)
        types = [pybullet.JOINT_PRISMATIC] * count
        if hinge_last:
            types[-1] = pybullet.JOINT_REVOLUTE
        body = pybullet.createMultiBody(
            baseMass=0,
            basePosition=position,
            linkMasses=[mass for mass, _, _ in links],
            linkCollisionShapeIndices=[shape for _, shape, _ in links],
            linkVisualShapeIndices=[-1] * count,
            linkPositions=[[0, 0, 0]] * count,
            linkOrientations=[[0, 0, 0, 1]] * count,
            linkInertialFramePositions=[[0, 0, 0]] * count,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * count,
            linkParentIndices=list(range(count)),
            linkJointTypes=types,
            linkJointAxis=[axis for _, _, axis in links],
            physicsClientId=self.client,
        )
        for link in range(-1, count):
            pybullet.changeDynamics(
                body,
                link,
                linearDamping=0,
                angularDamping=0,
                jointDamping=0,
                maxJointVelocity=MAX_JOINT_SPEED_MM_S,
                activationState=pybullet.ACTIVATION_STATE_DISABLE_SLEEPING,
                physicsClientId=self.client,
            )
        pybullet.setJointMotorControlArray(
            body, list(range(count)), pybullet.VELOCITY_CONTROL, forces=[0] * count, physicsClientId=self.client
        )
        return body

    def set_friction(self, body, link, mu):
        pybullet.changeDynamics(
            body,
            link,
            lateralFriction=mu,
            spinningFriction=0,
            rollingFriction=0,
            restitution=0,
            physicsClientId=self.client,
        )

    def block(self, i, height_mm):
        """Block i's body with a box of `height_mm` below its top face (its frame)."""
        b = self.rig["blocks"][i]
        mass = self.rig["block_mass_t"]
        h, hh = b["half_side_mm"], 0.5 * height_mm
        body = self.jointed_body(
            [0.0, self.block_y0[i], b["offset_z_mm"]],
            [(CARRIAGE_MASS_FRACTION * mass, -1, [1, 0, 0]), (mass, self.box([h, hh, h], [0, -hh, 0]), [0, 1, 0])],
        )
        self.set_friction(body, 1, b["friction"])
        if self.settings["contact_stiffness"] is not None:
            pybullet.changeDynamics(
                body,
                1,
                contactStiffness=self.settings["contact_stiffness"],
                contactDamping=self.settings["contact_damping"],
                physicsClientId=self.client,
            )
        return body

    def joints(self, body, count):
        return [s[:2] for s in pybullet.getJointStates(body, list(range(count)), physicsClientId=self.client)]

    def step(self, payload):
        values = self.step_input.unpack(payload)
        target, platen_force, platen_torque = values[0], values[1], values[2]
        (slider_x, _), = self.joints(self.slider, 1)
        slider_v = (target - slider_x) / self.dt
        pybullet.resetJointState(self.slider, 0, slider_x, slider_v, physicsClientId=self.client)
        for body, held in zip(self.blocks, self.held):
            if held:
                pybullet.resetJointState(body, 0, slider_x, slider_v, physicsClientId=self.client)
        self.last_target = target
        loads = [0.0] * self.n
        torque = pybullet.TORQUE_CONTROL
        for _ in range(self.substeps):
            for i, body in enumerate(self.blocks):
                lateral = 0.0 if self.held[i] else values[3 + 2 * i]
                forces = [lateral, -values[4 + 2 * i]]
                pybullet.setJointMotorControlArray(body, [0, 1], torque, forces=forces, physicsClientId=self.client)
            if self.tilts:
                platen = ([0, 1], [platen_force, platen_torque])
            else:
                platen = ([0], [platen_force])
            pybullet.setJointMotorControlArray(self.platen, platen[0], torque, forces=platen[1], physicsClientId=self.client)
            pybullet.stepSimulation(physicsClientId=self.client)
            for i, body in enumerate(self.blocks):
                contacts = pybullet.getContactPoints(self.slider, body, 0, 1, physicsClientId=self.client)
                loads[i] += sum(c[9] for c in contacts) / self.substeps
        (slider_x, _), = self.joints(self.slider, 1)
        platen = self.joints(self.platen, 2 if self.tilts else 1)
        (platen_y, platen_vy), (tilt, spin) = platen[0], platen[1] if self.tilts else (0.0, 0.0)
        out = [slider_x, self.platen_y0 + platen_y, platen_vy, tilt, spin]
        for i, body in enumerate(self.blocks):
            (x, vx), (y, vy) = self.joints(body, 2)
            out += [x, self.block_y0[i] + y, vx, vy, loads[i]]
        return self.step_state.pack(*out)

    def set_block_height(self, index, height_mm):
        """A new body with the new box, where the old one stood and moving as it moved."""
        old = self.blocks[index]
        state = self.joints(old, 2)
        pybullet.removeBody(old, physicsClientId=self.client)
        new = self.block(index, height_mm)
        for joint, (q, v) in enumerate(state):
            pybullet.resetJointState(new, joint, q, v, physicsClientId=self.client)
        self.blocks[index] = new

    def recentre(self):
        """The slider back by its last target, every block back to x = 0 (as the linked rigs)."""
        shift = self.last_target
        (slider_x, slider_v), = self.joints(self.slider, 1)
        pybullet.resetJointState(self.slider, 0, slider_x - shift, slider_v, physicsClientId=self.client)
        shifts = [shift]
        for body, held in zip(self.blocks, self.held):
            (x, vx), = self.joints(body, 1)
            if held:
                pybullet.resetJointState(body, 0, x - shift, vx, physicsClientId=self.client)
                shifts.append(shift)
            else:
                pybullet.resetJointState(body, 0, 0.0, vx, physicsClientId=self.client)
                shifts.append(x)
        self.last_target = 0.0
        return struct.pack(f"<{1 + self.n}d", *shifts)


if __name__ == "__main__":
    version = importlib.metadata.version("pybullet")
    hello = {
        "engine": "Bullet",
        "engine_version": f"{version} (PyBullet {version}, API {pybullet.getAPIVersion()})",
        "supports": SUPPORTS_ALL,
    }
    serve(hello, BulletRig)
