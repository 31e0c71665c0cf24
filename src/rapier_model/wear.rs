//! The wear hook: user code the rig calls after each stroke, through one narrow trait (the shape
//! of rapier's `PhysicsHooks`). It turns what the stroke measured into wear per cycle; the rig
//! then shrinks that block's collider.

use super::rig::StrokeMeasurement;
use crate::scenario::{Params, Side};

pub trait WearHook {
    /// Height a block loses per cycle [mm] given one measured stroke.
    fn wear_per_cycle_mm(&self, side: Side, stroke: &StrokeMeasurement) -> f64;
}

/// Archard's law, dh = K FN S / A (Eq. 3), on the measured load and slip. A constrained block
/// (paper Sect. 2.4) never wears.
pub struct Archard {
    params: Params,
}

impl Archard {
    pub fn new(params: &Params) -> Archard {
        Archard { params: *params }
    }
}

impl WearHook for Archard {
    fn wear_per_cycle_mm(&self, side: Side, stroke: &StrokeMeasurement) -> f64 {
        let block = self.params.block(side);
        if block.constrained {
            return 0.0;
        }
        let i = side.index();
        block.wear_rate_mm3_per_n_mm * stroke.load_n[i] * stroke.slip_mm[i].max(0.0)
            / self.params.contact_area_mm2
    }
}
