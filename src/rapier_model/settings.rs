//! Rapier's own settings beside the engine-neutral ones (`rig::settings`): what a scenario's
//! `rapier:` block sets that only rapier reads. Measured: docs/rapier-settings.md.

use crate::scenario::RapierOverrides;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RapierExtras {
    /// The contact solver's iterations per step.
    pub solver_iterations: usize,
}

impl Default for RapierExtras {
    fn default() -> Self {
        RapierExtras { solver_iterations: 4 }
    }
}

impl RapierExtras {
    pub fn from_overrides(o: &RapierOverrides) -> RapierExtras {
        RapierExtras {
            solver_iterations: o.solver_iterations.unwrap_or(RapierExtras::default().solver_iterations),
        }
    }
}
