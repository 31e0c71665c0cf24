//! The rig's springs, whatever the engine: the forces janus applies to the bodies every step
//! (normal springs platen to block, lateral springs block to anchor, chain springs between
//! neighbours, the tilting platen's torsional spring), all critically damped. Each engine reads
//! its bodies' state, calls these and applies the result; none of them holds a spring of its own.

use super::contract::{spring_free_length_mm, BlockMotion};
use super::settings::RigSettings;
use crate::analytic::array::{BlockArray, Platen};

/// A block's top face (where its normal spring acts) and its velocity, in the engine's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockState {
    pub x_mm: f64,
    pub y_mm: f64,
    pub vx_mm_per_s: f64,
    pub vy_mm_per_s: f64,
}

impl From<BlockMotion> for BlockState {
    fn from(m: BlockMotion) -> BlockState {
        let ([x_mm, y_mm, _], [vx_mm_per_s, vy_mm_per_s, _]) = (m.top_mm, m.velocity_mm_per_s);
        BlockState { x_mm, y_mm, vx_mm_per_s, vy_mm_per_s }
    }
}

/// Where a block's normal spring meets the platen: that point's height and vertical speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment {
    pub y_mm: f64,
    pub vy_mm_per_s: f64,
}

/// The spring force on one block: `lateral_n` along x on the block; `normal_n` pushes the block
/// down (-y) and the platen up (+y) at the block's attachment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockForce {
    pub lateral_n: f64,
    pub normal_n: f64,
}

/// Every block's spring forces from the state before any of them is pushed; `anchors_mm` are the
/// lateral springs' ground anchors along x.
pub fn block_forces(
    array: &BlockArray,
    settings: &RigSettings,
    blocks: &[BlockState],
    attachments: &[Attachment],
    anchors_mm: &[f64],
) -> Vec<BlockForce> {
    let free_length = spring_free_length_mm(array);
    let chain = array.chain_stiffness_n_per_mm.unwrap_or(0.0);
    let neighbours = if chain > 0.0 { blocks.len() } else { 0 };
    (0..blocks.len())
        .map(|i| {
            let (block, state, attach) = (array.blocks[i], blocks[i], attachments[i]);
            let compression = free_length + block.height_offset_mm - (attach.y_mm - state.y_mm);
            let stiffness = block.normal_stiffness_n_per_mm * (1.0 + settings.faults.normal_stiffness_error);
            let normal_n = stiffness * compression
                + settings.damping(stiffness) * (state.vy_mm_per_s - attach.vy_mm_per_s);
            let mut lateral_n = -block.lateral_stiffness_n_per_mm * (state.x_mm - anchors_mm[i])
                - settings.damping(block.lateral_stiffness_n_per_mm) * state.vx_mm_per_s;
            for j in [i.wrapping_sub(1), i + 1].into_iter().filter(|&j| j < neighbours) {
                let stretch = (state.x_mm - blocks[j].x_mm) - (anchors_mm[i] - anchors_mm[j]);
                lateral_n -=
                    chain * stretch + settings.damping(chain) * (state.vx_mm_per_s - blocks[j].vx_mm_per_s);
            }
            BlockForce { lateral_n, normal_n }
        })
        .collect()
}

/// The platen's pose and rates along its joints: its height [mm] and vertical speed [mm/s], its
/// tilt about the sliding axis [rad] and the tilt's rate [rad/s] (both 0 on a rigid platen).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlatenState {
    pub y_mm: f64,
    pub vy_mm_per_s: f64,
    pub tilt_rad: f64,
    pub spin_rad_per_s: f64,
}

/// Every spring's force on the rig's joints, for an engine that applies generalised forces
/// (MuJoCo's `qfrc_applied`, the engine protocol's step): each block's along x and down along y,
/// the platen's along y (the springs' push up less the load) and about the sliding axis.
#[derive(Debug, Clone, PartialEq)]
pub struct JointForces {
    pub blocks: Vec<BlockForce>,
    pub platen_force_n: f64,
    pub platen_torque_n_mm: f64,
}

/// [`block_forces`] and the platen's share from the state now: block i's normal spring meets the
/// platen at (0, -z sin t, z cos t) from its origin, tilted by t about x, so it pushes the platen
/// up there and turns it by -z cos t times its force.
pub fn joint_forces(
    array: &BlockArray,
    settings: &RigSettings,
    platen: PlatenState,
    blocks: &[BlockState],
    anchors_mm: &[f64],
) -> JointForces {
    let PlatenState { y_mm, vy_mm_per_s, tilt_rad, spin_rad_per_s } = platen;
    let attachments: Vec<Attachment> = array
        .positions_mm
        .iter()
        .map(|&z| Attachment {
            y_mm: y_mm - z * tilt_rad.sin(),
            vy_mm_per_s: vy_mm_per_s - z * tilt_rad.cos() * spin_rad_per_s,
        })
        .collect();
    let forces = block_forces(array, settings, blocks, &attachments, anchors_mm);
    let mut platen_force_n = -array.total_load_n;
    let mut platen_torque_n_mm = platen_torque_n_mm(array, settings, tilt_rad, spin_rad_per_s).unwrap_or(0.0);
    for (force, &z) in forces.iter().zip(&array.positions_mm) {
        platen_force_n += force.normal_n;
        platen_torque_n_mm -= z * tilt_rad.cos() * force.normal_n;
    }
    JointForces { blocks: forces, platen_force_n, platen_torque_n_mm }
}

/// The tilting platen's moment of inertia about the sliding axis [t mm^2]: its mass at the
/// outermost block's distance, so that it tilts on the time scale it translates on.
pub fn platen_inertia_t_mm2(array: &BlockArray, settings: &RigSettings) -> f64 {
    let reach =
        array.positions_mm.iter().map(|d| d.abs()).fold(0.0, f64::max) + 0.5 * array.contact_area_mm2.sqrt();
    settings.platen_mass_t * reach * reach
}

/// The torsional spring's torque on a tilting platen about the sliding axis [N mm], critically
/// damped; `None` on the rigid platen. A free hinge has k = 0 and so no torque.
pub fn platen_torque_n_mm(
    array: &BlockArray,
    settings: &RigSettings,
    tilt_rad: f64,
    spin_rad_per_s: f64,
) -> Option<f64> {
    let Platen::Tilting { rotational_stiffness_n_mm_per_rad: k } = array.platen else {
        return None;
    };
    let inertia = platen_inertia_t_mm2(array, settings);
    Some(-k * tilt_rad - 2.0 * (k * inertia).sqrt() * spin_rad_per_s)
}

/// The slider's target along x at step k of a stroke of `steps` steps: a smooth profile that
/// starts and ends at rest, x(tau) = L (tau - sin(2 pi tau) / (2 pi)).
pub fn slider_target_mm(stroke_mm: f64, k: u64, steps: u64) -> f64 {
    let tau = k as f64 / steps as f64;
    stroke_mm * (tau - (std::f64::consts::TAU * tau).sin() / std::f64::consts::TAU)
}
