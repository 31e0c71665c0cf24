//! Closed forms of N blocks on the rigid platen with uncoupled slip (COUPLINGS.md, "Terminal
//! states" and "Stability"), derived in docs/couplings.md.
//!
//! Block i wears g_i(F) = (K_i / A) F (L - mu_i F / kL_i) per cycle under load F: a parabola rising
//! to its top g*_i at F*_i = kL_i L / (2 mu_i) and falling to zero where the block sticks,
//! F = kL_i L / mu_i. A steady state is a load split with every g_i equal (to c) and sum F_i = FT.
//! On the rising branch each F_i(c) grows with c, so a split with every block on it is unique
//! when it exists, and it attracts: the rates below are then all negative. With every block on
//! the falling branch the split may exist too (identical blocks above the criterion sit on it,
//! at FT/N) and repels. Splits that mix the branches are not sought: where neither exists the
//! closed forms say so.
//!
//! Stability: with every block in contact, FN = kN (z - w) and sum FN = FT give
//! dFN/dw = -(diag(kN) - kN kN^T / sum kN) =: -P, so the heights' perturbations grow by the
//! Jacobian J = -diag(g'_i) P per cycle. P 1 = 0: moving every height together is neutral; the
//! other N - 1 eigenvalues are the growth rates. For N identical blocks at FT/N they are all
//! -kN (K/A)(L - 2 mu FT/(N kL)), COUPLINGS.md's formula (tested).

use super::BlockArray;
use nalgebra::DMatrix;

/// Which branch of g_i every block's load sits on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    /// Below F*_i: the split attracts.
    Rising,
    /// Above F*_i: the split repels.
    Falling,
}

/// A split where every block wears alike.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadySplit {
    pub load_n: Vec<f64>,
    /// c [mm per cycle], every block's wear.
    pub wear_mm_per_cycle: f64,
    pub branch: Branch,
    /// The N - 1 growth rates of the non-uniform perturbations, per cycle, largest first (the
    /// real parts where they are complex).
    pub growth_rates_per_cycle: Vec<f64>,
}

/// Why the closed forms have nothing to say for an array.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoClosedForm {
    /// Only the rigid platen with uncoupled slip is covered.
    Coupling,
    /// A constrained block, or one that never wears (K = 0) or needs no traction (mu = 0).
    SpecialBlock,
    /// No split with every block on one branch balances FT.
    NoSingleBranchSplit,
}

/// The steady split on the rising branch if it exists, else on the falling branch.
pub fn steady_split(array: &BlockArray) -> Result<SteadySplit, NoClosedForm> {
    if !array.is_rigid_and_uncoupled() {
        return Err(NoClosedForm::Coupling);
    }
    if array.blocks.iter().any(|b| b.constrained || b.wear_rate_mm3_per_n_mm <= 0.0 || b.friction <= 0.0) {
        return Err(NoClosedForm::SpecialBlock);
    }
    let (l, area) = (array.stroke_mm, array.contact_area_mm2);
    // g*_i = (K_i / A) kL_i L^2 / (4 mu_i): every branch is defined for c up to the least of them.
    let c_top = array
        .blocks
        .iter()
        .map(|b| b.wear_rate_mm3_per_n_mm * b.lateral_stiffness_n_per_mm * l * l / (4.0 * b.friction * area))
        .fold(f64::INFINITY, f64::min);
    let load_at = |branch: Branch, c: f64| -> Vec<f64> {
        array
            .blocks
            .iter()
            .map(|b| {
                let (k, mu, kl) = (b.wear_rate_mm3_per_n_mm, b.friction, b.lateral_stiffness_n_per_mm);
                let root = (l * l - 4.0 * mu * c * area / (k * kl)).max(0.0).sqrt();
                let sign = if branch == Branch::Rising { -1.0 } else { 1.0 };
                kl / (2.0 * mu) * (l + sign * root)
            })
            .collect()
    };
    let excess = |branch: Branch, c: f64| load_at(branch, c).iter().sum::<f64>() - array.total_load_n;
    for branch in [Branch::Rising, Branch::Falling] {
        let (low, high) = (excess(branch, 0.0), excess(branch, c_top));
        if low.signum() == high.signum() && low != 0.0 && high != 0.0 {
            continue;
        }
        // Bisection on c: the excess is monotone along one branch.
        let (mut lo, mut hi) = (0.0, c_top);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if (excess(branch, mid) > 0.0) == (low > 0.0) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let c = 0.5 * (lo + hi);
        let load_n = load_at(branch, c);
        let growth_rates_per_cycle = growth_rates(array, &load_n);
        return Ok(SteadySplit { load_n, wear_mm_per_cycle: c, branch, growth_rates_per_cycle });
    }
    Err(NoClosedForm::NoSingleBranchSplit)
}

/// The eigen-solver's sweeps per block before it gives up: a Schur decomposition of a matrix this
/// small converges in a few sweeps per eigenvalue; without a limit a degenerate Jacobian (found
/// by the fuzz test) never returns.
const SCHUR_SWEEPS_PER_BLOCK: usize = 100;

/// The N - 1 non-neutral eigenvalues of J = -diag(g'_i) P at the loads `load_n`, largest first;
/// empty when J is not finite or its eigenvalues do not converge.
pub fn growth_rates(array: &BlockArray, load_n: &[f64]) -> Vec<f64> {
    let n = array.len();
    let (l, area) = (array.stroke_mm, array.contact_area_mm2);
    let kn: Vec<f64> = array.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).collect();
    let total: f64 = kn.iter().sum();
    let slope: Vec<f64> = array
        .blocks
        .iter()
        .zip(load_n)
        .map(|(b, &f)| {
            b.wear_rate_mm3_per_n_mm / area * (l - 2.0 * b.friction * f / b.lateral_stiffness_n_per_mm)
        })
        .collect();
    let jacobian = DMatrix::from_fn(n, n, |i, j| {
        let p = if i == j { kn[i] } else { 0.0 } - kn[i] * kn[j] / total;
        -slope[i] * p
    });
    if jacobian.iter().any(|x| !x.is_finite()) {
        return Vec::new();
    }
    let Some(schur) = jacobian.try_schur(f64::EPSILON, SCHUR_SWEEPS_PER_BLOCK * n) else {
        return Vec::new();
    };
    let mut rates: Vec<f64> = schur.complex_eigenvalues().iter().map(|e| e.re).collect();
    // The neutral mode (every height moved together) is the eigenvalue 0.
    let neutral =
        (0..rates.len()).min_by(|&a, &b| rates[a].abs().total_cmp(&rates[b].abs())).expect("N >= 1");
    rates.remove(neutral);
    rates.sort_by(|a, b| b.total_cmp(a));
    rates
}

/// The largest set of blocks that can all stick while carrying the whole load: each needs
/// mu_i FN_i >= kL_i L, so the set C can if sum_C kL_i L / mu_i <= FT; the most blocks fit when
/// taken in order of that need. Indices in list order.
pub fn largest_sticking_set(array: &BlockArray) -> Vec<usize> {
    let need = |i: usize| {
        let b = &array.blocks[i];
        b.lateral_stiffness_n_per_mm * array.stroke_mm / b.friction
    };
    let mut order: Vec<usize> = (0..array.len()).filter(|&i| array.blocks[i].friction > 0.0).collect();
    order.sort_by(|&a, &b| need(a).total_cmp(&need(b)));
    let mut total = 0.0;
    let mut set: Vec<usize> = order
        .into_iter()
        .take_while(|&i| {
            total += need(i);
            total <= array.total_load_n
        })
        .collect();
    set.sort_unstable();
    set
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::array::default_positions_mm;
    use crate::analytic::terminal;
    use crate::outcome::Regime;
    use crate::scenario::{BlockParams, Scenario};

    fn identical(blocks: usize, friction: f64, total_load_n: f64) -> BlockArray {
        let p = Scenario::table1().params();
        let mut array = BlockArray::of_pair(&p);
        array.total_load_n = total_load_n;
        array.blocks = vec![BlockParams { friction, ..p.blocks[0] }; blocks];
        array.positions_mm = default_positions_mm(blocks, p.contact_area_mm2);
        array
    }

    #[test]
    fn identical_blocks_split_evenly_with_the_couplings_md_growth_rate() {
        for (n, mu, ft) in [(2, 0.4, 1000.0), (4, 0.9, 1600.0), (8, 0.5, 1600.0), (16, 0.95, 1600.0)] {
            let array = identical(n, mu, ft);
            let split = steady_split(&array).unwrap();
            for f in &split.load_n {
                assert!((f - ft / n as f64).abs() < 1e-9 * ft, "{n} blocks: {:?}", split.load_n);
            }
            // lambda = -(kN K / A)(L - 2 mu FT / (N kL)), N - 1 times.
            let lambda = -(100.0 * 1e-5 / 100.0) * (50.0 - 2.0 * mu * ft / (n as f64 * 10.0));
            assert_eq!(split.growth_rates_per_cycle.len(), n - 1);
            for r in &split.growth_rates_per_cycle {
                assert!((r - lambda).abs() <= 1e-9 * lambda.abs(), "{n} blocks: {r} vs {lambda}");
            }
            let unstable = mu * ft / n as f64 > 10.0 * 50.0 / 2.0;
            assert_eq!(split.branch == Branch::Falling, unstable, "{n} blocks, mu {mu}");
        }
    }

    #[test]
    fn a_rising_split_of_two_blocks_is_the_two_block_steady_state() {
        let mut s = Scenario::table1();
        (s.blocks[0].friction, s.blocks[1].friction) = (0.30, 0.40);
        let p = s.params();
        let split = steady_split(&BlockArray::of_pair(&p)).unwrap();
        let pair = terminal::terminal_state(&p);
        assert_eq!((split.branch, pair.regime), (Branch::Rising, Regime::SteadyWear));
        assert!(
            (split.load_n[0] / 1000.0 - pair.load_fraction_a).abs() < 1e-9,
            "{:?} vs {pair:?}",
            split.load_n
        );
        assert!(split.growth_rates_per_cycle[0] < 0.0);
    }

    #[test]
    fn the_sticking_bound_of_couplings_md_and_its_four_block_example() {
        // FT = 1600 N, kL 10, L 50, mu 0.90 .. 0.96: mean mu 0.93, 0.93 * 1600 / 500 = 2.98.
        let mut array = identical(4, 0.9, 1600.0);
        for (b, mu) in array.blocks.iter_mut().zip([0.90, 0.92, 0.94, 0.96]) {
            b.friction = mu;
        }
        // COUPLINGS.md reads "two" off the identical-block bound with the mean mu (2.98); the exact
        // rule sums each block's need, kL L / mu_i: 520.8 + 531.9 + 543.5 = 1596.2 N <= 1600 N, so
        // three can stick together (docs/couplings.md).
        assert_eq!(largest_sticking_set(&array), [1, 2, 3], "the three with the most traction");
        // Identical blocks: |C| <= mu FT / (kL L).
        for (n, mu, ft, fits) in [(8, 0.9, 1600.0, 2), (16, 0.95, 5000.0, 9), (4, 0.5, 200.0, 0)] {
            assert_eq!(largest_sticking_set(&identical(n, mu, ft)).len(), fits, "{n} blocks mu {mu} FT {ft}");
        }
    }
}
