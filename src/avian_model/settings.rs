//! avian's own settings beside the engine-neutral ones (`rig::settings`): what a scenario's
//! `avian:` block sets that only avian reads. Measured: docs/avian-settings.md.

use crate::scenario::AvianOverrides;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AvianExtras {
    /// Solver substeps per physics step (`SubstepCount`).
    pub substeps: u32,
    /// Natural frequency of a block's contact with the slider [Hz].
    pub contact_frequency_hz: f64,
    /// The contacts' damping ratio (`SolverConfig::contact_damping_ratio`).
    pub contact_damping_ratio: f64,
}

impl Default for AvianExtras {
    fn default() -> Self {
        AvianExtras { substeps: 2, contact_frequency_hz: 1e6, contact_damping_ratio: 10.0 }
    }
}

impl AvianExtras {
    pub fn from_overrides(o: &AvianOverrides) -> AvianExtras {
        let d = AvianExtras::default();
        AvianExtras {
            substeps: o.substeps.unwrap_or(d.substeps),
            contact_frequency_hz: o.contact_frequency.unwrap_or(d.contact_frequency_hz),
            contact_damping_ratio: o.contact_damping_ratio.unwrap_or(d.contact_damping_ratio),
        }
    }
}
