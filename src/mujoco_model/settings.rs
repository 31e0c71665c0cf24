//! MuJoCo's own settings beside the engine-neutral ones (`rig::settings`): how soft its contacts
//! are and how its solver treats friction: what a scenario's `mujoco:` block sets that only MuJoCo
//! reads. Measured: docs/mujoco-settings.md.

pub use crate::scenario::Cone;
use crate::scenario::MujocoOverrides;

impl Cone {
    pub fn mjcf_name(self) -> &'static str {
        match self {
            Cone::Pyramidal => "pyramidal",
            Cone::Elliptic => "elliptic",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MujocoExtras {
    /// MuJoCo steps per physics step of the rig (the springs held over them): a shorter MuJoCo
    /// step allows a shorter contact time constant, so stiffer contacts.
    pub substeps: u32,
    pub cone: Cone,
    /// Ratio of the frictional to the normal constraint's impedance (`option/@impratio`).
    pub impratio: f64,
    /// Iterations of the noslip solver after the main one (`option/@noslip_iterations`): it
    /// solves the friction dimensions again without their softness, so that a held block does
    /// not creep.
    pub noslip_iterations: u32,
    /// The contacts' time constant [s] (`solref`'s first value); MuJoCo raises anything below two
    /// time steps to two time steps.
    pub contact_time_constant_s: f64,
    /// The contacts' damping ratio (`solref`'s second value).
    pub contact_damping_ratio: f64,
    /// The contacts' impedance where they touch, in (0, 1) (`solimp`'s dmin): the part of the
    /// force the constraint holds stiffly; a contact's compliance scales with (1 - d) / d.
    pub contact_impedance_at_touch: f64,
    /// The impedance `contact_impedance_width_mm` deep and deeper (`solimp`'s dmax).
    pub contact_impedance_deep: f64,
    /// The penetration over which the impedance rises from one to the other [mm] (`solimp`'s
    /// width).
    pub contact_impedance_width_mm: f64,
}

impl Default for MujocoExtras {
    fn default() -> Self {
        MujocoExtras {
            substeps: 2,
            cone: Cone::Elliptic,
            impratio: 1.0,
            noslip_iterations: 10,
            contact_time_constant_s: 5e-4,
            contact_damping_ratio: 1.0,
            contact_impedance_at_touch: 0.7,
            contact_impedance_deep: 0.95,
            contact_impedance_width_mm: 0.05,
        }
    }
}

impl MujocoExtras {
    pub fn from_overrides(o: &MujocoOverrides) -> MujocoExtras {
        let d = MujocoExtras::default();
        MujocoExtras {
            substeps: o.substeps.unwrap_or(d.substeps),
            cone: o.cone.unwrap_or(d.cone),
            impratio: o.impratio.unwrap_or(d.impratio),
            noslip_iterations: o.noslip_iterations.unwrap_or(d.noslip_iterations),
            contact_time_constant_s: o.contact_time_constant.unwrap_or(d.contact_time_constant_s),
            contact_damping_ratio: o.contact_damping_ratio.unwrap_or(d.contact_damping_ratio),
            contact_impedance_at_touch: o.contact_impedance_at_touch.unwrap_or(d.contact_impedance_at_touch),
            contact_impedance_deep: o.contact_impedance_deep.unwrap_or(d.contact_impedance_deep),
            contact_impedance_width_mm: o.contact_impedance_width.unwrap_or(d.contact_impedance_width_mm),
        }
    }
}
