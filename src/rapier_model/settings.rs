//! Rapier's own settings beside the engine-neutral ones (`rig::settings`): what a scenario's
//! `rapier:` block sets that only rapier reads. Measured: docs/rapier-settings.md.

use crate::scenario::RapierOverrides;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RapierExtras {
    /// Natural frequency of the contact constraint [Hz]: stiff, so that contact compliance does
    /// not sit in series with kN.
    pub contact_frequency_hz: f64,
    /// The contact solver's iterations per step.
    pub solver_iterations: usize,
}

impl Default for RapierExtras {
    fn default() -> Self {
        RapierExtras { contact_frequency_hz: 1e4, solver_iterations: 4 }
    }
}

impl RapierExtras {
    pub fn from_overrides(o: &RapierOverrides) -> RapierExtras {
        let d = RapierExtras::default();
        RapierExtras {
            contact_frequency_hz: o.contact_frequency.unwrap_or(d.contact_frequency_hz),
            solver_iterations: o.solver_iterations.unwrap_or(RapierExtras::default().solver_iterations),
        }
    }
}
