//! One block constrained never to slip or wear (paper Sect. 2.4, Eqs. 20–24), generalised to
//! per-block parameters and initial offsets.
//!
//! The wearing block w carries FN_w = kappa (D* - D), with D its height difference over the other
//! block and D* the difference at which it lifts off. Its slip is S = L - mu_w FN_w / kL_w. With
//! the progress u = (D - D0)/(D* - D0) the continuous form of Eq. 3 (Eq. 20) becomes
//!
//!   du/dn = lambda (1 - u)(s + (1 - s) u),   lambda = K_w L kappa / A,   s = S_0 / L,
//!
//! whose solution from u = 0 is Eq. 23, u = (1 - E)/(1 + (1/s - 1) E), E = exp(-lambda n), and
//! u = 1 - 1/e is reached after Ns = ln((e - 1 + s)/s) / lambda cycles (Eq. 24). For equal blocks
//! kappa = kN/2, so lambda = Xs/2 and s = So* as printed. Both equations check out against the
//! derivation (tests/analytic.rs checks them against the iterated map).

use crate::analytic::terminal::{height_difference_at, initial_load_fraction_a};
use crate::scenario::{Params, Side};
use std::f64::consts::E;

/// The closed-form trajectory of the constrained case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstrainedSolution {
    pub wearing: Side,
    /// lambda [1/cycle].
    pub rate_per_cycle: f64,
    /// s = So*, the wearing block's first-stroke slip fraction (Eq. 11).
    pub initial_slip_fraction: f64,
    initial_load_fraction_a: f64,
    final_load_fraction_a: f64,
    final_height_difference: f64,
}

/// The solution when exactly one block is constrained and both start in contact; `None` otherwise.
pub fn solve(p: &Params) -> Option<ConstrainedSolution> {
    let wearing = match (p.blocks[0].constrained, p.blocks[1].constrained) {
        (false, true) => Side::A,
        (true, false) => Side::B,
        _ => return None,
    };
    let initial_load_fraction_a = initial_load_fraction_a(p);
    if initial_load_fraction_a <= 0.0 || initial_load_fraction_a >= 1.0 {
        return None;
    }
    let (initial_load_fraction_w, final_load_fraction_a) = match wearing {
        Side::A => (initial_load_fraction_a, 0.0),
        Side::B => (1.0 - initial_load_fraction_a, 1.0),
    };
    let block = p.block(wearing);
    Some(ConstrainedSolution {
        wearing,
        rate_per_cycle: block.wear_rate_mm3_per_n_mm * p.stroke_mm * p.load_transfer_stiffness_n_per_mm()
            / p.contact_area_mm2,
        initial_slip_fraction: 1.0 - p.traction_ratio(wearing) * initial_load_fraction_w,
        initial_load_fraction_a,
        final_load_fraction_a,
        final_height_difference: height_difference_at(p, final_load_fraction_a),
    })
}

impl ConstrainedSolution {
    /// Whether the wearing block slips at all: if it sticks on the first stroke nothing ever wears.
    fn wears(&self) -> bool {
        self.initial_slip_fraction > 0.0 && self.rate_per_cycle > 0.0
    }

    /// u(n) of Eq. 23: 0 at the start, 1 when the wearing block has lifted off.
    pub fn progress(&self, cycles: f64) -> f64 {
        if !self.wears() {
            return 0.0;
        }
        let e = (-self.rate_per_cycle * cycles).exp();
        (1.0 - e) / (1.0 + (1.0 / self.initial_slip_fraction - 1.0) * e)
    }

    /// H_a - H_b after n cycles (worn heights start equal, so it is the final value times u).
    pub fn height_difference(&self, cycles: f64) -> f64 {
        self.final_height_difference * self.progress(cycles)
    }

    /// FN_a / FT after n cycles (linear in the height difference).
    pub fn load_fraction_a(&self, cycles: f64) -> f64 {
        let u = self.progress(cycles);
        self.initial_load_fraction_a + (self.final_load_fraction_a - self.initial_load_fraction_a) * u
    }

    /// Ns of Eq. 24: cycles until u = 1 - 1/e; `None` when nothing wears.
    pub fn time_constant_cycles(&self) -> Option<f64> {
        let s = self.initial_slip_fraction;
        self.wears().then(|| ((E - 1.0 + s) / s).ln() / self.rate_per_cycle)
    }
}
