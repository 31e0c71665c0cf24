//! On the criterion (docs/errata.md, "On the criterion"): where the terminal state's linear rate
//! vanishes, the approach to it is algebraic, not geometric.
//!
//! The height difference obeys dy/dn = g(y) (Eq. 12 as a map), with g(y*) = 0 at the terminal
//! state y*. Off the criterion g'(y*) < 0 and the distance eps = |y - y*| falls geometrically,
//! by (1 + g') per cycle. On it g'(y*) = 0: the pair's criterion mu_b FT = kL L with equal wear
//! rates gives w_b - w_a = -(K/A)(mu_b - mu_a) FN_a^2 / kL, the imbalance is quadratic in the
//! distance, and with g(y) = (g''/2)(y - y*)^2
//!
//!   eps(n) = eps0 / (1 + G eps0 n),  G = |g''| / 2,
//!
//! exactly, in the continuous approximation, where the whole approach lies on one piece of the
//! map (no clamp changes on the way; g is then a quadratic). For Table 1's rig with mu_b = 0.50,
//! dmu = 0.05: FN_a = FT f, f(n) = 1 / (1/f0 + c n), c = kN K dmu FT / (2 kL A) = 2.5e-5 per cycle,
//! so f = 1.0e-4 after 4.0e8 cycles; in y = 1 - 2f, G = c / 2 and eps0 = 1.
//! The time constant (63.2 % of the change) follows from eps = eps0 / e: n = (e - 1) / (G eps0).

use crate::analytic::dimensionless::DimensionlessMap;
use crate::analytic::terminal::TerminalState;

/// The linear rate g'(y*) counts as zero when it is at most this fraction of the terms it is
/// summed from (|c1| + |2 c2 y*|, each of the order of the wear potential Xs): inputs rounded to
/// f64 (0.45 + 10 x 0.005 for 0.5) leave a few ulps, 1e-16; a linear rate of 1e-10 Xs would need
/// 1e10 / Xs cycles (2e13 for Table 1) to act, far beyond any run the map makes.
pub const CRITICAL_RELATIVE_RATE: f64 = 1e-10;

/// The algebraic approach of a pair on the criterion: |y - y*| = eps0 / (1 + G eps0 n).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlgebraicLaw {
    /// y* = H_a - H_b at the terminal state.
    pub terminal_height_difference: f64,
    /// eps0 = |y(0) - y*|.
    pub initial_distance: f64,
    /// G [per cycle, per unit of dH].
    pub rate_per_cycle: f64,
}

impl AlgebraicLaw {
    /// |y - y*| after `cycles` cycles.
    pub fn distance(&self, cycles: f64) -> f64 {
        self.initial_distance / (1.0 + self.rate_per_cycle * self.initial_distance * cycles)
    }

    /// Cycles to 63.2 % of the change: eps = eps0 / e.
    pub fn time_constant_cycles(&self) -> f64 {
        (1f64.exp() - 1.0) / (self.rate_per_cycle * self.initial_distance)
    }

    /// Cycles for the distance to fall from `from` to `to`.
    pub fn cycles_between(&self, from: f64, to: f64) -> f64 {
        (1.0 / to - 1.0 / from) / self.rate_per_cycle
    }
}

/// The law, when the pair's terminal state (reached from unworn blocks, y = 0) is on the
/// criterion and the whole approach lies on one piece of the map; `None` otherwise.
pub fn algebraic_law(map: &DimensionlessMap, terminal: &TerminalState) -> Option<AlgebraicLaw> {
    let target = terminal.height_difference;
    let start = 0.0;
    // One piece from the start to (just short of) the terminal state.
    let (at_start, near_end) = (map.cycle_at(start), map.cycle_at(target + 1e-9 * (start - target)));
    if at_start != near_end || target == start {
        return None;
    }
    let increment = at_start.0;
    let linear = increment.slope(target);
    let scale = increment.c1.abs() + (2.0 * increment.c2 * target).abs();
    let curvature = 2.0 * increment.c2;
    // g = (g''/2)(y - y*)^2 has the sign of g'': y moves that way, so it nears y* only when y*
    // lies on that side of the start.
    let approached = curvature * (target - start) > 0.0;
    (linear.abs() <= CRITICAL_RELATIVE_RATE * scale && approached).then(|| AlgebraicLaw {
        terminal_height_difference: target,
        initial_distance: (target - start).abs(),
        rate_per_cycle: 0.5 * curvature.abs(),
    })
}
