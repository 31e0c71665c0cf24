//! Which terminal state a run reaches, and where (paper Sect. 2.3), rederived for per-block
//! parameters and any FT/(L kL).
//!
//! Steady wear needs equal wear per cycle (Eqs. 13–14, wear rates per block):
//! K_a FN_a S_a = K_b FN_b S_b. With f = FN_a/FT and S = L (1 - r f), r = mu FT/(kL L):
//!
//!   K_a f (1 - r_a f) = K_b (1 - f)(1 - r_b (1 - f)), that is
//!   (K_b r_b - K_a r_a) f^2 + (K_a + K_b - 2 K_b r_b) f + K_b (r_b - 1) = 0.
//!
//! For K_a = K_b and FT/(L kL) = 2 (r = 2 mu) this is dmu f^2 + (1 - 2 mu_b) f + (mu_b - 1/2) = 0;
//! the paper's Eq. 18 prints (2 mu_b - dmu) as the first coefficient (docs/errata.md).
//!
//! Which state is reached: the height difference obeys a one-dimensional autonomous map, so the
//! load fraction moves monotonically from its start f0, away from the block that wears more, and
//! stops at the first zero of the wear imbalance psi(f) = w_a(f) - w_b(f) it meets. That zero is a
//! root of the quadratic above (both blocks slip: steady wear if they still wear), or the end of
//! the range, f = 0 or 1, if the block left with all the load sticks under it (zero wear). Moving
//! towards f = 0 therefore ends in zero wear exactly when mu_b FT >= kL_b L (r_b >= 1) and no
//! steady root lies on the way; with the paper's FT/(L kL) = 2 that is mu_b >= 1/2 (Eq. 19).

use crate::analytic::dimensional::load_split_n;
use crate::outcome::Regime;
use crate::scenario::{Params, Side};

/// Where a run ends, as n goes to infinity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerminalState {
    pub regime: Regime,
    /// FN_a / FT.
    pub load_fraction_a: f64,
    /// H_a - H_b (Eq. 9, the rig's kN).
    pub height_difference: f64,
}

/// Terminal state from unworn blocks.
pub fn terminal_state(p: &Params) -> TerminalState {
    let start = initial_load_fraction_a(p);
    let imbalance = wear_weight(p, Side::A, start) - wear_weight(p, Side::B, 1.0 - start);
    let load_fraction_a = if imbalance > 0.0 {
        first_zero_moving_down(p, start)
    } else if imbalance < 0.0 {
        1.0 - first_zero_moving_down(&p.swapped(), 1.0 - start)
    } else {
        start
    };
    let still_wearing = wear_weight(p, Side::A, load_fraction_a) > 0.0;
    TerminalState {
        regime: if still_wearing { Regime::SteadyWear } else { Regime::ZeroWear },
        load_fraction_a,
        height_difference: height_difference_at(p, load_fraction_a),
    }
}

/// The steady-wear load fractions: the roots of the quadratic in the module docs, in [0, 1].
pub fn equal_wear_roots(p: &Params) -> Vec<f64> {
    let [ka, kb] = relative_wear_rates(p);
    let (ra, rb) = (p.traction_ratio(Side::A), p.traction_ratio(Side::B));
    quadratic_roots(kb * rb - ka * ra, ka + kb - 2.0 * kb * rb, kb * (rb - 1.0))
        .into_iter()
        .filter(|f| (0.0..=1.0).contains(f))
        .collect()
}

/// FN_a/FT before any wear (Eq. 5 with the initial height offsets).
pub fn initial_load_fraction_a(p: &Params) -> f64 {
    load_split_n(p, [0.0, 0.0])[0] / p.total_load_n
}

/// H_a - H_b at which block a carries the fraction f of the load (Eq. 5 solved for the heights):
/// y = kN/kN_b - kN f/kappa + kN (o_a - o_b)/FT, kappa = kN_a kN_b/(kN_a + kN_b).
pub fn height_difference_at(p: &Params, load_fraction_a: f64) -> f64 {
    let k = p.reference_normal_stiffness_n_per_mm;
    let offsets_mm = p.blocks[0].height_offset_mm - p.blocks[1].height_offset_mm;
    k / p.blocks[1].normal_stiffness_n_per_mm - k * load_fraction_a / p.load_transfer_stiffness_n_per_mm()
        + k * offsets_mm / p.total_load_n
}

/// K g max(0, 1 - r g) for a block carrying load fraction g: its wear per cycle up to the common
/// factor FT L / A. Zero for a constrained block.
fn wear_weight(p: &Params, side: Side, load_fraction: f64) -> f64 {
    let b = p.block(side);
    if b.constrained {
        return 0.0;
    }
    relative_wear_rates(p)[side.index()]
        * load_fraction
        * (1.0 - p.traction_ratio(side) * load_fraction).max(0.0)
}

/// K_a and K_b over the larger of the two. The terminal state depends only on their ratio, and
/// the absolute rates can be so small (1e-308 passes validation) that products of them underflow
/// and the quadratic's roots are lost; the ratio keeps every product near 1.
fn relative_wear_rates(p: &Params) -> [f64; 2] {
    let rates = p.blocks.map(|b| b.wear_rate_mm3_per_n_mm);
    let largest = rates[0].max(rates[1]);
    if largest > 0.0 {
        rates.map(|k| k / largest)
    } else {
        [0.0; 2]
    }
}

fn both_slip(p: &Params, f: f64) -> bool {
    // A sliver of slack so that a root exactly on a stick boundary is not lost to rounding.
    let slack = 1e-12;
    !p.blocks[0].constrained
        && !p.blocks[1].constrained
        && p.traction_ratio(Side::A) * f <= 1.0 + slack
        && p.traction_ratio(Side::B) * (1.0 - f) <= 1.0 + slack
}

/// Block a wears more at `start`, so its load fraction falls: the largest zero of psi below it.
fn first_zero_moving_down(p: &Params, start: f64) -> f64 {
    let b_sticks_under_all = wear_weight(p, Side::B, 1.0) == 0.0;
    equal_wear_roots(p)
        .into_iter()
        .filter(|&f| f < start && both_slip(p, f))
        .chain(b_sticks_under_all.then_some(0.0))
        .max_by(f64::total_cmp)
        .expect("psi > 0 at the start and psi <= 0 at f = 0, so a zero lies between")
}

/// Real roots of a x^2 + b x + c (a may be zero), by the cancellation-free formula.
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    if a == 0.0 {
        return if b == 0.0 { vec![] } else { vec![-c / b] };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return vec![];
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return vec![0.0];
    }
    vec![q / a, c / q]
}

#[cfg(test)]
mod tests {
    use super::quadratic_roots;

    fn sorted(mut roots: Vec<f64>) -> Vec<f64> {
        roots.sort_by(f64::total_cmp);
        roots
    }

    #[test]
    fn roots_of_a_quadratic_with_two_real_roots() {
        // (x - 2)(x + 3) = x^2 + x - 6
        assert_eq!(sorted(quadratic_roots(1.0, 1.0, -6.0)), [-3.0, 2.0]);
    }

    #[test]
    fn a_vanishing_leading_coefficient_leaves_the_linear_root() {
        assert_eq!(quadratic_roots(0.0, 2.0, -1.0), [0.5]);
        assert!(quadratic_roots(0.0, 0.0, 1.0).is_empty());
    }

    #[test]
    fn no_real_roots_gives_none_and_a_double_root_appears_twice() {
        assert!(quadratic_roots(1.0, 0.0, 1.0).is_empty());
        assert_eq!(quadratic_roots(1.0, -2.0, 1.0), [1.0, 1.0]);
    }

    #[test]
    fn the_small_root_is_accurate_where_the_textbook_formula_cancels() {
        // x^2 - 1e8 x + 1 = 0: roots 1e8 and 1e-8 (to 1e-16 relative); the textbook
        // (-b - sqrt(b^2 - 4ac)) / 2a loses every digit of the small one.
        let roots = sorted(quadratic_roots(1.0, -1e8, 1.0));
        assert!((roots[0] - 1e-8).abs() <= 1e-22, "{roots:?}");
        assert!((roots[1] - 1e8).abs() <= 1e-6, "{roots:?}");
    }
}
