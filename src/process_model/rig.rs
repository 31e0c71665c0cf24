//! The rig contract over the engine protocol: an [`EngineRig`] whose calls are messages to an
//! adapter (docs/engine-protocol.md). janus keeps everything that is not the engine's: the
//! springs (`rig::springs::joint_forces`, from the state the last reply gave), the stroke, wear
//! and every check; the adapter builds the bodies, applies the forces, steps and reports.
//!
//! The contract's calls that return no `Result` (a height change, recentring) cannot end the run
//! where they fail: the failure is kept and returned by the next step, which every such call is
//! followed by (`EngineRig::set_worn_heights` settles, a stroke steps).

use super::adapter::{Adapter, AdapterError};
use super::protocol::{self, BlockDescription, Capability, RigDescription, StepInput, StepState};
use crate::analytic::array::{BlockArray, Platen};
use crate::rig::contract::{
    nominal_block_height_mm, platen_build_height_mm, BlockMotion, EngineRig, RigFailure, RigRecord,
};
use crate::rig::settings::RigSettings;
use crate::rig::springs::{self, BlockState, PlatenState};
use crate::scenario::Scenario;
use std::process::Command;
use std::sync::{Arc, OnceLock};
use std::time::Duration;

/// The contacts' stiffness janus asks of every adapter, as a block's natural frequency on its
/// contact [Hz]: rapier's default (docs/rapier-settings.md), stiff enough that contact compliance
/// does not sit in series with the normal springs.
pub const CONTACT_FREQUENCY_HZ: f64 = 1e4;

/// An engine reached through an adapter: its model name, the command that starts the adapter,
/// the scenario block it reads its settings from, and how long a call may go unanswered.
#[derive(Debug)]
pub struct ExternalEngine {
    /// The model's name everywhere janus prints, records and checks it.
    pub name: String,
    /// The adapter's program and its arguments.
    pub command: Vec<String>,
    /// The scenario block whose settings go to the adapter in `build` (`mujoco` for MuJoCo's
    /// adapters); `None` sends none.
    pub settings_block: Option<String>,
    pub timeout: Duration,
    /// The engine and its version as the first handshake stated them.
    version: OnceLock<String>,
}

impl ExternalEngine {
    pub fn new(name: &str, command: Vec<String>, settings_block: Option<String>, timeout: Duration) -> Self {
        ExternalEngine { name: name.into(), command, settings_block, timeout, version: OnceLock::new() }
    }

    /// A started and handshaken adapter.
    pub fn spawn(&self) -> Result<Adapter, AdapterError> {
        let (program, args) = self.command.split_first().expect("an adapter command names a program");
        let adapter = Adapter::spawn(&self.name, Command::new(program).args(args), self.timeout)?;
        let hello = adapter.hello();
        let _ = self.version.set(format!("{} {}", hello.engine, hello.engine_version));
        Ok(adapter)
    }

    /// The engine and version the adapter states in its handshake; the adapter is started to
    /// ask if no rig has been built yet.
    pub fn version(&self) -> String {
        if let Some(version) = self.version.get() {
            return version.clone();
        }
        match self.spawn() {
            Ok(_) => self.version.get().cloned().expect("set by the handshake"),
            Err(e) => format!("{} (its adapter did not start: {})", self.name, e.error),
        }
    }
}

/// What an engine over the protocol needs beside [`RigSettings`]: the engine, and the settings of
/// its scenario block.
#[derive(Debug, Clone)]
pub struct ProcessExtras {
    pub engine: Arc<ExternalEngine>,
    pub settings: serde_json::Value,
}

impl ProcessExtras {
    pub fn new(engine: impl Into<Arc<ExternalEngine>>) -> ProcessExtras {
        ProcessExtras { engine: engine.into(), settings: serde_json::Value::Null }
    }
}

/// The rig in an adapter's engine, with the state its last reply gave.
pub struct ProcessRig {
    adapter: Adapter,
    record: RigRecord,
    state: StepState,
    input: StepInput,
    /// A failed call that could not return it, returned by the next step.
    failure: Option<RigFailure>,
}

impl EngineRig for ProcessRig {
    type Extras = ProcessExtras;

    /// As MuJoCo's and rapier's: the rig's own dH error is the springs' and the stroke's, which
    /// janus computes the same for every engine.
    const RELATIVE_HEIGHT_DIFFERENCE_ERROR: f64 = 1e-3;

    fn extras_for(base: &ProcessExtras, scenario: &Scenario) -> ProcessExtras {
        let settings = match base.engine.settings_block.as_deref() {
            Some("mujoco") => serde_json::to_value(scenario.mujoco).expect("settings serialise"),
            Some("pybullet") => serde_json::to_value(scenario.pybullet).expect("settings serialise"),
            Some("drake") => serde_json::to_value(scenario.drake).expect("settings serialise"),
            _ => serde_json::Value::Null,
        };
        ProcessExtras { engine: Arc::clone(&base.engine), settings }
    }

    fn engine_version(extras: &ProcessExtras) -> String {
        extras.engine.version()
    }

    fn new(
        array: &BlockArray,
        settings: &RigSettings,
        extras: &ProcessExtras,
    ) -> Result<ProcessRig, RigFailure> {
        let mut adapter = extras.engine.spawn().map_err(adapter_failure)?;
        let missing: Vec<&str> = needed_capabilities(array)
            .filter(|c| !adapter.hello().supports.iter().any(|s| s == c.name()))
            .map(Capability::name)
            .collect();
        if !missing.is_empty() {
            return Err(RigFailure::Unsupported(format!(
                "engine {}: its adapter does not support {} (its handshake lists {:?}), which this \
                 scenario needs: run the scenario on another engine, or extend the adapter",
                extras.engine.name,
                missing.join(", "),
                adapter.hello().supports
            )));
        }
        let description = describe(array, settings, &extras.settings);
        adapter.build(&description).map_err(adapter_failure)?;
        let n = array.len();
        let height = nominal_block_height_mm(array);
        let state = StepState {
            slider_x_mm: 0.0,
            platen_y_mm: description.platen_y_mm,
            platen_vy_mm_per_s: 0.0,
            platen_tilt_rad: 0.0,
            platen_spin_rad_per_s: 0.0,
            top_mm: vec![[0.0, height]; n],
            velocity_mm_per_s: vec![[0.0, 0.0]; n],
            load_n: vec![0.0; n],
        };
        Ok(ProcessRig {
            adapter,
            record: RigRecord::new(array, settings),
            state,
            input: StepInput { lateral_n: vec![0.0; n], normal_n: vec![0.0; n], ..StepInput::default() },
            failure: None,
        })
    }

    fn record(&self) -> &RigRecord {
        &self.record
    }

    fn record_mut(&mut self) -> &mut RigRecord {
        &mut self.record
    }

    fn set_block_height(&mut self, i: usize, height_mm: f64) {
        let mut payload = Vec::with_capacity(12);
        protocol::encode_block_height(&mut payload, i as u32, height_mm);
        if let Err(e) = self.adapter.call(protocol::SET_BLOCK_HEIGHT, &payload) {
            self.failure.get_or_insert(adapter_failure(e));
        }
    }

    /// The adapter moves the slider back by its last target and each block as it chooses; its
    /// reply says how far, which goes into the record's origins and the kept state.
    fn recentre(&mut self) {
        let engine = self.adapter.hello().engine.clone();
        let values = 1 + self.record.array.len();
        let shifts = self.adapter.call(protocol::RECENTRE, &[]).map_err(adapter_failure).and_then(|reply| {
            protocol::get_f64s(protocol::RECENTRE | protocol::REPLY, reply, values)
                .map_err(|e| RigFailure::Adapter(format!("engine {engine}: protocol step `recentre`: {e}")))
        });
        match shifts {
            Ok(shifts) => {
                let (slider, blocks) = shifts.split_first().expect("1 + N values");
                self.record.slider_origin_x_mm += slider;
                self.record.slider_x_mm = 0.0;
                self.state.slider_x_mm -= slider;
                for ((origin, top), shift) in
                    self.record.block_origin_x_mm.iter_mut().zip(&mut self.state.top_mm).zip(blocks)
                {
                    *origin += shift;
                    top[0] -= shift;
                }
            }
            Err(e) => {
                self.failure.get_or_insert(e);
            }
        }
    }

    fn step_engine_to(&mut self, slider_x_mm: f64) -> Result<(), RigFailure> {
        if let Some(failure) = self.failure.take() {
            return Err(failure);
        }
        let record = &self.record;
        let state = &self.state;
        let blocks: Vec<BlockState> = (0..record.array.len()).map(|i| self.block_motion(i).into()).collect();
        let platen = PlatenState {
            y_mm: state.platen_y_mm,
            vy_mm_per_s: state.platen_vy_mm_per_s,
            tilt_rad: state.platen_tilt_rad,
            spin_rad_per_s: state.platen_spin_rad_per_s,
        };
        let forces = springs::joint_forces(
            &record.array,
            &record.settings,
            platen,
            &blocks,
            &record.lateral_anchor_mm,
        );
        self.input.slider_x_mm = slider_x_mm;
        self.input.platen_force_n = forces.platen_force_n;
        self.input.platen_torque_n_mm = forces.platen_torque_n_mm;
        for (i, force) in forces.blocks.iter().enumerate() {
            self.input.lateral_n[i] = force.lateral_n;
            self.input.normal_n[i] = force.normal_n;
        }
        self.state = self.adapter.step(&self.input).map_err(adapter_failure)?;
        Ok(())
    }

    fn block_motion(&self, i: usize) -> BlockMotion {
        let ([x, y], [vx, vy]) = (self.state.top_mm[i], self.state.velocity_mm_per_s[i]);
        BlockMotion { top_mm: [x, y, self.record.array.positions_mm[i]], velocity_mm_per_s: [vx, vy, 0.0] }
    }

    fn block_contact_load_n(&self, i: usize) -> f64 {
        self.state.load_n[i]
    }

    fn slider_position_mm(&self) -> f64 {
        self.state.slider_x_mm
    }

    fn platen_pose(&self) -> (f64, f64) {
        (self.state.platen_y_mm, self.state.platen_tilt_rad)
    }

    /// A step with no forces and the slider held where it is: the engine's step and the
    /// protocol's round trip, the baseline `benches/rig.rs` measures a rig step against.
    fn step_engine_only(&mut self) {
        let n = self.record.array.len();
        let input = StepInput {
            slider_x_mm: self.state.slider_x_mm,
            lateral_n: vec![0.0; n],
            normal_n: vec![0.0; n],
            ..StepInput::default()
        };
        match self.adapter.step(&input) {
            Ok(state) => self.state = state,
            Err(e) => {
                self.failure.get_or_insert(adapter_failure(e));
            }
        }
    }
}

fn adapter_failure(e: AdapterError) -> RigFailure {
    RigFailure::Adapter(e.to_string())
}

/// What the array needs beyond two blocks on a rigid platen.
fn needed_capabilities(array: &BlockArray) -> impl Iterator<Item = Capability> + '_ {
    Capability::ALL.into_iter().filter(|c| match c {
        Capability::TiltingPlaten => !matches!(array.platen, Platen::Rigid),
        Capability::HeldBlock => array.blocks.iter().any(|b| b.constrained),
        Capability::Chain => array.is_chained(),
    })
}

/// The rig in the protocol's physical terms (docs/engine-protocol.md, "build"), every block
/// unworn; the friction with its fault, as every engine's rig reads it.
pub fn describe(
    array: &BlockArray,
    settings: &RigSettings,
    engine_settings: &serde_json::Value,
) -> RigDescription {
    let height_mm = nominal_block_height_mm(array);
    let half_side_mm = 0.5 * array.contact_area_mm2.sqrt();
    RigDescription {
        blocks: array
            .blocks
            .iter()
            .zip(&array.positions_mm)
            .map(|(b, &offset_z_mm)| BlockDescription {
                offset_z_mm,
                friction: b.friction * (1.0 + settings.faults.friction_error),
                height_mm,
                half_side_mm,
                held: b.constrained,
            })
            .collect(),
        block_mass_t: settings.block_mass_t,
        platen_mass_t: settings.platen_mass_t,
        platen_tilt_inertia_t_mm2: (!matches!(array.platen, Platen::Rigid))
            .then(|| springs::platen_inertia_t_mm2(array, settings)),
        timestep_s: settings.timestep_s,
        contact_frequency_hz: CONTACT_FREQUENCY_HZ,
        platen_y_mm: platen_build_height_mm(array),
        settings: engine_settings.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine(settings_block: Option<&str>) -> ProcessExtras {
        let block = settings_block.map(str::to_string);
        ProcessExtras::new(ExternalEngine::new("e", vec!["true".into()], block, Duration::from_secs(1)))
    }

    #[test]
    fn an_adapter_gets_the_scenario_block_its_registry_file_names_and_no_other() {
        let mut scenario = Scenario::table1();
        scenario.pybullet.solver_iterations = Some(7);
        scenario.mujoco.substeps = Some(3);
        scenario.drake.substeps = Some(5);
        let sent = |block| ProcessRig::extras_for(&engine(block), &scenario).settings;
        assert_eq!(sent(Some("pybullet"))["solver_iterations"], 7);
        assert_eq!(sent(Some("pybullet"))["contact_erp"], serde_json::Value::Null, "unset keys go as null");
        assert!(sent(Some("pybullet")).get("cone").is_none(), "no MuJoCo key reaches Bullet");
        assert_eq!(sent(Some("mujoco"))["substeps"], 3);
        assert_eq!(sent(Some("drake"))["substeps"], 5);
        assert!(sent(Some("drake")).get("solver_iterations").is_none(), "no Bullet key reaches Drake");
        assert_eq!(sent(None), serde_json::Value::Null);
    }
}
