//! What a rig is to the rest of janus, whatever the engine and its precision: the narrow interface
//! ([`EngineRig`]) that the runner, the self-checks and the benchmark steer it through, what one
//! stroke measures, and why a simulation stops. Each engine's rig is in its own folder
//! (`rapier_model/engine.rs`).

use super::settings::RigSettings;
use super::springs::slider_target_mm;
use crate::analytic::array::BlockArray;
use crate::observe::RigFrame;

/// What one stroke measured, per block in the scenario's order.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokeMeasurement {
    /// Mean contact normal force against the slider over the stroke [N].
    pub load_n: Vec<f64>,
    /// Slider travel minus block travel over the stroke [mm].
    pub slip_mm: Vec<f64>,
    /// Largest block speed seen [mm/s] (to notice a blow-up).
    pub peak_speed_mm_per_s: f64,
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
}

/// The Janus rig in an engine: N blocks on one platen (rigid or tilting, with or without a lateral
/// chain), built from the scenario's blocks and couplings ([`BlockArray`], the pair being N = 2),
/// the settings every engine reads and the engine's own extras, worn by setting block heights,
/// driven one stroke at a time. Nothing in it is rapier's: every engine implements the same calls.
pub trait EngineRig: Send + Sized {
    /// The engine's own settings beside [`RigSettings`] (rapier: its solver iterations), with its
    /// defaults.
    type Extras: Clone + Default + Send + Sync;

    /// The rig's dH error without cycle jumping, relative to the largest |dH - dH(0)| of the run,
    /// as measured for this engine (part of the run's dH error bound).
    const RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64;

    fn new(array: &BlockArray, settings: &RigSettings, extras: &Self::Extras) -> Self;

    /// Physics steps taken so far.
    fn steps(&self) -> u64;

    /// Sets each block's collider height to nominal minus its wear beyond the common part, then
    /// lets the rig settle. Only the difference matters to the load split; dropping the common
    /// part keeps blocks from wearing away however long the run.
    fn set_worn_heights(&mut self, worn_mm: &[f64]) -> Result<(), RigFailure>;

    /// Steps with the slider at rest.
    fn settle(&mut self, steps: u64) -> Result<(), RigFailure>;

    /// Normal force of each block on the slider now [N], from the last step's contact impulses.
    fn contact_load_n(&self) -> Vec<f64>;

    /// The geometry now.
    fn frame(&self) -> RigFrame;

    /// Moves the slider and the blocks back along x so that the slider stands at the origin. The
    /// rig is the same anywhere along the slider (a half-space), and the joints and contacts see
    /// no change; without it the slider's travel, L per stroke, reaches 1e4 mm within 200 strokes,
    /// where f32 resolves only ~1e-3 mm and a block that should stick creeps by rounding. An
    /// engine may put each block back at the origin too (avian's rig does: a slipping block left
    /// metres behind slides back there, docs/engine-findings.md, avian 5); the lateral springs
    /// are tied afresh after this call, so no spring sees it. The frames add the distance back.
    fn recentre(&mut self);

    /// One physics step with the slider driven to `slider_x_mm` (engine frame) by its end, the
    /// springs applied, and the bodies checked; later [`EngineRig::settle`] holds it there.
    fn step_slider_to(&mut self, slider_x_mm: f64) -> Result<(), RigFailure>;

    /// Each block's position along x now (engine frame) [mm].
    fn block_x_mm(&self) -> Vec<f64>;

    /// Ties each block's lateral spring to ground at `anchors_mm` along x (engine frame).
    fn set_lateral_anchors(&mut self, anchors_mm: &[f64]);

    /// The fastest block's speed now [mm/s].
    fn peak_block_speed_mm_per_s(&self) -> f64;

    /// The rig's blocks and couplings and its settings, as built.
    fn array(&self) -> &BlockArray;
    fn settings(&self) -> &RigSettings;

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
        let mut peak_speed = 0.0f64;
        for k in 1..=steps {
            self.step_slider_to(slider_target_mm(stroke, k, steps))?;
            if let Some(watch) = watch.as_mut() {
                watch(&self.frame());
            }
            for (sum, load) in load_sum.iter_mut().zip(self.contact_load_n()) {
                *sum += load;
            }
            peak_speed = peak_speed.max(self.peak_block_speed_mm_per_s());
        }
        self.settle(self.settings().settle_steps)?;
        let x1 = self.block_x_mm();
        Ok(StrokeMeasurement {
            load_n: load_sum.iter().map(|s| s / steps as f64).collect(),
            slip_mm: x0.iter().zip(&x1).map(|(a, b)| stroke - (b - a)).collect(),
            peak_speed_mm_per_s: peak_speed,
        })
    }

    /// One engine step of the rig's bodies with nothing of the rig's own: no spring forces, no
    /// slider target, no health check. The baseline `benches/rig.rs` measures a rig step against.
    fn step_engine_only(&mut self);
}

/// Height of an unworn block's collider: room for the largest height difference the rig can
/// reach (the whole load moved over, plus the offsets) three times over.
pub fn nominal_block_height_mm(array: &BlockArray) -> f64 {
    let k_min = array.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).fold(f64::INFINITY, f64::min);
    let offsets: f64 = array.blocks.iter().map(|b| b.height_offset_mm.abs()).sum();
    3.0 * (array.total_load_n / k_min + offsets)
}

/// Free length of each normal spring [mm], long enough to stay compressed.
pub fn spring_free_length_mm(array: &BlockArray) -> f64 {
    nominal_block_height_mm(array)
}
