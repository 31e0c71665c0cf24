//! The Janus rig built in MuJoCo 3.17 (through mujoco-rs), the same rig as `rapier_model/engine.rs`
//! on the same contract (`rig::contract::EngineRig`), units mm, tonne, s, N (MuJoCo has no units
//! of its own; these make its forces newtons):
//!
//! - the model written as MJCF text from the blocks and couplings, gravity off, the load FT alone;
//! - the slider a body on a slide joint along x, far heavier than everything it carries, with a
//!   box on top (MuJoCo allows planes on static bodies only) reaching 1e4 mm every way, where
//!   recentring keeps the rig within a stroke of x = 0; MuJoCo has no kinematic bodies, so before every step its velocity is set to
//!   the one that takes it to the target in that step (the blocks' reaction on it changes that
//!   by ~1e-7 mm a step);
//! - N blocks, each on slide joints along x and y (no rotation, no motion across the slider), its
//!   body origin at its top face (where the normal spring acts) and its box geom hanging below,
//!   so wear (a shorter box, moved up by half the change) lowers the contact face;
//! - a constrained block (Sect. 2.4) a child of the slider on a slide joint along y alone, so it
//!   is carried with the slider along x;
//! - the load platen on a slide joint along y (and on a tilting platen a hinge about the sliding
//!   axis), with no geom;
//! - each block's contact with the slider an explicit contact pair with the block's own friction
//!   and the softness of `MujocoExtras`; nothing else collides.
//!
//! Janus's springs (`rig::springs`) are generalised forces (`qfrc_applied`) renewed every step.
//! Loads come from MuJoCo's contact forces (`mj_contactForce`), slips from joint positions.

use std::fmt::Write;

use mujoco_rs::prelude::*;

use super::settings::MujocoExtras;
use crate::analytic::array::{BlockArray, Platen};
use crate::rig::contract::{
    nominal_block_height_mm, platen_build_height_mm, BlockMotion, EngineRig, RigFailure, RigRecord,
};
use crate::rig::settings::RigSettings;
use crate::rig::springs::{self, BlockState, PlatenState};
use crate::scenario::Scenario;

/// The slider's mass against the rig's [t]: the blocks' friction (at most FT, ~1e3 N) moves it
/// by ~1e-7 mm in a step of 5e-4 s before its velocity is set again.
const SLIDER_MASS_T: f64 = 1e6;

/// Half the slider box's side [mm]: its top face is y = 0.
const SLIDER_HALF_SIZE_MM: f64 = 1e4;

/// Where one block's joints are in `qpos` and `qvel` (the same indices: slide joints only).
#[derive(Debug, Clone, Copy)]
struct BlockJoints {
    /// `None` for a constrained block, carried by the slider.
    x: Option<usize>,
    y: usize,
}

/// The rig in a MuJoCo model and its data, with the indices janus steers it by.
pub struct MujocoRig {
    data: MjData<Box<MjModel>>,
    record: RigRecord,
    slider_x: usize,
    slider_geom: usize,
    blocks: Vec<BlockJoints>,
    block_geoms: Vec<usize>,
    /// The blocks' top faces' heights where their bodies were built [mm] (`qpos` of the y joints
    /// is measured from there).
    block_y0_mm: f64,
    platen_y: usize,
    platen_y0_mm: f64,
    platen_tilt: Option<usize>,
    /// MuJoCo's warnings counted so far, each kind: a new one means it reset the simulation.
    warnings_seen: [i32; 7],
    substeps: u32,
    /// Each block's normal contact force averaged over the last rig step's MuJoCo steps [N]: the
    /// impulse over the rig step divided by its duration, as the other engines report it.
    load_over_step_n: Vec<f64>,
}

impl EngineRig for MujocoRig {
    type Extras = MujocoExtras;
    const RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = super::MUJOCO_RELATIVE_HEIGHT_DIFFERENCE_ERROR;

    fn extras_for(_defaults: &MujocoExtras, scenario: &Scenario) -> MujocoExtras {
        MujocoExtras::from_overrides(&scenario.mujoco)
    }

    /// The library's version as MuJoCo reports it (`mj_versionString`), and the binding's.
    fn engine_version(_: &MujocoExtras) -> String {
        format!("MuJoCo {} (mujoco-rs {})", mujoco_rs::mujoco_version(), env!("JANUS_VERSION_MUJOCO_RS"))
    }

    fn new(
        array: &BlockArray,
        settings: &RigSettings,
        extras: &MujocoExtras,
    ) -> Result<MujocoRig, RigFailure> {
        let height = nominal_block_height_mm(array);
        let platen_y0_mm = platen_build_height_mm(array);
        let xml = mjcf(array, settings, extras, height, platen_y0_mm);
        let model =
            MjModel::from_xml_string(&xml).unwrap_or_else(|e| panic!("janus's MJCF compiles: {e}\n{xml}"));
        let joint = |name: &str| {
            let id =
                model.name_to_id(MjtObjBase::mjOBJ_JOINT, name).unwrap_or_else(|| panic!("joint {name}"));
            model.jnt_qposadr()[id] as usize
        };
        let geom = |name: &str| {
            model.name_to_id(MjtObjBase::mjOBJ_GEOM, name).unwrap_or_else(|| panic!("geom {name}"))
        };
        let blocks = (0..array.len())
            .map(|i| BlockJoints {
                x: (!array.blocks[i].constrained).then(|| joint(&format!("block{i}_x"))),
                y: joint(&format!("block{i}_y")),
            })
            .collect();
        let block_geoms = (0..array.len()).map(|i| geom(&format!("block{i}"))).collect();
        let (slider_x, slider_geom, platen_y) = (joint("slider_x"), geom("slider"), joint("platen_y"));
        let platen_tilt = (!matches!(array.platen, Platen::Rigid)).then(|| joint("platen_tilt"));
        let mut data = MjData::new(Box::new(model));
        data.forward();
        Ok(MujocoRig {
            data,
            record: RigRecord::new(array, settings),
            slider_x,
            slider_geom,
            blocks,
            block_geoms,
            block_y0_mm: height,
            platen_y,
            platen_y0_mm,
            platen_tilt,
            warnings_seen: [0; 7],
            substeps: extras.substeps,
            load_over_step_n: vec![0.0; array.len()],
        })
    }

    fn record(&self) -> &RigRecord {
        &self.record
    }

    fn record_mut(&mut self) -> &mut RigRecord {
        &mut self.record
    }

    /// A shorter or taller box, its centre half its height below the top face. MuJoCo culls
    /// contacts by each geom's bounding sphere and box, computed when the model was compiled:
    /// those are set too, or a taller block's contact would be missed.
    fn set_block_height(&mut self, i: usize, height_mm: f64) {
        let geom = self.block_geoms[i];
        let half_side = 0.5 * self.record.array.contact_area_mm2.sqrt();
        let half_height = 0.5 * height_mm;
        // SAFETY: only this geom's size, offset and bounds change; no size, index or address
        // table of the model does.
        let model = unsafe { self.data.model_mut() };
        model.geom_size_mut()[geom] = [half_side, half_height, half_side];
        model.geom_pos_mut()[geom] = [0.0, -half_height, 0.0];
        model.geom_aabb_mut()[geom] = [0.0, 0.0, 0.0, half_side, half_height, half_side];
        model.geom_rbound_mut()[geom] = (2.0 * half_side * half_side + half_height * half_height).sqrt();
    }

    /// Moves the slider and every block back so that each stands at x = 0, as avian's rig does
    /// (docs/engine-findings.md, avian 5): the joints' positions are all the rig's x.
    fn recentre(&mut self) {
        let shift = self.record.slider_x_mm;
        let qpos = self.data.qpos_mut();
        qpos[self.slider_x] -= shift;
        for (joints, origin) in self.blocks.iter().zip(&mut self.record.block_origin_x_mm) {
            *origin += match joints.x {
                Some(x) => std::mem::replace(&mut qpos[x], 0.0),
                None => shift,
            };
        }
        self.record.slider_origin_x_mm += shift;
        self.record.slider_x_mm = 0.0;
        self.data.forward();
    }

    fn step_engine_to(&mut self, slider_x_mm: f64) -> Result<(), RigFailure> {
        let dt = self.record.settings.timestep_s;
        let speed = (slider_x_mm - self.data.qpos()[self.slider_x]) / dt;
        self.data.qvel_mut()[self.slider_x] = speed;
        self.apply_spring_forces();
        self.step()
    }

    fn block_motion(&self, i: usize) -> BlockMotion {
        let joints = self.blocks[i];
        let (qpos, qvel) = (self.data.qpos(), self.data.qvel());
        let (x, vx) = match joints.x {
            Some(x) => (qpos[x], qvel[x]),
            None => (qpos[self.slider_x], qvel[self.slider_x]),
        };
        BlockMotion {
            top_mm: [x, self.block_y0_mm + qpos[joints.y], self.record.array.positions_mm[i]],
            velocity_mm_per_s: [vx, qvel[joints.y], 0.0],
        }
    }

    /// The normal part of every contact between block `i` and the slider, averaged over the last
    /// rig step's MuJoCo steps.
    fn block_contact_load_n(&self, i: usize) -> f64 {
        self.load_over_step_n[i]
    }

    fn slider_position_mm(&self) -> f64 {
        self.data.qpos()[self.slider_x]
    }

    fn platen_pose(&self) -> (f64, f64) {
        let qpos = self.data.qpos();
        (self.platen_y0_mm + qpos[self.platen_y], self.platen_tilt.map_or(0.0, |t| qpos[t]))
    }

    fn step_engine_only(&mut self) {
        self.step().expect("MuJoCo steps the bare rig");
    }
}

impl MujocoRig {
    /// One physics step of the rig: `substeps` of MuJoCo's. MuJoCo does not fail: where a state goes bad it warns and resets the
    /// simulation to its initial state, which would pass for a rig at rest. A new warning ends
    /// the run as a rig failure.
    fn step(&mut self) -> Result<(), RigFailure> {
        self.load_over_step_n.iter_mut().for_each(|load| *load = 0.0);
        for _ in 0..self.substeps {
            self.data.step();
            for i in 0..self.load_over_step_n.len() {
                self.load_over_step_n[i] += self.contact_load_n_now(i) / f64::from(self.substeps);
            }
        }
        let warnings = self.data.warning();
        for (kind, (stat, seen)) in warnings.iter().zip(&mut self.warnings_seen).enumerate() {
            if stat.number > *seen {
                *seen = stat.number;
                return Err(RigFailure::EngineWarning(warning_name(kind)));
            }
        }
        Ok(())
    }

    /// The normal part of every contact between block `i` and the slider in the last MuJoCo step,
    /// from its constraint forces (`mj_contactForce`).
    fn contact_load_n_now(&self, i: usize) -> f64 {
        let geom = self.block_geoms[i] as i32;
        let slider = self.slider_geom as i32;
        self.data
            .contact()
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                let [a, b] = c.geom;
                (a == geom && b == slider) || (a == slider && b == geom)
            })
            .map(|(k, _)| self.data.contact_force(k)[0])
            .sum()
    }

    /// Janus's springs as generalised forces on the blocks' and the platen's joints, from the
    /// state now (`springs::joint_forces`).
    fn apply_spring_forces(&mut self) {
        let (y_mm, tilt_rad) = self.platen_pose();
        let qvel = self.data.qvel();
        let platen = PlatenState {
            y_mm,
            vy_mm_per_s: qvel[self.platen_y],
            tilt_rad,
            spin_rad_per_s: self.platen_tilt.map_or(0.0, |t| qvel[t]),
        };
        let states: Vec<BlockState> = (0..self.blocks.len()).map(|i| self.block_motion(i).into()).collect();
        let record = &self.record;
        let forces = springs::joint_forces(
            &record.array,
            &record.settings,
            platen,
            &states,
            &record.lateral_anchor_mm,
        );
        let qfrc = self.data.qfrc_applied_mut();
        for (joints, force) in self.blocks.iter().zip(&forces.blocks) {
            if let Some(x) = joints.x {
                qfrc[x] = force.lateral_n;
            }
            qfrc[joints.y] = -force.normal_n;
        }
        qfrc[self.platen_y] = forces.platen_force_n;
        if let Some(t) = self.platen_tilt {
            qfrc[t] = forces.platen_torque_n_mm;
        }
    }
}

fn warning_name(kind: usize) -> String {
    let name = match kind {
        0 => "an inertia too small (mjWARN_INERTIA)",
        1 => "too many contacts (mjWARN_CONTACTFULL)",
        2 => "too many constraints (mjWARN_CNSTRFULL)",
        3 => "a bad position and reset the simulation (mjWARN_BADQPOS)",
        4 => "a bad velocity and reset the simulation (mjWARN_BADQVEL)",
        5 => "a bad acceleration and reset the simulation (mjWARN_BADQACC)",
        _ => "a bad control (mjWARN_BADCTRL)",
    };
    name.into()
}

/// The rig as MJCF. Bodies are built at x = 0; each block's top face at `height_mm`, the platen
/// at `platen_y0_mm`. Masses and inertias are given, never derived from geoms.
fn mjcf(
    array: &BlockArray,
    settings: &RigSettings,
    extras: &MujocoExtras,
    height_mm: f64,
    platen_y0_mm: f64,
) -> String {
    let side = array.contact_area_mm2.sqrt();
    let block_mass = settings.block_mass_t;
    // Any positive inertia: the blocks do not rotate.
    let block_inertia = block_mass * side * side / 6.0;
    let block = |i: usize, x_joint: bool| {
        let z = array.positions_mm[i];
        let x = if x_joint {
            format!(r#"<joint name="block{i}_x" type="slide" axis="1 0 0"/>"#)
        } else {
            String::new()
        };
        format!(
            r#"<body name="block{i}" pos="0 {height_mm} {z}">{x}<joint name="block{i}_y" type="slide" axis="0 1 0"/>
<inertial pos="0 0 0" mass="{block_mass:e}" diaginertia="{block_inertia:e} {block_inertia:e} {block_inertia:e}"/>
<geom name="block{i}" type="box" size="{h} {hh} {h}" pos="0 {neg_hh} 0" contype="0" conaffinity="0"/></body>
"#,
            h = 0.5 * side,
            hh = 0.5 * height_mm,
            neg_hh = -0.5 * height_mm,
        )
    };
    let (constrained, free): (Vec<usize>, Vec<usize>) =
        (0..array.len()).partition(|&i| array.blocks[i].constrained);
    let mut xml = String::new();
    let solref = format!("{:e} {}", extras.contact_time_constant_s, extras.contact_damping_ratio);
    let solimp = format!(
        "{} {} {:e} 0.5 2",
        extras.contact_impedance_at_touch, extras.contact_impedance_deep, extras.contact_impedance_width_mm
    );
    write!(
        xml,
        r#"<mujoco model="janus">
<option timestep="{dt:e}" gravity="0 0 0" cone="{cone}" impratio="{impratio}" noslip_iterations="{noslip}"/>
<worldbody>
<body name="slider"><joint name="slider_x" type="slide" axis="1 0 0"/>
<inertial pos="0 0 0" mass="{SLIDER_MASS_T:e}" diaginertia="1 1 1"/>
<geom name="slider" type="box" size="{SLIDER_HALF_SIZE_MM:e} {SLIDER_HALF_SIZE_MM:e} {SLIDER_HALF_SIZE_MM:e}" pos="0 -{SLIDER_HALF_SIZE_MM:e} 0" contype="0" conaffinity="0"/>
"#,
        dt = settings.timestep_s / f64::from(extras.substeps),
        cone = extras.cone.mjcf_name(),
        impratio = extras.impratio,
        noslip = extras.noslip_iterations,
    )
    .expect("writing to a String");
    for &i in &constrained {
        xml.push_str(&block(i, false));
    }
    xml.push_str("</body>\n");
    for &i in &free {
        xml.push_str(&block(i, true));
    }
    let platen_mass = settings.platen_mass_t;
    let (tilt, inertia) = match array.platen {
        Platen::Rigid => (String::new(), 1.0),
        Platen::Tilting { .. } => (
            r#"<joint name="platen_tilt" type="hinge" axis="1 0 0"/>"#.to_string(),
            springs::platen_inertia_t_mm2(array, settings),
        ),
    };
    write!(
        xml,
        r#"<body name="platen" pos="0 {platen_y0_mm} 0"><joint name="platen_y" type="slide" axis="0 1 0"/>{tilt}
<inertial pos="0 0 0" mass="{platen_mass:e}" diaginertia="{inertia:e} {inertia:e} {inertia:e}"/></body>
</worldbody>
<contact>
"#
    )
    .expect("writing to a String");
    for (i, b) in array.blocks.iter().enumerate() {
        let mu = b.friction * (1.0 + settings.faults.friction_error);
        writeln!(
            xml,
            r#"<pair geom1="block{i}" geom2="slider" condim="3" friction="{mu} {mu} 0 0 0" solref="{solref}" solimp="{solimp}"/>"#
        )
        .expect("writing to a String");
    }
    xml.push_str("</contact>\n</mujoco>\n");
    xml
}
