//! Rapier 0.36 defects the rig works around (docs/engine-findings.md). Each test shows the defect
//! is still there; when one fails, rapier has fixed that defect and the workaround can be
//! reconsidered.

use janus::rapier_model::engine_f64::apply_settings;
use janus::rig::settings::RigSettings;
use rapier3d_f64::prelude::*;

const LOAD_N: f64 = 500.0;
const BLOCK_MASS_T: f64 = 1e-4;

/// A 10 mm cube pressed onto a slider by LOAD_N, rotations locked, configured as the rig is.
struct Bench {
    world: PhysicsWorld,
    slider: RigidBodyHandle,
    slider_collider: ColliderHandle,
    block: RigidBodyHandle,
    block_collider: ColliderHandle,
}

impl Bench {
    fn new(lock_z: bool) -> Bench {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        apply_settings(&RigSettings::default(), &Default::default(), &mut world.integration_parameters);
        let slider = world.insert_body(RigidBodyBuilder::kinematic_position_based().build());
        let slider_collider = world.insert_collider(
            ColliderBuilder::cuboid(1000.0, 5.0, 1000.0)
                .translation(Vector::new(0.0, -5.0, 0.0))
                .friction(1.0)
                .build(),
            Some(slider),
        );
        let block = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 10.0, 0.0))
                .lock_rotations()
                .enabled_translations(true, true, !lock_z)
                .additional_mass(BLOCK_MASS_T)
                .build(),
        );
        let block_collider = world.insert_collider(cube(10.0), Some(block));
        Bench { world, slider, slider_collider, block, block_collider }
    }

    /// Steps with the block pressed down by a spring of 100 N/mm whose free end sits `anchor_y`
    /// above the origin (free length 10 mm), the slider at `slider_x`.
    fn step(&mut self, slider_x: f64, anchor_y: f64) {
        self.world.bodies[self.slider].set_next_kinematic_translation(Vector::new(slider_x, 0.0, 0.0));
        let body = &mut self.world.bodies[self.block];
        let compression = 10.0 - (anchor_y - body.translation().y);
        let damping = 2.0 * (100.0 * BLOCK_MASS_T).sqrt() * body.linvel().y;
        body.reset_forces(false);
        body.add_force(Vector::new(0.0, -(100.0 * compression + damping), 0.0), true);
        self.world.step();
    }

    fn normal_force_n(&self) -> f64 {
        let dt = self.world.integration_parameters.dt;
        self.world
            .narrow_phase
            .contact_pair(self.block_collider, self.slider_collider)
            .map_or(0.0, |p| p.total_impulse().y.abs() / dt)
    }
}

/// A cube of side 10 mm hanging below its body origin by `height`.
fn cube(height: f64) -> Collider {
    ColliderBuilder::cuboid(5.0, 0.5 * height, 5.0)
        .translation(Vector::new(0.0, -0.5 * height, 0.0))
        .density(0.0)
        .build()
}

/// Anchor height that compresses the spring by LOAD_N / 100 N/mm when the block stands on the slider.
const ANCHOR_Y: f64 = 10.0 + 10.0 - LOAD_N / 100.0;

/// How far the slider drags the block in 1000 steps over 10 mm.
fn dragged_mm(lock_z: bool) -> f64 {
    let mut bench = Bench::new(lock_z);
    for _ in 0..200 {
        bench.step(0.0, ANCHOR_Y);
    }
    for k in 1..=1000 {
        bench.step(10.0 * k as f64 / 1000.0, ANCHOR_Y);
    }
    bench.world.bodies[bench.block].translation().x
}

#[test]
fn locking_rotations_and_a_tangential_translation_removes_all_friction() {
    let free = dragged_mm(false);
    assert!(free > 9.9, "with z free the block rides along: {free} mm of 10");
    let locked = dragged_mm(true);
    assert_eq!(
        locked, 0.0,
        "with z locked too the block moved {locked} mm: rapier now applies friction here, the defect is fixed"
    );
}

/// Normal force after shrinking the block's collider by `shrink_mm`, either through `set_shape`
/// (plus the new offset) or by re-inserting the collider.
fn normal_force_after_shrinking(shrink_mm: f64, reinsert: bool) -> (f64, f64) {
    let mut bench = Bench::new(false);
    for _ in 0..300 {
        bench.step(0.0, ANCHOR_Y);
    }
    let before = bench.normal_force_n();
    let height = 10.0 - shrink_mm;
    if reinsert {
        bench.world.remove_collider(bench.block_collider);
        bench.block_collider = bench.world.insert_collider(cube(height), Some(bench.block));
    } else {
        let collider = &mut bench.world.colliders[bench.block_collider];
        collider.set_shape(SharedShape::cuboid(5.0, 0.5 * height, 5.0));
        collider.set_translation_wrt_parent(Vector::new(0.0, -0.5 * height, 0.0));
    }
    for _ in 0..300 {
        bench.step(0.0, ANCHOR_Y);
    }
    (before, bench.normal_force_n())
}

#[test]
fn set_shape_under_contact_recycling_applies_part_of_a_height_change() {
    let shrink = 0.005; // expected load change 100 N/mm x 0.005 mm = 0.5 N
    let (before, after) = normal_force_after_shrinking(shrink, true);
    assert!((before - after - 0.5).abs() < 1e-3, "re-inserting is exact: {before} -> {after}");
    let (before, after) = normal_force_after_shrinking(shrink, false);
    let applied = (before - after) / 0.5;
    assert!(
        applied < 0.9,
        "set_shape now applies {:.1} % of the change: the defect is fixed ({before} -> {after} N)",
        100.0 * applied
    );
}
