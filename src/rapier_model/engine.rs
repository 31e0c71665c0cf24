//! The Janus rig built in rapier3d, one source for both precisions: `engine_f64.rs` and
//! `engine_f32.rs` each compile this file against their crate (`rapier`) and float type (`Real`).
//! Janus's own arithmetic (spring forces, targets, measurements) stays in f64; only the engine's
//! state is in `Real`. Units mm, tonne, s, N (so stiffness is N/mm):
//!
//! - a kinematic slider (a half-space, so it never runs out) driven along +x by position, one
//!   stroke of L per cycle on a smooth profile that starts and ends at rest;
//! - N blocks (two for the paper's pair) at their positions across the sliding direction (z),
//!   cuboids with the scenario's footprint (side sqrt(A)), rotations locked and all three
//!   translations free (locking z as well meets a rapier defect: docs/engine-findings.md);
//!   each block's body origin is its top face, where the normal spring acts, and its collider
//!   hangs below it, so wear (a shorter collider) lowers the contact face;
//! - a load platen free to translate vertically only, pushed down by FT at the load point; on a
//!   tilting platen also free to rotate about the sliding axis through it (a real degree of
//!   freedom of the body), against a torsional spring applied as a torque (none on a free hinge),
//!   each normal spring then acting at its block's point of the tilted platen;
//! - a constrained block (Sect. 2.4) held to the slider along x by a joint, so it is carried, not
//!   special-cased: its slip is measured like the other block's;
//! - normal springs (platen to block top), lateral springs (block to a ground anchor) and, in a
//!   lateral chain, springs between neighbouring blocks, applied as explicit spring-damper forces
//!   every step, critically damped.
//!
//! Nothing here computes a load or a slip from the paper's formulas: loads come from the contact
//! solver's impulses, slips from body positions.

use super::rapier::prelude::*;
use super::Real;
use crate::analytic::array::{BlockArray, Platen};
use crate::rapier_model::settings::RapierExtras;
use crate::rig::contract::{
    nominal_block_height_mm, spring_free_length_mm, BlockMotion, EngineRig, RigFailure, RigRecord,
};
use crate::rig::faults::EngineFaults;
use crate::rig::settings::RigSettings;
use crate::rig::springs::{self, Attachment, BlockState};
use crate::scenario::Scenario;

/// A janus number (f64) as the engine's float.
#[allow(clippy::unnecessary_cast)] // a no-op in the f64 build
fn real(x: f64) -> Real {
    x as Real
}

/// An engine float as a janus number.
#[allow(clippy::useless_conversion)] // a no-op in the f64 build
fn wide(x: Real) -> f64 {
    f64::from(x)
}

fn vector(x: f64, y: f64, z: f64) -> Vector {
    Vector::new(real(x), real(y), real(z))
}

/// The rig in a rapier world, with the handles janus steers it by.
pub struct RapierRig {
    world: PhysicsWorld,
    record: RigRecord,
    slider: RigidBodyHandle,
    slider_collider: ColliderHandle,
    platen: RigidBodyHandle,
    blocks: Vec<RigidBodyHandle>,
    block_colliders: Vec<ColliderHandle>,
}

impl EngineRig for RapierRig {
    type Extras = RapierExtras;
    const RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 =
        crate::rapier_model::RAPIER_RELATIVE_HEIGHT_DIFFERENCE_ERROR;

    fn extras_for(_defaults: &RapierExtras, scenario: &Scenario) -> RapierExtras {
        RapierExtras::from_overrides(&scenario.rapier)
    }

    fn engine_version(_: &RapierExtras) -> String {
        super::ENGINE_VERSION.into()
    }

    fn new(
        array: &BlockArray,
        settings: &RigSettings,
        extras: &RapierExtras,
    ) -> Result<RapierRig, RigFailure> {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        apply_settings(settings, extras, &mut world.integration_parameters);

        let slider = world.insert_body(RigidBodyBuilder::kinematic_position_based().build());
        let slider_collider = world.insert_collider(
            ColliderBuilder::halfspace(nalgebra::Unit::new_unchecked(Vector::Y))
                .friction(1.0)
                .friction_combine_rule(friction_rule(&settings.faults))
                .build(),
            Some(slider),
        );

        let height = nominal_block_height_mm(array);
        let (mut blocks, mut block_colliders) = (Vec::new(), Vec::new());
        for (i, (block, &z)) in array.blocks.iter().zip(&array.positions_mm).enumerate() {
            let body = RigidBodyBuilder::dynamic()
                .translation(vector(0.0, height, z))
                .lock_rotations()
                .additional_mass(real(settings.block_mass_t))
                .can_sleep(false)
                .build();
            let body = world.insert_body(body);
            blocks.push(body);
            block_colliders
                .push(world.insert_collider(block_collider(array, &settings.faults, i, height), Some(body)));
            if block.constrained {
                // Sect. 2.4's constrained block moves with the slider: a joint locks its x to the
                // slider's and leaves it free to carry load vertically (contacts stay on).
                let hold = GenericJointBuilder::new(JointAxesMask::LIN_X)
                    .local_anchor1(vector(0.0, height, z))
                    .contacts_enabled(true);
                world.insert_impulse_joint(slider, body, hold);
            }
        }

        let spring_length = spring_free_length_mm(array);
        let total_k: f64 = array.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).sum();
        let platen_y = height + spring_length - array.total_load_n / total_k;
        let platen = RigidBodyBuilder::dynamic()
            .translation(vector(0.0, platen_y, 0.0))
            .enabled_translations(false, true, false)
            .can_sleep(false);
        let platen = match array.platen {
            Platen::Rigid => platen.lock_rotations().additional_mass(real(settings.platen_mass_t)),
            // Free to tilt about the sliding axis (x) through the load point, its centre of mass.
            Platen::Tilting { .. } => {
                platen.enabled_rotations(true, false, false).additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    real(settings.platen_mass_t),
                    Vector::splat(real(springs::platen_inertia_t_mm2(array, settings))),
                ))
            }
        };
        let platen = world.insert_body(platen.build());

        Ok(RapierRig {
            world,
            record: RigRecord::new(array, settings),
            slider,
            slider_collider,
            platen,
            blocks,
            block_colliders,
        })
    }

    fn record(&self) -> &RigRecord {
        &self.record
    }

    fn record_mut(&mut self) -> &mut RigRecord {
        &mut self.record
    }

    fn set_block_height(&mut self, i: usize, height_mm: f64) {
        if self.record.settings.faults.wear_through_set_shape {
            let half_side = 0.5 * self.record.array.contact_area_mm2.sqrt();
            let collider = &mut self.world.colliders[self.block_colliders[i]];
            collider.set_shape(SharedShape::cuboid(real(half_side), real(0.5 * height_mm), real(half_side)));
            collider.set_translation_wrt_parent(vector(0.0, -0.5 * height_mm, 0.0));
        } else {
            // Re-inserting the collider, not `set_shape`: with contact recycling on, rapier
            // applies only half a `set_shape` height change to the contact
            // (docs/engine-findings.md).
            self.world.remove_collider(self.block_colliders[i]);
            let collider = block_collider(&self.record.array, &self.record.settings.faults, i, height_mm);
            self.block_colliders[i] = self.world.insert_collider(collider, Some(self.blocks[i]));
        }
    }

    fn recentre(&mut self) {
        let shift = self.record.slider_x_mm;
        if shift == 0.0 {
            return;
        }
        for &body in std::iter::once(&self.slider).chain(&self.blocks) {
            let body = &mut self.world.bodies[body];
            let t = body.translation();
            body.set_translation(Vector::new(t.x - real(shift), t.y, t.z), false);
        }
        self.record.slider_origin_x_mm += shift;
        for origin in &mut self.record.block_origin_x_mm {
            *origin += shift;
        }
        self.record.slider_x_mm = 0.0;
    }

    fn step_engine_to(&mut self, slider_x_mm: f64) -> Result<(), RigFailure> {
        self.world.bodies[self.slider].set_next_kinematic_translation(vector(slider_x_mm, 0.0, 0.0));
        self.apply_spring_forces();
        self.world.step();
        Ok(())
    }

    fn block_motion(&self, i: usize) -> BlockMotion {
        let body = &self.world.bodies[self.blocks[i]];
        let (t, v) = (body.translation(), body.linvel());
        BlockMotion {
            top_mm: [wide(t.x), wide(t.y), wide(t.z)],
            velocity_mm_per_s: [wide(v.x), wide(v.y), wide(v.z)],
        }
    }

    /// From the last step's contact impulse (or FT/N under the `uniform_load_split` fault).
    fn block_contact_load_n(&self, i: usize) -> f64 {
        let array = &self.record.array;
        if self.record.settings.faults.uniform_load_split {
            return array.total_load_n / array.len() as f64;
        }
        let dt = wide(self.world.integration_parameters.dt);
        self.world
            .narrow_phase
            .contact_pair(self.block_colliders[i], self.slider_collider)
            .map_or(0.0, |pair| wide(pair.total_impulse().y).abs() / dt)
    }

    fn slider_position_mm(&self) -> f64 {
        wide(self.world.bodies[self.slider].translation().x)
    }

    fn platen_pose(&self) -> (f64, f64) {
        let platen = &self.world.bodies[self.platen];
        (wide(platen.translation().y), wide(platen.rotation().to_scaled_axis().x))
    }

    fn step_engine_only(&mut self) {
        self.world.step();
    }
}

impl RapierRig {
    /// Each normal spring pushes its block down and the platen up where it is attached: at the
    /// platen's centre on the rigid platen (which cannot tilt), at the block's point of the
    /// tilted platen otherwise (`rig::springs`).
    fn apply_spring_forces(&mut self) {
        let tilting = !matches!(self.record.array.platen, Platen::Rigid);
        let platen = &self.world.bodies[self.platen];
        let platen_pose = *platen.position();
        let attach_points: Vec<Vector> = self
            .record
            .array
            .positions_mm
            .iter()
            .map(|&z| {
                if tilting {
                    platen_pose.transform_point(vector(0.0, 0.0, z))
                } else {
                    platen.translation()
                }
            })
            .collect();
        let attachments: Vec<Attachment> = attach_points
            .iter()
            .map(|&point| {
                let vy = if tilting { platen.velocity_at_point(point).y } else { platen.linvel().y };
                Attachment { y_mm: wide(point.y), vy_mm_per_s: wide(vy) }
            })
            .collect();
        let states: Vec<BlockState> = (0..self.blocks.len()).map(|i| self.block_motion(i).into()).collect();
        let forces = springs::block_forces(
            &self.record.array,
            &self.record.settings,
            &states,
            &attachments,
            &self.record.lateral_anchor_mm,
        );
        let platen = &mut self.world.bodies[self.platen];
        platen.reset_forces(false);
        platen.reset_torques(false);
        let mut platen_force = -self.record.array.total_load_n;
        for ((&body, force), &point) in self.blocks.iter().zip(&forces).zip(&attach_points) {
            let body = &mut self.world.bodies[body];
            body.reset_forces(false);
            body.add_force(vector(force.lateral_n, -force.normal_n, 0.0), true);
            if tilting {
                self.world.bodies[self.platen].add_force_at_point(
                    vector(0.0, force.normal_n, 0.0),
                    point,
                    true,
                );
            } else {
                platen_force += force.normal_n;
            }
        }
        let platen = &mut self.world.bodies[self.platen];
        platen.add_force(vector(0.0, platen_force, 0.0), true);
        let (tilt, spin) = (wide(platen.rotation().to_scaled_axis().x), wide(platen.angvel().x));
        if let Some(torque) =
            springs::platen_torque_n_mm(&self.record.array, &self.record.settings, tilt, spin)
        {
            platen.add_torque(vector(torque, 0.0, 0.0), true);
        }
    }
}

fn block_collider(array: &BlockArray, faults: &EngineFaults, i: usize, height_mm: f64) -> Collider {
    let half_side = 0.5 * array.contact_area_mm2.sqrt();
    ColliderBuilder::cuboid(real(half_side), real(0.5 * height_mm), real(half_side))
        .translation(vector(0.0, -0.5 * height_mm, 0.0))
        .density(0.0)
        .friction(real(array.blocks[i].friction * (1.0 + faults.friction_error)))
        .friction_combine_rule(friction_rule(faults))
        .build()
}

/// Multiply with the slider's friction of 1 gives each block its own mu (unless a fault says
/// otherwise).
fn friction_rule(faults: &EngineFaults) -> CoefficientCombineRule {
    if faults.average_friction {
        CoefficientCombineRule::Average
    } else {
        CoefficientCombineRule::Multiply
    }
}

/// Units mm / t / s / N, stiff contacts, friction solved in the stabilisation pass too (without
/// it a sticking block creeps ~0.03 mm per stroke): docs/rapier-settings.md.
pub fn apply_settings(settings: &RigSettings, extras: &RapierExtras, ip: &mut IntegrationParameters) {
    ip.dt = real(settings.timestep_s);
    ip.length_unit = 1000.0;
    if !settings.faults.default_contact_softness {
        let stiff = SpringCoefficients::new(real(extras.contact_frequency_hz), 1.0);
        ip.contact_softness = stiff;
        ip.static_contact_softness = stiff;
    }
    ip.friction_in_bias_pass = !settings.faults.no_friction_in_bias_pass;
    ip.num_solver_iterations = extras.solver_iterations;
}
