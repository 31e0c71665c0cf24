//! What a rig is to the rest of janus, whatever the engine and its precision: the narrow interface
//! ([`EngineRig`]) that the runner, the self-checks and the benchmark steer it through, what one
//! stroke measures, and why a simulation stops. Each engine's rig is in its own folder
//! (`rapier_model/engine.rs`).

use super::settings::RigSettings;
use super::springs::slider_target_mm;
use crate::analytic::array::BlockArray;
use crate::observe::{BlockFrame, RigFrame};
use crate::scenario::{default_block_name, Scenario};

/// What one stroke measured, per block in the scenario's order.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokeMeasurement {
    /// Mean contact normal force against the slider over the stroke [N].
    pub load_n: Vec<f64>,
    /// Slider travel minus block travel over the stroke [mm].
    pub slip_mm: Vec<f64>,
}

/// What a rig keeps beside its engine's bodies, the same in every engine: the blocks and
/// couplings and the settings as built, each block's collider height and lateral anchor, the
/// slider's target, how far recentring has moved the slider and each block back, and the steps.
#[derive(Debug, Clone)]
pub struct RigRecord {
    pub array: BlockArray,
    pub settings: RigSettings,
    /// Each block's collider height now [mm].
    pub block_heights_mm: Vec<f64>,
    /// Where each block's lateral spring is tied to ground along x (engine frame) [mm].
    pub lateral_anchor_mm: Vec<f64>,
    /// The slider's target along x (engine frame) [mm]: 0 at the start of every stroke.
    pub slider_x_mm: f64,
    /// How far the slider has been moved back along x so far [mm]: engine x plus this is its
    /// travel since the start, which the frames show.
    pub slider_origin_x_mm: f64,
    /// The same for each block (equal to the slider's in a rig that moves them together).
    pub block_origin_x_mm: Vec<f64>,
    /// Physics steps taken so far.
    pub steps: u64,
}

impl RigRecord {
    /// The record of a rig just built: every block unworn at the nominal height, at rest at x = 0.
    pub fn new(array: &BlockArray, settings: &RigSettings) -> RigRecord {
        let n = array.len();
        RigRecord {
            array: array.clone(),
            settings: *settings,
            block_heights_mm: vec![nominal_block_height_mm(array); n],
            lateral_anchor_mm: vec![0.0; n],
            slider_x_mm: 0.0,
            slider_origin_x_mm: 0.0,
            block_origin_x_mm: vec![0.0; n],
            steps: 0,
        }
    }
}

/// A block's top face (where its normal spring acts) and its velocity, in the engine's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockMotion {
    pub top_mm: [f64; 3],
    pub velocity_mm_per_s: [f64; 3],
}

/// Why a simulation cannot go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigFailure {
    #[error("a body position or velocity became NaN or infinite")]
    NotFinite,
    #[error("block {0} moved at {1:.3e} mm/s, far beyond the slider speed: the simulation blew up")]
    RunawayVelocity(String, f64),
    #[error("block {0} fell through the slider (its contact face is {1:.3} mm below the slider surface)")]
    FellThrough(String, f64),
    /// The engine itself gave up (avian asserts on a collider whose bounds became NaN).
    #[error("the engine panicked: {0}")]
    EnginePanicked(String),
    /// The engine warned of a bad state and reset itself (MuJoCo does, instead of failing).
    #[error("the engine warned of {0}")]
    EngineWarning(String),
    /// An engine over the protocol: its adapter failed, said as `AdapterError` says it (the
    /// engine, the protocol step, the adapter's last lines of stderr).
    #[error("{0}")]
    Adapter(String),
    /// The engine cannot build this rig: its adapter's handshake does not list a capability the
    /// rig needs (a tilting platen, a held block, a chain). Not a defect: the conformance routine
    /// marks the cases that need it `unsupported` and runs the others.
    #[error("{0}")]
    Unsupported(String),
}

/// The Janus rig in an engine: N blocks on one platen (rigid or tilting, with or without a lateral
/// chain), built from the scenario's blocks and couplings ([`BlockArray`], the pair being N = 2),
/// the settings every engine reads and the engine's own extras, worn by setting block heights,
/// driven one stroke at a time. Nothing in it is rapier's: every engine implements the same calls.
pub trait EngineRig: Send + Sized {
    /// The engine's own settings beside [`RigSettings`] (rapier: its solver iterations; an engine
    /// over the protocol: its adapter's command).
    type Extras: Clone + Send + Sync;

    /// The rig's dH error without cycle jumping, relative to the largest |dH - dH(0)| of the run,
    /// as measured for this engine (part of the run's dH error bound).
    const RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64;

    /// The engine's own settings for `scenario`: the model's `base` (an engine built in: its
    /// defaults) with the scenario's overrides.
    fn extras_for(base: &Self::Extras, scenario: &Scenario) -> Self::Extras;

    /// The engine release this rig runs, as reports name it: its crate and version as Cargo.lock
    /// resolved them (`build.rs`), and a linked library's own version where there is one; an
    /// engine over the protocol, as its adapter's handshake states it.
    fn engine_version(extras: &Self::Extras) -> String;

    /// The unworn rig, at rest; an engine that cannot build it (an adapter that does not start)
    /// says why.
    fn new(array: &BlockArray, settings: &RigSettings, extras: &Self::Extras) -> Result<Self, RigFailure>;

    /// What the rig keeps beside its bodies ([`RigRecord`]).
    fn record(&self) -> &RigRecord;
    fn record_mut(&mut self) -> &mut RigRecord;

    /// Gives block `i` a collider `height_mm` tall with its top face (where the normal spring
    /// acts) where it was, so that its contact face moves; the record still holds the old height
    /// while this runs.
    fn set_block_height(&mut self, i: usize, height_mm: f64);

    /// Moves the slider and the blocks back along x so that the slider stands at the origin. The
    /// rig is the same anywhere along the slider (a half-space), and the joints and contacts see
    /// no change; without it the slider's travel, L per stroke, reaches 1e4 mm within 200 strokes,
    /// where f32 resolves only ~1e-3 mm and a block that should stick creeps by rounding. An
    /// engine may put each block back at the origin too (avian's rig does: a slipping block left
    /// metres behind slides back there, docs/engine-findings.md, avian 5); the lateral springs
    /// are tied afresh after this call, so no spring sees it. What it moved goes into the
    /// record's origins, which the frames add back.
    fn recentre(&mut self);

    /// One physics step with the springs applied and the slider driven to `slider_x_mm` (engine
    /// frame) by its end; [`EngineRig::step_slider_to`] keeps the record and checks the bodies.
    fn step_engine_to(&mut self, slider_x_mm: f64) -> Result<(), RigFailure>;

    /// Block `i`'s top face and velocity now.
    fn block_motion(&self, i: usize) -> BlockMotion;

    /// Block `i`'s normal force on the slider now [N], from the last step's contact impulses.
    fn block_contact_load_n(&self, i: usize) -> f64;

    /// The slider body's position along x now (engine frame) [mm].
    fn slider_position_mm(&self) -> f64;

    /// The platen's height [mm] and tilt about the sliding axis [rad] now.
    fn platen_pose(&self) -> (f64, f64);

    /// One engine step of the rig's bodies with nothing of the rig's own: no spring forces, no
    /// slider target, no health check. The baseline `benches/rig.rs` measures a rig step against.
    fn step_engine_only(&mut self);

    /// Physics steps taken so far.
    fn steps(&self) -> u64 {
        self.record().steps
    }

    /// The rig's blocks and couplings and its settings, as built.
    fn array(&self) -> &BlockArray {
        &self.record().array
    }
    fn settings(&self) -> &RigSettings {
        &self.record().settings
    }

    /// One physics step with the slider driven to `slider_x_mm` (engine frame) by its end, the
    /// springs applied, and the bodies checked; later [`EngineRig::settle`] holds it there.
    fn step_slider_to(&mut self, slider_x_mm: f64) -> Result<(), RigFailure> {
        self.record_mut().slider_x_mm = slider_x_mm;
        self.step_engine_to(slider_x_mm)?;
        self.record_mut().steps += 1;
        self.check_health()
    }

    /// Sets each block's collider height to nominal minus its wear beyond the common part, then
    /// lets the rig settle. Only the difference matters to the load split; dropping the common
    /// part keeps blocks from wearing away however long the run.
    fn set_worn_heights(&mut self, worn_mm: &[f64]) -> Result<(), RigFailure> {
        let common = worn_mm.iter().copied().fold(f64::INFINITY, f64::min);
        let nominal = nominal_block_height_mm(self.array());
        for (i, &worn) in worn_mm.iter().enumerate() {
            let height = nominal - (worn - common);
            if height != self.record().block_heights_mm[i] {
                self.set_block_height(i, height);
                self.record_mut().block_heights_mm[i] = height;
            }
        }
        self.settle(self.settings().settle_steps)
    }

    /// Steps with the slider at rest.
    fn settle(&mut self, steps: u64) -> Result<(), RigFailure> {
        for _ in 0..steps {
            self.step_slider_to(self.record().slider_x_mm)?;
        }
        Ok(())
    }

    /// Normal force of each block on the slider now [N].
    fn contact_load_n(&self) -> Vec<f64> {
        (0..self.array().len()).map(|i| self.block_contact_load_n(i)).collect()
    }

    /// Each block's position along x now (engine frame) [mm].
    fn block_x_mm(&self) -> Vec<f64> {
        (0..self.array().len()).map(|i| self.block_motion(i).top_mm[0]).collect()
    }

    /// Ties each block's lateral spring to ground at `anchors_mm` along x (engine frame).
    fn set_lateral_anchors(&mut self, anchors_mm: &[f64]) {
        self.record_mut().lateral_anchor_mm = anchors_mm.to_vec();
    }

    /// The geometry now, with what recentring moved added back.
    fn frame(&self) -> RigFrame {
        let record = self.record();
        let half_side = 0.5 * record.array.contact_area_mm2.sqrt();
        let blocks = (0..record.array.len())
            .map(|i| {
                let [x, y, z] = self.block_motion(i).top_mm;
                BlockFrame {
                    top_mm: [x + record.block_origin_x_mm[i], y, z],
                    height_mm: record.block_heights_mm[i],
                    half_side_mm: half_side,
                    anchor_x_mm: record.lateral_anchor_mm[i] + record.block_origin_x_mm[i],
                }
            })
            .collect();
        let (platen_y_mm, platen_tilt_rad) = self.platen_pose();
        RigFrame {
            step: record.steps,
            slider_x_mm: self.slider_position_mm() + record.slider_origin_x_mm,
            platen_y_mm,
            platen_tilt_rad,
            blocks,
            chained: record.array.is_chained(),
        }
    }

    /// Whether the bodies are still a rig: finite, no block far faster than the slider moves it,
    /// none through the slider.
    fn check_health(&self) -> Result<(), RigFailure> {
        let record = self.record();
        let speed_limit = 1e3 * record.settings.peak_slider_speed_mm_per_s(record.array.stroke_mm).max(1.0);
        for (i, &height) in record.block_heights_mm.iter().enumerate() {
            let BlockMotion { top_mm, velocity_mm_per_s } = self.block_motion(i);
            if !top_mm.iter().chain(&velocity_mm_per_s).all(|v| v.is_finite()) {
                return Err(RigFailure::NotFinite);
            }
            let speed = velocity_mm_per_s.iter().map(|v| v * v).sum::<f64>().sqrt();
            if speed > speed_limit {
                return Err(RigFailure::RunawayVelocity(default_block_name(i), speed));
            }
            let face = top_mm[1] - height;
            if face < -0.5 * height {
                return Err(RigFailure::FellThrough(default_block_name(i), -face));
            }
        }
        Ok(())
    }

    /// One stroke: relax the lateral springs, drive the slider through L, let the rig come to
    /// rest, and measure. `watch`, if given, sees the rig after every step. The same for every
    /// engine: the loads are the engine's contact forces ([`EngineRig::contact_load_n`]) averaged
    /// over the stroke's steps, the slips the slider's travel minus each block's.
    fn stroke(
        &mut self,
        mut watch: Option<&mut dyn FnMut(&RigFrame)>,
    ) -> Result<StrokeMeasurement, RigFailure> {
        self.recentre();
        let x0 = self.block_x_mm();
        self.set_lateral_anchors(&x0);
        let stroke = self.array().stroke_mm;
        let steps = self.settings().stroke_steps();
        let mut load_sum = vec![0.0; x0.len()];
        for k in 1..=steps {
            self.step_slider_to(slider_target_mm(stroke, k, steps))?;
            if let Some(watch) = watch.as_mut() {
                watch(&self.frame());
            }
            for (sum, load) in load_sum.iter_mut().zip(self.contact_load_n()) {
                *sum += load;
            }
        }
        self.settle(self.settings().settle_steps)?;
        let x1 = self.block_x_mm();
        Ok(StrokeMeasurement {
            load_n: load_sum.iter().map(|s| s / steps as f64).collect(),
            slip_mm: x0.iter().zip(&x1).map(|(a, b)| stroke - (b - a)).collect(),
        })
    }
}

/// Height of an unworn block's collider: room for the largest height difference the rig can
/// reach (the whole load moved over, plus the offsets) three times over.
pub fn nominal_block_height_mm(array: &BlockArray) -> f64 {
    let k_min = array.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).fold(f64::INFINITY, f64::min);
    let offsets: f64 = array.blocks.iter().map(|b| b.height_offset_mm.abs()).sum();
    3.0 * (array.total_load_n / k_min + offsets)
}

/// The platen's height where the rig is built [mm]: each block's top face at the nominal height
/// (its contact face on the slider, y = 0) and the normal springs, compressed together, carrying
/// the load.
pub fn platen_build_height_mm(array: &BlockArray) -> f64 {
    let total_k: f64 = array.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).sum();
    nominal_block_height_mm(array) + spring_free_length_mm(array) - array.total_load_n / total_k
}

/// Free length of each normal spring [mm], long enough to stay compressed.
pub fn spring_free_length_mm(array: &BlockArray) -> f64 {
    nominal_block_height_mm(array)
}
