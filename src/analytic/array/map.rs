//! The per-cycle map of N coupled blocks (COUPLINGS.md): each cycle the coupling's loads and slips
//! from the heights of the cycle before, then Archard wear (Eqs. 1-5 per block, Eq. 4's order).
//! The general path, in physical units; the two-block rigid case also has its fast path
//! (`dimensionless`), which this reproduces (tests).

use super::{load, BlockArray, Stroke};

/// The worn heights after `cycle` cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayState {
    pub cycle: u64,
    /// h_i [mm].
    pub worn_mm: Vec<f64>,
}

impl BlockArray {
    /// Unworn blocks at cycle 0.
    pub fn start(&self) -> ArrayState {
        ArrayState { cycle: 0, worn_mm: vec![0.0; self.len()] }
    }

    /// One cycle: the stroke from the current heights, then its wear. Returns the stroke.
    pub fn step(&self, state: &mut ArrayState) -> Stroke {
        let stroke = self.stroke(&state.worn_mm);
        for (h, dh) in state.worn_mm.iter_mut().zip(&stroke.wear_mm) {
            *h += dh;
        }
        state.cycle += 1;
        stroke
    }

    /// Runs until `state.cycle == cycle`. The rigid platen with uncoupled slip runs in place (no
    /// allocation per cycle); its loads, slips and wear are [`BlockArray::stroke`]'s to the bit
    /// (the same operations in the same order; tested).
    pub fn run_to(&self, state: &mut ArrayState, cycle: u64) {
        if !self.is_rigid_and_uncoupled() {
            while state.cycle < cycle {
                self.step(state);
            }
            return;
        }
        let (stroke_mm, area) = (self.stroke_mm, self.contact_area_mm2);
        while state.cycle < cycle {
            let z = load::rigid_platen_mm(self, &state.worn_mm);
            for (b, h) in self.blocks.iter().zip(state.worn_mm.iter_mut()) {
                let load = b.normal_stiffness_n_per_mm * (z - (*h - b.height_offset_mm)).max(0.0);
                let slip = if b.constrained {
                    0.0
                } else {
                    (stroke_mm - b.friction * load / b.lateral_stiffness_n_per_mm).clamp(0.0, stroke_mm)
                };
                *h += b.wear_rate_mm3_per_n_mm * load * slip / area;
            }
            state.cycle += 1;
        }
    }

    /// H_i = kN h_i / FT (Eq. 9, the rig's kN).
    pub fn dimensionless_heights(&self, state: &ArrayState) -> Vec<f64> {
        state.worn_mm.iter().map(|h| h / self.height_scale_mm()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_in_place_rigid_loop_is_the_stroke_by_stroke_map_to_the_bit() {
        let mut s = crate::scenario::Scenario::table1();
        s.blocks[1].height_offset_mm = 0.01;
        let p = s.params();
        let mut array = BlockArray::of_pair(&p);
        array.blocks.push(crate::scenario::BlockParams { friction: 0.6, ..p.blocks[0] });
        array.positions_mm = crate::analytic::array::default_positions_mm(3, p.contact_area_mm2);
        let (mut fast, mut plain) = (array.start(), array.start());
        array.run_to(&mut fast, 30_000);
        while plain.cycle < 30_000 {
            array.step(&mut plain);
        }
        assert_eq!(fast, plain);
    }
    use crate::analytic::dimensionless::DimensionlessMap;
    use crate::scenario::Scenario;

    /// The general path on two blocks against the two-block fast path, over whole runs of both
    /// terminal states and of per-block overrides: the heights agree to 1e-9 of FT/kN at every
    /// decade (the fast path sums in another order; the bits differ, the values do not).
    #[test]
    fn on_two_blocks_the_general_path_reproduces_the_two_block_map_over_a_whole_run() {
        let mut mixed = Scenario::table1();
        mixed.blocks[0].normal_stiffness_n_per_mm = Some(120.0);
        mixed.blocks[1].lateral_stiffness_n_per_mm = Some(12.0);
        mixed.blocks[0].wear_rate_mm3_per_n_mm = Some(1.1e-5);
        mixed.blocks[1].height_offset_mm = 0.002;
        let mut steady = Scenario::table1();
        (steady.blocks[0].friction, steady.blocks[1].friction) = (0.30, 0.40);
        let mut constrained = Scenario::table1();
        constrained.blocks[1].constrained = true;
        for (name, s) in [
            ("table1", Scenario::table1()),
            ("steady", steady),
            ("mixed", mixed),
            ("constrained", constrained),
        ] {
            let p = s.params();
            let (array, pair) = (BlockArray::of_pair(&p), DimensionlessMap::new(&p));
            let (mut general, mut fast) = (array.start(), pair.start());
            for decade in 1..=5 {
                let cycle = 10u64.pow(decade);
                array.run_to(&mut general, cycle);
                pair.run_to(&mut fast, cycle);
                let h = array.dimensionless_heights(&general);
                for (i, (general, fast)) in h.iter().zip(fast.heights()).enumerate() {
                    assert!(
                        (general - fast).abs() <= 1e-9 * (1.0 + fast.abs()),
                        "{name}, cycle {cycle}, block {i}: {general} vs {fast}"
                    );
                }
            }
        }
    }
}
