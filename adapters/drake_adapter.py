#!/usr/bin/env python3
"""The Janus rig in Drake through pydrake, as an engine protocol adapter
(docs/engine-protocol.md): a discrete `MultibodyPlant` with point contact, its contact problem
solved with the approximation named on the command line (`--approximation lagged|sap|similar|
tamsi`, Drake's `DiscreteContactApproximation`), each a janus engine of its own.

Units mm, tonne, s, N, as janus's (Drake's are SI; its contact laws are unit-consistent, so only
its defaults that are lengths or speeds need naming, and the rig sets every one it uses). The
slider is a heavy body on a prismatic joint along x with a box below y = 0, its joint speed set
before every step to the one that takes it to janus's target; each block is a massless carriage
on a prismatic joint along x carrying the block on a prismatic joint along y (a held block's
y joint hangs from the slider), the block's frame at its top face and its box below it; the
platen a body on a prismatic joint along y (and, if it tilts, a massless carriage with the
platen on a hinge about x), with no shape. Each joint's coordinate is the body's absolute
position, so nothing is offset. janus's springs arrive as generalised forces, held over the rig
step's Drake steps.

Wear: `SceneGraph.ChangeShape` on the context resizes a block's box in place, keeping its contact
properties; the block's mass properties do not follow it, and need not: janus's rig keeps each
block's mass whatever its height (`block_mass_t`), as the linked rigs do.

Run by janus (engines `drake-lagged`, `drake-sap`, `drake-similar`: adapters/registry/);
installed by `bash scripts/install-drake.sh`.
"""
import argparse
import importlib.metadata
import math
import struct

import numpy
from pydrake.geometry import (
    AddCompliantHydroelasticProperties,
    AddContactMaterial,
    AddRigidHydroelasticProperties,
    Box,
    CollisionFilterDeclaration,
    GeometrySet,
    HalfSpace,
    ProximityProperties,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction, MultibodyPlantConfig
from pydrake.multibody.tree import PrismaticJoint, RevoluteJoint, SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from janus_protocol import SUPPORTS_ALL, serve

APPROXIMATIONS = ["lagged", "sap", "similar", "tamsi"]

# The slider's mass [t], far above the rig's (as in the other adapters).
SLIDER_MASS_T = 1e6
# Half the slider box's side [mm]: recentring keeps the rig within a stroke of x = 0.
SLIDER_HALF_SIZE_MM = 1e4
# The slider's contact stiffness [N/mm] and friction, far above the blocks': Drake combines a
# pair's stiffnesses in series (k1 k2 / (k1 + k2)) and frictions as 2 mu1 mu2 / (mu1 + mu2), so
# with these the pair's are the block's stiffness and twice its geometry's friction, to 1e-12.
SLIDER_STIFFNESS_N_PER_MM = 1e18
SLIDER_FRICTION = 1e12

# Drake's settings: a scenario's `drake:` block (janus checks each key's range) overrides each by
# name; an unset key arrives as null. Why each default: docs/drake-settings.md.
DEFAULTS = {
    # Drake steps per rig step (the springs held over them).
    "substeps": 1,
    # Hunt and Crossley's dissipation [s/mm] (lagged, similar, tamsi): the contact force is
    # k x (1 + d v); null: critical damping at the build's `nominal_load_n`, d = 2 sqrt(k m) / L.
    "dissipation_s_per_mm": None,
    # The linear dissipation's relaxation time [s] (sap): null, critical, 2 / w.
    "relaxation_time_s": None,
    # SAP's near-rigid threshold (Drake's sap_near_rigid_threshold, the beta of Castro et al.).
    "near_rigid_threshold": 1.0,
    # The slip speed below which kLagged and kSimilar regularise friction [mm/s]: Drake's default
    # number, 1e-4 (m/s in SI). It changes nothing on this rig from 1e-8 to 1 (Drake 1).
    "stiction_tolerance_mm_per_s": 1e-4,
    # Hydroelastic contact instead of point contact: each block a compliant box of this modulus
    # [N/mm^2] on a rigid slider (Drake's default model, hydroelastic_with_fallback, falls back to
    # point contact for geometry without hydroelastic properties, as all of it is otherwise).
    "hydroelastic_modulus_n_per_mm2": None,
}
# The load at which the default dissipation is critical [N]: the pair's mean, Table 1's F_T / 2.
NOMINAL_LOAD_N = 500.0


def inertia(mass, radius_mm):
    """A body's spatial inertia about its origin: `mass` with a sphere's unit inertia of
    `radius_mm` (any positive one: the joints here only translate, bar the platen's hinge)."""
    g = 0.4 * radius_mm * radius_mm
    return SpatialInertia(mass, [0.0, 0.0, 0.0], UnitInertia(g, g, g))


def box_pose(height_mm, offset_z_mm):
    """A block's box's pose in the block's frame (on the joints' axes, at the top face): its centre
    half its height below the top face, at the block's place across the platen."""
    return RigidTransform([0.0, -0.5 * height_mm, offset_z_mm])


class DrakeRig:
    def __init__(self, rig, approximation):
        given = rig.get("settings") or {}
        unknown = set(given) - set(DEFAULTS)
        if unknown:
            raise ValueError(f"unknown Drake settings {sorted(unknown)}; known: {sorted(DEFAULTS)}")
        self.settings = {k: v if given.get(k) is None else given[k] for k, v in DEFAULTS.items()}
        self.dt = rig["timestep_s"]
        self.substeps = self.settings["substeps"]
        self.n = n = len(rig["blocks"])
        modulus = self.settings["hydroelastic_modulus_n_per_mm2"]
        config = MultibodyPlantConfig(
            time_step=self.dt / self.substeps,
            contact_model="point" if modulus is None else "hydroelastic_with_fallback",
            discrete_contact_approximation=approximation,
            sap_near_rigid_threshold=self.settings["near_rigid_threshold"],
            stiction_tolerance=self.settings["stiction_tolerance_mm_per_s"],
        )
        builder = DiagramBuilder()
        plant, self.scene_graph = AddMultibodyPlant(config, builder)
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
        plant.set_adjacent_bodies_collision_filters(False)  # a held block hangs from the slider
        world = plant.world_frame()

        def prismatic(name, parent, child, axis):
            return plant.AddJoint(PrismaticJoint(name, parent.body_frame() if parent else world, child.body_frame(), axis))

        s = SLIDER_HALF_SIZE_MM
        slider = plant.AddRigidBody("slider", inertia(SLIDER_MASS_T, s))
        self.slider_x = prismatic("slider_x", None, slider, [1.0, 0.0, 0.0])
        props = ProximityProperties()
        AddContactMaterial(0.0, SLIDER_STIFFNESS_N_PER_MM, CoulombFriction(SLIDER_FRICTION, SLIDER_FRICTION), props)
        props.AddProperty("material", "relaxation_time", 0.0)
        if modulus is not None:
            AddRigidHydroelasticProperties(props)
        # The slider's top face as a half space (its normal, the frame's z, along y).
        face = RigidTransform(RotationMatrix.MakeXRotation(-math.pi / 2), [0.0, 0.0, 0.0])
        plant.RegisterCollisionGeometry(slider, face, HalfSpace(), "slider", props)

        mass = rig["block_mass_t"]
        omega = 2.0 * math.pi * rig["contact_frequency_hz"]
        stiffness = mass * omega * omega
        dissipation = self.settings["dissipation_s_per_mm"]
        if dissipation is None:
            dissipation = 2.0 * math.sqrt(stiffness * mass) / NOMINAL_LOAD_N
        relaxation = self.settings["relaxation_time_s"]
        if relaxation is None:
            relaxation = 2.0 / omega
        self.blocks, self.block_x, self.block_y, self.geometries = [], [], [], []
        self.half_sides = [b["half_side_mm"] for b in rig["blocks"]]
        self.offsets_z = [b["offset_z_mm"] for b in rig["blocks"]]
        for i, b in enumerate(rig["blocks"]):
            h, height = b["half_side_mm"], b["height_mm"]
            block = plant.AddRigidBody(f"block{i}", inertia(mass, h))
            if b["held"]:
                self.block_x.append(None)
                parent = slider
            else:
                parent = plant.AddRigidBody(f"carriage{i}", SpatialInertia.Zero())
                self.block_x.append(prismatic(f"block{i}_x", None, parent, [1.0, 0.0, 0.0]))
            self.block_y.append(prismatic(f"block{i}_y", parent, block, [0.0, 1.0, 0.0]))
            props = ProximityProperties()
            AddContactMaterial(dissipation, stiffness, CoulombFriction(b["friction"] / 2, b["friction"] / 2), props)
            props.AddProperty("material", "relaxation_time", relaxation)
            if modulus is not None:
                AddCompliantHydroelasticProperties(h, modulus, props)
            self.geometries.append(
                plant.RegisterCollisionGeometry(
                    block, box_pose(height, b["offset_z_mm"]), Box(2 * h, height, 2 * h), f"block{i}", props
                )
            )
            self.blocks.append(block)
        self.block_index = {block.index(): i for i, block in enumerate(self.blocks)}
        self.geometry_block = {g: i for i, g in enumerate(self.geometries)}

        tilt_inertia = rig["platen_tilt_inertia_t_mm2"]
        platen_mass = rig["platen_mass_t"]
        self.platen_tilt = None
        if tilt_inertia is None:
            platen = plant.AddRigidBody("platen", inertia(platen_mass, 1.0))
            self.platen_y = prismatic("platen_y", None, platen, [0.0, 1.0, 0.0])
        else:
            carriage = plant.AddRigidBody("platen_carriage", SpatialInertia.Zero())
            self.platen_y = prismatic("platen_y", None, carriage, [0.0, 1.0, 0.0])
            radius = math.sqrt(tilt_inertia / (0.4 * platen_mass))  # its inertia about x as asked
            platen = plant.AddRigidBody("platen", inertia(platen_mass, radius))
            self.platen_tilt = plant.AddJoint(
                RevoluteJoint("platen_tilt", carriage.body_frame(), platen.body_frame(), [1.0, 0.0, 0.0], 0.0)
            )
        plant.Finalize()
        # Only a block and the slider touch (Drake collides every pair of bodies not joined).
        blocks = GeometrySet(self.geometries)
        self.scene_graph.collision_filter_manager().Apply(CollisionFilterDeclaration().ExcludeWithin(blocks))
        self.plant = plant
        self.source_id = plant.get_source_id()
        self.diagram = builder.Build()
        self.simulator = Simulator(self.diagram)
        self.root = self.simulator.get_mutable_context()
        self.context = plant.GetMyMutableContextFromRoot(self.root)
        self.geometry_context = self.scene_graph.GetMyMutableContextFromRoot(self.root)
        self.platen_y.set_translation(self.context, rig["platen_y_mm"])
        for joint, b in zip(self.block_y, rig["blocks"]):
            joint.set_translation(self.context, b["height_mm"])
        self.forces = numpy.zeros(plant.num_velocities())
        self.force_port = plant.get_applied_generalized_force_input_port()
        self.contacts_port = plant.get_contact_results_output_port()
        self.simulator.Initialize()
        self.time = 0.0
        self.last_target = 0.0
        self.step_input = struct.Struct(f"<{3 + 2 * n}d")
        self.step_state = struct.Struct(f"<{5 + 5 * n}d")

    def step(self, payload):
        values = self.step_input.unpack(payload)
        target, platen_force, platen_torque = values[0], values[1], values[2]
        ctx, forces = self.context, self.forces
        self.slider_x.set_translation_rate(ctx, (target - self.slider_x.get_translation(ctx)) / self.dt)
        self.last_target = target
        for i in range(self.n):
            if self.block_x[i] is not None:
                forces[self.block_x[i].velocity_start()] = values[3 + 2 * i]
            forces[self.block_y[i].velocity_start()] = -values[4 + 2 * i]
        forces[self.platen_y.velocity_start()] = platen_force
        if self.platen_tilt is not None:
            forces[self.platen_tilt.velocity_start()] = platen_torque
        self.force_port.FixValue(ctx, forces)
        loads = [0.0] * self.n
        for k in range(1, self.substeps + 1):
            self.simulator.AdvanceTo(self.time + k * self.dt / self.substeps)
            results = self.contacts_port.Eval(ctx)
            for c in range(results.num_point_pair_contacts()):
                info = results.point_pair_contact_info(c)
                # The force on body B, so on A its opposite: the block's load is its +y part.
                if (block := self.block_index.get(info.bodyB_index())) is not None:
                    loads[block] += info.contact_force()[1] / self.substeps
                elif (block := self.block_index.get(info.bodyA_index())) is not None:
                    loads[block] -= info.contact_force()[1] / self.substeps
            for c in range(results.num_hydroelastic_contacts()):
                info = results.hydroelastic_contact_info(c)
                surface = info.contact_surface()
                # The force on the body of geometry M (F_Ac_W acts on A, M's body), else on N's.
                if (block := self.geometry_block.get(surface.id_M())) is not None:
                    loads[block] += info.F_Ac_W().translational()[1] / self.substeps
                elif (block := self.geometry_block.get(surface.id_N())) is not None:
                    loads[block] -= info.F_Ac_W().translational()[1] / self.substeps
        self.time += self.dt
        out = [
            self.slider_x.get_translation(ctx),
            self.platen_y.get_translation(ctx),
            self.platen_y.get_translation_rate(ctx),
            0.0 if self.platen_tilt is None else self.platen_tilt.get_angle(ctx),
            0.0 if self.platen_tilt is None else self.platen_tilt.get_angular_rate(ctx),
        ]
        for i in range(self.n):
            x = self.slider_x if self.block_x[i] is None else self.block_x[i]
            y = self.block_y[i]
            out += [x.get_translation(ctx), y.get_translation(ctx), x.get_translation_rate(ctx), y.get_translation_rate(ctx), loads[i]]
        return self.step_state.pack(*out)

    def set_block_height(self, index, height_mm):
        """The block's box resized in place (`SceneGraph.ChangeShape`), its top face kept."""
        side = 2.0 * self.half_sides[index]
        box = Box(side, height_mm, side)
        self.scene_graph.ChangeShape(self.geometry_context, self.source_id, self.geometries[index], box, box_pose(height_mm, self.offsets_z[index]))

    def recentre(self):
        """The slider back by its last target, every block back to x = 0 (as the linked rigs)."""
        ctx, shift = self.context, self.last_target
        self.slider_x.set_translation(ctx, self.slider_x.get_translation(ctx) - shift)
        shifts = [shift]
        for joint in self.block_x:
            if joint is None:
                shifts.append(shift)
            else:
                shifts.append(joint.get_translation(ctx))
                joint.set_translation(ctx, 0.0)
        self.last_target = 0.0
        return struct.pack(f"<{1 + self.n}d", *shifts)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--approximation", choices=APPROXIMATIONS, required=True)
    approximation = parser.parse_args().approximation
    version = importlib.metadata.version("drake")
    hello = {
        "engine": "Drake",
        "engine_version": f"{version} (pydrake, point contact, discrete contact approximation {approximation})",
        "supports": SUPPORTS_ALL,
    }
    serve(hello, lambda rig: DrakeRig(rig, approximation))
