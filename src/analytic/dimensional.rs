//! The per-cycle model in physical units (paper Eqs. 1–5), with per-block parameters and the
//! physical clamps: a load lies in [0, FT], a spring cannot deflect more than the stroke.

use crate::scenario::{Params, Side};

/// What happens in one stroke that starts from given worn heights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// FN per block [N] (Eq. 5).
    pub load_n: [f64; 2],
    /// S per block [mm] (Eqs. 1–2).
    pub slip_mm: [f64; 2],
    /// dh per block [mm] (Eq. 3).
    pub wear_mm: [f64; 2],
}

/// Eq. 5 generalised to per-block kN and initial height offsets: the rigid platen compresses
/// block i's normal spring by c - h_i + o_i; the two spring forces add up to FT. A block whose
/// spring would be in tension has lifted off and carries nothing.
pub fn load_split_n(p: &Params, worn_mm: [f64; 2]) -> [f64; 2] {
    let [a, b] = &p.blocks;
    let effective_a = worn_mm[0] - a.height_offset_mm;
    let effective_b = worn_mm[1] - b.height_offset_mm;
    let (ka, kb) = (a.normal_stiffness_n_per_mm, b.normal_stiffness_n_per_mm);
    let load_a = ka * (p.total_load_n + kb * (effective_b - effective_a)) / (ka + kb);
    let load_a = load_a.clamp(0.0, p.total_load_n);
    [load_a, p.total_load_n - load_a]
}

/// Eqs. 1–5 for both blocks: the load split of the worn heights, then [`stroke_at_loads`].
pub fn stroke(p: &Params, worn_mm: [f64; 2]) -> Stroke {
    stroke_at_loads(p, load_split_n(p, worn_mm))
}

/// Eqs. 1–3 for both blocks at given loads. A constrained block neither slips nor wears.
pub fn stroke_at_loads(p: &Params, load_n: [f64; 2]) -> Stroke {
    let mut slip_mm = [0.0; 2];
    let mut wear_mm = [0.0; 2];
    for side in Side::BOTH {
        let i = side.index();
        let block = p.block(side);
        if block.constrained {
            continue;
        }
        let deflection_mm = (block.friction * load_n[i] / block.lateral_stiffness_n_per_mm).min(p.stroke_mm);
        slip_mm[i] = p.stroke_mm - deflection_mm;
        wear_mm[i] = block.wear_rate_mm3_per_n_mm * load_n[i] * slip_mm[i] / p.contact_area_mm2;
    }
    Stroke { load_n, slip_mm, wear_mm }
}

/// Worn heights after `cycles` strokes from unworn blocks (Eq. 4: cycle i uses heights i-1).
pub fn iterate(p: &Params, cycles: u64) -> [f64; 2] {
    let mut worn_mm = [0.0; 2];
    for _ in 0..cycles {
        let s = stroke(p, worn_mm);
        worn_mm[0] += s.wear_mm[0];
        worn_mm[1] += s.wear_mm[1];
    }
    worn_mm
}
