//! The Janus rig built in avian3d (f64, parry3d-f64), the same rig as `rapier_model/engine.rs`
//! on the same contract (`rig::contract::EngineRig`), units mm, tonne, s, N:
//!
//! - a headless bevy `App` with the minimal plugins and avian's physics plugins, stepped by hand:
//!   `Time<Fixed>` at the rig's time step and `TimeUpdateStrategy::ManualDuration` of one step, so
//!   every `App::update` is exactly one physics step and no wall clock is read;
//! - a kinematic slider (a half-space) driven along +x by its velocity, one stroke of L per cycle
//!   on the shared profile (`rig::springs::slider_target_mm`);
//! - N block bodies at their positions across the sliding direction, cuboids of side sqrt(A),
//!   rotations locked; each body's origin is its collider's centre, and its top face (where the
//!   normal spring acts) is half a height above it. Wear replaces the collider with a shorter one
//!   and moves the body up by half the change, so the top face stays and the contact face rises,
//!   exactly as in rapier's rig;
//! - the load platen free to translate vertically only (and on a tilting platen to rotate about
//!   the sliding axis), pushed down by FT, with janus's springs (`rig::springs`) applied as
//!   constant forces and torques renewed every step;
//! - a constrained block (Sect. 2.4) held to the slider along x and z by a prismatic joint along y.
//!
//! Loads come from the contact solver's impulses, slips from body positions; sleeping is off for
//! every body (replacing a collider does not wake a sleeping one: docs/engine-findings.md).

use std::time::Duration;

use avian3d::dynamics::solver::SolverConfig;
use avian3d::math::Vector;
use avian3d::prelude::*;
use bevy::app::PluginGroup;
use bevy::app::{App, SubApp, TaskPoolPlugin};
use bevy::ecs::entity::Entity;
use bevy::prelude::{Fixed, Time, TransformPlugin};
use bevy::time::{TimePlugin, TimeUpdateStrategy};

use super::settings::AvianExtras;
use crate::analytic::array::{BlockArray, Platen};
use crate::rig::contract::{
    nominal_block_height_mm, spring_free_length_mm, BlockMotion, EngineRig, RigFailure, RigRecord,
};
use crate::rig::faults::EngineFaults;
use crate::rig::settings::RigSettings;
use crate::rig::springs::{self, Attachment, BlockState};
use crate::scenario::Scenario;

/// The rig in an avian world, with the entities janus steers it by.
pub struct AvianRig {
    /// The headless app's main world and schedules (an `App` without its runner, which is not
    /// `Send`); each `update` is one physics step.
    app: SubApp,
    record: RigRecord,
    extras: AvianExtras,
    slider: Entity,
    platen: Entity,
    blocks: Vec<Entity>,
}

impl EngineRig for AvianRig {
    type Extras = AvianExtras;
    const RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = super::AVIAN_RELATIVE_HEIGHT_DIFFERENCE_ERROR;

    fn extras_for(_defaults: &AvianExtras, scenario: &Scenario) -> AvianExtras {
        AvianExtras::from_overrides(&scenario.avian)
    }

    fn engine_version(_: &AvianExtras) -> String {
        concat!("avian3d ", env!("JANUS_VERSION_AVIAN3D")).into()
    }

    fn new(array: &BlockArray, settings: &RigSettings, extras: &AvianExtras) -> Result<AvianRig, RigFailure> {
        let mut app = headless_app(settings, extras);
        let world = app.world_mut();
        let slider = world
            .spawn((
                RigidBody::Kinematic,
                Position(Vector::ZERO),
                Collider::half_space(Vector::Y),
                friction(1.0, &settings.faults),
                SleepingDisabled,
            ))
            .id();

        let height = nominal_block_height_mm(array);
        let mut blocks = Vec::new();
        for (i, (block, &z)) in array.blocks.iter().zip(&array.positions_mm).enumerate() {
            let body = world
                .spawn((
                    RigidBody::Dynamic,
                    Position(Vector::new(0.0, 0.5 * height, z)),
                    block_collider(array, height),
                    ColliderDensity(0.0),
                    Mass(settings.block_mass_t as f32),
                    LockedAxes::ROTATION_LOCKED,
                    friction(
                        array.blocks[i].friction * (1.0 + settings.faults.friction_error),
                        &settings.faults,
                    ),
                    SleepingDisabled,
                    ConstantForce::default(),
                ))
                .id();
            if block.constrained {
                // Sect. 2.4's constrained block moves with the slider: a prismatic joint along y
                // holds its x (and z) to the slider's and leaves it free to carry load.
                world.spawn(
                    PrismaticJoint::new(slider, body)
                        .with_slider_axis(Vector::Y)
                        .with_local_anchor1(Vector::new(0.0, 0.0, z)),
                );
            }
            blocks.push(body);
        }

        let spring_length = spring_free_length_mm(array);
        let total_k: f64 = array.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).sum();
        let platen_y = height + spring_length - array.total_load_n / total_k;
        let locked =
            LockedAxes::new().lock_translation_x().lock_translation_z().lock_rotation_y().lock_rotation_z();
        let (locked, inertia) = match array.platen {
            Platen::Rigid => (locked.lock_rotation_x(), 1.0),
            Platen::Tilting { .. } => (locked, springs::platen_inertia_t_mm2(array, settings)),
        };
        let platen = world
            .spawn((
                RigidBody::Dynamic,
                Position(Vector::new(0.0, platen_y, 0.0)),
                Mass(settings.platen_mass_t as f32),
                AngularInertia::new(bevy::math::Vec3::splat(inertia as f32)),
                locked,
                SleepingDisabled,
                ConstantForce::default(),
                ConstantTorque::default(),
            ))
            .id();

        let mut rig = AvianRig {
            app,
            record: RigRecord::new(array, settings),
            extras: *extras,
            slider,
            platen,
            blocks,
        };
        // The first update starts the clocks and takes no physics step.
        rig.app.update();
        Ok(rig)
    }

    fn record(&self) -> &RigRecord {
        &self.record
    }

    fn record_mut(&mut self) -> &mut RigRecord {
        &mut self.record
    }

    /// A new, shorter or taller collider, and the body moved by half the change so that its top
    /// face stays.
    fn set_block_height(&mut self, i: usize, height_mm: f64) {
        let change = self.record.block_heights_mm[i] - height_mm;
        let collider = block_collider(&self.record.array, height_mm);
        let mut block = self.app.world_mut().entity_mut(self.blocks[i]);
        block.insert(collider);
        block.get_mut::<Position>().expect("a block has a position").0.y += 0.5 * change;
    }

    /// Moves the slider back to the origin, and each block too: a block that slips stays behind by
    /// its slip every stroke, and once it stands 100 mm or more from the origin avian's friction
    /// lets it slide back at the friction limit (docs/engine-findings.md, avian 5). The rig is the
    /// same for a block anywhere along the slider, and the lateral springs (the chain's too) are
    /// tied afresh at each stroke's start (`EngineRig::stroke`), so no spring sees the move.
    fn recentre(&mut self) {
        let shift = self.record.slider_x_mm;
        let world = self.app.world_mut();
        world.get_mut::<Position>(self.slider).expect("the slider has a position").0.x -= shift;
        for (&body, origin) in self.blocks.iter().zip(&mut self.record.block_origin_x_mm) {
            let mut position = world.get_mut::<Position>(body).expect("a body has a position");
            let back = if self.record.settings.faults.blocks_left_behind { shift } else { position.0.x };
            *origin += back;
            position.0.x -= back;
        }
        self.record.slider_origin_x_mm += shift;
        self.record.slider_x_mm = 0.0;
    }

    fn step_engine_to(&mut self, slider_x_mm: f64) -> Result<(), RigFailure> {
        // A kinematic body moves by its velocity: the one that takes it to the target in a step.
        let dt = self.record.settings.timestep_s;
        let slider_speed = (slider_x_mm - self.position(self.slider).x) / dt;
        let world = self.app.world_mut();
        world.get_mut::<LinearVelocity>(self.slider).expect("the slider has a velocity").0 =
            Vector::new(slider_speed, 0.0, 0.0);
        self.apply_spring_forces();
        self.update()
    }

    fn block_motion(&self, i: usize) -> BlockMotion {
        let (top, velocity) = (self.block_top(i), self.velocity(self.blocks[i]));
        BlockMotion { top_mm: top.to_array(), velocity_mm_per_s: velocity.to_array() }
    }

    /// The last substep's accumulated normal impulse at each contact point, over the substep (or
    /// FT/N under the `uniform_load_split` fault). Not `ContactPair::total_normal_impulse`, which
    /// reads twice the load (the `load_from_total_normal_impulse` fault;
    /// docs/engine-findings.md, avian 1).
    fn block_contact_load_n(&self, i: usize) -> f64 {
        let (array, faults) = (&self.record.array, &self.record.settings.faults);
        if faults.uniform_load_split {
            return array.total_load_n / array.len() as f64;
        }
        let Some(pair) = self.slider_contact(i) else { return 0.0 };
        if faults.load_from_total_normal_impulse {
            return pair.total_normal_impulse_magnitude() / self.record.settings.timestep_s;
        }
        let substep_s = self.record.settings.timestep_s / f64::from(self.extras.substeps);
        let impulse: f64 =
            pair.manifolds.iter().flat_map(|m| &m.points).map(|p| p.warm_start_normal_impulse).sum();
        impulse / substep_s
    }

    fn slider_position_mm(&self) -> f64 {
        self.position(self.slider).x
    }

    fn platen_pose(&self) -> (f64, f64) {
        (self.position(self.platen).y, self.platen_tilt_rad())
    }

    fn step_engine_only(&mut self) {
        self.update().expect("avian steps the bare rig");
    }
}

/// The headless app: bevy's task pool and clocks, transforms (avian's colliders follow them) and
/// avian's physics in mm, stepped one fixed step per update; gravity off, the load is FT alone.
fn headless_app(settings: &RigSettings, extras: &AvianExtras) -> SubApp {
    let dt = Duration::from_secs_f64(settings.timestep_s);
    let mut app = App::new();
    // Janus reads and sets positions itself: no interpolation, no spatial queries.
    app.add_plugins((
        TaskPoolPlugin::default(),
        TimePlugin,
        TransformPlugin,
        PhysicsPlugins::default()
            .with_length_unit(1000.0)
            .build()
            .disable::<PhysicsInterpolationPlugin>()
            .disable::<SpatialQueryPlugin>(),
    ))
    .insert_resource(Time::<Fixed>::from_duration(dt))
    .insert_resource(TimeUpdateStrategy::ManualDuration(dt))
    .insert_resource(Gravity(Vector::ZERO))
    .insert_resource(SubstepCount(extras.substeps))
    .insert_resource(solver_config(settings, extras));
    app.finish();
    app.cleanup();
    std::mem::take(app.main_mut())
}

/// Contacts as stiff as avian's extras ask (`contact_frequency_hz`): avian derives a contact's
/// natural frequency from the time step (`contact_frequency_factor` times min(1/(2 dt), 1/(4 h)),
/// twice that against a kinematic body such as the slider), so the factor is chosen to give the
/// asked frequency against the slider (docs/avian-settings.md).
fn solver_config(settings: &RigSettings, extras: &AvianExtras) -> SolverConfig {
    if settings.faults.default_contact_softness {
        return SolverConfig::default();
    }
    let dt = settings.timestep_s;
    let substep = dt / f64::from(extras.substeps);
    let base_hz = (1.0 / (2.0 * dt)).min(0.25 / substep);
    SolverConfig {
        contact_frequency_factor: extras.contact_frequency_hz / (2.0 * base_hz),
        contact_damping_ratio: extras.contact_damping_ratio,
        ..SolverConfig::default()
    }
}

fn block_collider(array: &BlockArray, height_mm: f64) -> Collider {
    let side = array.contact_area_mm2.sqrt();
    Collider::cuboid(side, height_mm, side)
}

/// Multiply with the slider's friction of 1 gives each block its own mu (unless a fault says
/// otherwise). avian keeps one coefficient: `Friction::new` sets the static one equal to it.
fn friction(mu: f64, faults: &EngineFaults) -> Friction {
    let rule =
        if faults.average_friction { CoefficientCombine::Average } else { CoefficientCombine::Multiply };
    Friction::new(mu).with_combine_rule(rule)
}

impl AvianRig {
    /// One physics step. avian panics where rapier would give NaN (an assertion on a collider's
    /// bounds): that ends the run as a rig failure, reported like a blow-up, not as a crash.
    fn update(&mut self) -> Result<(), RigFailure> {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.app.update())).map_err(|panic| {
            let message = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".into());
            RigFailure::EnginePanicked(message)
        })
    }

    fn position(&self, body: Entity) -> Vector {
        self.app.world().get::<Position>(body).expect("a body has a position").0
    }

    fn velocity(&self, body: Entity) -> Vector {
        self.app.world().get::<LinearVelocity>(body).expect("a body has a velocity").0
    }

    /// Block `i`'s top face, where its normal spring acts.
    fn block_top(&self, i: usize) -> Vector {
        self.position(self.blocks[i]) + Vector::new(0.0, 0.5 * self.record.block_heights_mm[i], 0.0)
    }

    fn platen_rotation(&self) -> Rotation {
        *self.app.world().get::<Rotation>(self.platen).expect("the platen has a rotation")
    }

    fn platen_tilt_rad(&self) -> f64 {
        self.platen_rotation().0.to_scaled_axis().x
    }

    /// Block `i`'s contact with the slider as avian's narrow phase and solver left it, if they
    /// touch.
    pub fn slider_contact(&self, i: usize) -> Option<&ContactPair> {
        self.app.world().resource::<ContactGraph>().get(self.blocks[i], self.slider).map(|(_, pair)| pair)
    }

    /// Janus's springs (`rig::springs`) as constant forces on the blocks and a force and torque
    /// on the platen, renewed every step.
    fn apply_spring_forces(&mut self) {
        let tilting = !matches!(self.record.array.platen, Platen::Rigid);
        let platen_position = self.position(self.platen);
        let platen_rotation = self.platen_rotation();
        let platen_velocity = self.velocity(self.platen);
        let platen_spin = self.app.world().get::<AngularVelocity>(self.platen).expect("the platen spins").0;
        let attach_points: Vec<Vector> = self
            .record
            .array
            .positions_mm
            .iter()
            .map(|&z| {
                if tilting {
                    platen_position + platen_rotation * Vector::new(0.0, 0.0, z)
                } else {
                    platen_position
                }
            })
            .collect();
        let attachments: Vec<Attachment> = attach_points
            .iter()
            .map(|&point| {
                let velocity = platen_velocity + platen_spin.cross(point - platen_position);
                Attachment { y_mm: point.y, vy_mm_per_s: velocity.y }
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
        let mut platen_force = Vector::new(0.0, -self.record.array.total_load_n, 0.0);
        let mut platen_torque = Vector::ZERO;
        let world = self.app.world_mut();
        for ((&body, force), &point) in self.blocks.iter().zip(&forces).zip(&attach_points) {
            world.get_mut::<ConstantForce>(body).expect("a block takes forces").0 =
                Vector::new(force.lateral_n, -force.normal_n, 0.0);
            let up = Vector::new(0.0, force.normal_n, 0.0);
            platen_force += up;
            platen_torque += (point - platen_position).cross(up);
        }
        let tilt = platen_rotation.0.to_scaled_axis().x;
        if let Some(torque) =
            springs::platen_torque_n_mm(&self.record.array, &self.record.settings, tilt, platen_spin.x)
        {
            platen_torque.x += torque;
        }
        world.get_mut::<ConstantForce>(self.platen).expect("the platen takes forces").0 = platen_force;
        world.get_mut::<ConstantTorque>(self.platen).expect("the platen takes torques").0 = platen_torque;
    }
}
