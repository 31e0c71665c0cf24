//! How a rig is run, in physical terms every engine reads: the time step, the stroke's duration
//! (so the slider's speed), the masses, the settling steps and cycle jumping's error budget. Each
//! engine adds its own extras (`EngineRig::Extras`): how stiff its contacts are, in the engine's
//! own terms (the same natural frequency is not the same stiffness in two solvers), rapier's
//! solver iterations, avian's substeps. Defaults and what each was measured to do:
//! docs/rapier-settings.md. A scenario overrides any of them with `simulation: Simulation(...)`
//! (or, as files did before, in `rapier: Rapier(...)`).

use super::faults::EngineFaults;
use crate::scenario::{rapier_defaults, SimulationOverrides};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigSettings {
    /// Physics step [s].
    pub timestep_s: f64,
    /// Duration of one stroke [s]; the slider's peak speed is 2 L / duration.
    pub stroke_duration_s: f64,
    /// Each block's mass [t] (scenario files give kg).
    pub block_mass_t: f64,
    /// The platen's mass [t].
    pub platen_mass_t: f64,
    /// Steps at rest after a stroke or a wear update, before measuring.
    pub settle_steps: u64,
    /// Budget for the estimated dH error that cycle jumping may accumulate over the run.
    pub jump_error_budget: f64,
    /// Faults injected on purpose (`janus sensitivity`); none by default.
    pub faults: EngineFaults,
}

impl Default for RigSettings {
    fn default() -> Self {
        RigSettings {
            timestep_s: rapier_defaults::TIMESTEP_S,
            stroke_duration_s: rapier_defaults::STROKE_DURATION_S,
            block_mass_t: 1e-4,
            platen_mass_t: 1e-3,
            settle_steps: rapier_defaults::SETTLE_STEPS,
            jump_error_budget: rapier_defaults::JUMP_ERROR_BUDGET,
            faults: EngineFaults::default(),
        }
    }
}

impl RigSettings {
    /// The defaults with a scenario's overrides ([`crate::scenario::Scenario::simulation_settings`]).
    pub fn from_overrides(o: &SimulationOverrides) -> RigSettings {
        let d = RigSettings::default();
        RigSettings {
            timestep_s: o.timestep.unwrap_or(d.timestep_s),
            stroke_duration_s: o.stroke_duration.unwrap_or(d.stroke_duration_s),
            block_mass_t: o.block_mass.map_or(d.block_mass_t, |kg| kg * 1e-3),
            platen_mass_t: o.platen_mass.map_or(d.platen_mass_t, |kg| kg * 1e-3),
            settle_steps: o.settle_steps.unwrap_or(d.settle_steps),
            jump_error_budget: o.jump_error_budget.unwrap_or(d.jump_error_budget),
            faults: d.faults,
        }
    }

    pub fn stroke_steps(&self) -> u64 {
        (self.stroke_duration_s / self.timestep_s).round().max(1.0) as u64
    }

    pub fn peak_slider_speed_mm_per_s(&self, stroke_mm: f64) -> f64 {
        2.0 * stroke_mm / self.stroke_duration_s
    }

    /// Critical damping 2 sqrt(k m) of a spring of stiffness k on a block [N s/mm].
    pub fn damping(&self, stiffness_n_per_mm: f64) -> f64 {
        2.0 * (stiffness_n_per_mm * self.block_mass_t).sqrt()
    }
}
