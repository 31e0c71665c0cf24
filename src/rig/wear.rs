//! The wear hook: user code the rig calls after each stroke, through one narrow trait (the shape
//! of rapier's `PhysicsHooks`). It turns what the stroke measured into wear per cycle; the rig
//! then shrinks that block's collider.

use super::contract::StrokeMeasurement;
use super::faults::EngineFaults;
use crate::analytic::array::BlockArray;

pub trait WearHook {
    /// Height block `index` loses per cycle [mm] given one measured stroke.
    fn wear_per_cycle_mm(&self, index: usize, stroke: &StrokeMeasurement) -> f64;
}

/// Archard's law, dh = K FN S / A (Eq. 3), on the measured load and slip, for every block alike:
/// a constrained block (paper Sect. 2.4) is held by the rig, and its measured slip, near zero,
/// gives its wear.
pub struct Archard {
    array: BlockArray,
    /// A fault injected on purpose: use the other block's load.
    other_blocks_load: bool,
}

impl Archard {
    pub fn new(array: &BlockArray, faults: &EngineFaults) -> Archard {
        Archard { array: array.clone(), other_blocks_load: faults.wear_from_other_load }
    }
}

impl WearHook for Archard {
    fn wear_per_cycle_mm(&self, i: usize, stroke: &StrokeMeasurement) -> f64 {
        let block = &self.array.blocks[i];
        let load = if self.other_blocks_load {
            stroke.load_n[(i + 1) % stroke.load_n.len()]
        } else {
            stroke.load_n[i]
        };
        block.wear_rate_mm3_per_n_mm * load * stroke.slip_mm[i].max(0.0) / self.array.contact_area_mm2
    }
}
