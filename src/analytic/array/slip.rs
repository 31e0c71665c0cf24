//! How far each block slips in one stroke (COUPLINGS.md, coupling 3), given its load.
//!
//! Uncoupled blocks: S_i = clamp(L - mu_i FN_i / kL_i, 0, L) (Eqs. 1-2). A lateral chain (springs
//! k_c between neighbours in list order) is quasi-static along the stroke s in [0, L]: a sticking
//! block moves with the slider (u_i = s) while the friction it needs,
//! f_i = kL_i u_i + k_c sum_j (u_i - u_j), stays within mu_i FN_i; a slipping block sits where
//! kL_i u_i + k_c sum_j (u_i - u_j) = mu_i FN_i. Between events all of it is linear in s.
//!
//! Derived (docs/couplings.md): for the slipping set P, K_PP u_P = mu F_P + k_c A_PT s, where K_PP
//! is an M-matrix with K_PP 1 = kL_P + k_c A_PT 1, so du_P/ds = 1 - K_PP^-1 kL_P lies in [0, 1): a
//! slipping block never catches up with the slider again, and a sticking block's needed friction
//! only grows (df/ds = kL + k_c sum (1 - du_j/ds) > 0). So each block changes state at most once:
//! at most N events a stroke. A constrained block is held to the slider for the whole stroke.

use super::BlockArray;

/// S_i [mm] for loads FN_i [N].
pub fn slips(array: &BlockArray, load_n: &[f64]) -> Vec<f64> {
    match array.chain_stiffness_n_per_mm {
        Some(kc) if kc > 0.0 => chain(array, load_n, kc),
        _ => array
            .blocks
            .iter()
            .zip(load_n)
            .map(|(b, &load)| {
                if b.constrained {
                    0.0
                } else {
                    (array.stroke_mm - b.friction * load / b.lateral_stiffness_n_per_mm)
                        .clamp(0.0, array.stroke_mm)
                }
            })
            .collect(),
    }
}

/// The event-driven stroke of a chain.
fn chain(array: &BlockArray, load_n: &[f64], kc: f64) -> Vec<f64> {
    let n = array.len();
    let stroke = array.stroke_mm;
    let limit: Vec<f64> = array.blocks.iter().zip(load_n).map(|(b, &f)| b.friction * f).collect();
    let held: Vec<bool> = array.blocks.iter().map(|b| b.constrained).collect();
    let mut slipping = vec![false; n];
    let mut s = 0.0;
    loop {
        // The slipping blocks' positions as u = a + b s, and each sticking block's needed friction
        // as alpha + beta s.
        let (a, b) = slipping_positions(array, &limit, &slipping, kc);
        let position = |i: usize, s: f64| if slipping[i] { a[i] + b[i] * s } else { s };
        let mut next: Option<(f64, usize)> = None;
        for i in (0..n).filter(|&i| !slipping[i] && !held[i]) {
            let kl = array.blocks[i].lateral_stiffness_n_per_mm;
            // f_i(s) = kL s + kc sum_j (s - u_j(s)), linear: alpha + beta s.
            let (mut alpha, mut beta) = (0.0, kl);
            for j in neighbours(i, n) {
                let (aj, bj) = if slipping[j] { (a[j], b[j]) } else { (0.0, 1.0) };
                alpha -= kc * aj;
                beta += kc * (1.0 - bj);
            }
            // The s where it reaches its limit (at once if it is already there).
            let at = if alpha + beta * s >= limit[i] { s } else { (limit[i] - alpha) / beta };
            if at < stroke && next.is_none_or(|(best, _)| at < best) {
                next = Some((at, i));
            }
        }
        match next {
            Some((at, i)) => {
                s = at;
                slipping[i] = true;
            }
            None => return (0..n).map(|i| (stroke - position(i, stroke)).max(0.0)).collect(),
        }
    }
}

fn neighbours(i: usize, n: usize) -> impl Iterator<Item = usize> {
    [i.checked_sub(1), (i + 1 < n).then_some(i + 1)].into_iter().flatten()
}

/// For the slipping blocks, u_i = a_i + b_i s: the tridiagonal system
/// (kL_i + kc deg_i) u_i - kc sum_{j slipping} u_j = mu_i FN_i + kc (sticking neighbours) s,
/// solved for the constant part and the part per unit s (Thomas algorithm over the chain, the
/// sticking blocks fixed).
fn slipping_positions(array: &BlockArray, limit: &[f64], slipping: &[bool], kc: f64) -> (Vec<f64>, Vec<f64>) {
    let n = array.len();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    // Each maximal run of slipping blocks is its own tridiagonal system.
    let mut start = 0;
    while start < n {
        if !slipping[start] {
            start += 1;
            continue;
        }
        let end = (start..n).find(|&i| !slipping[i]).unwrap_or(n);
        let m = end - start;
        let (mut diag, mut rhs_a, mut rhs_b) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        for (r, i) in (start..end).enumerate() {
            diag[r] = array.blocks[i].lateral_stiffness_n_per_mm + kc * neighbours(i, n).count() as f64;
            rhs_a[r] = limit[i];
            rhs_b[r] = kc * neighbours(i, n).filter(|&j| !slipping[j]).count() as f64;
        }
        // Off-diagonals are all -kc.
        let solve = |rhs: &[f64]| -> Vec<f64> {
            let (mut c, mut d) = (vec![0.0; m], vec![0.0; m]);
            for r in 0..m {
                let denominator = diag[r] + if r > 0 { kc * c[r - 1] } else { 0.0 };
                c[r] = -kc / denominator;
                d[r] = (rhs[r] + if r > 0 { kc * d[r - 1] } else { 0.0 }) / denominator;
            }
            let mut x = vec![0.0; m];
            for r in (0..m).rev() {
                x[r] = d[r] - c[r] * x.get(r + 1).copied().unwrap_or(0.0);
            }
            x
        };
        let (xa, xb) = (solve(&rhs_a), solve(&rhs_b));
        for r in 0..m {
            (a[start + r], b[start + r]) = (xa[r], xb[r]);
        }
        start = end;
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::array::{default_positions_mm, Platen};
    use crate::scenario::Scenario;

    fn array(frictions: &[f64], chain: Option<f64>) -> BlockArray {
        let p = Scenario::table1().params();
        let mut array = BlockArray::of_pair(&p);
        array.blocks = frictions
            .iter()
            .map(|&mu| crate::scenario::BlockParams { friction: mu, ..p.blocks[0] })
            .collect();
        array.positions_mm = default_positions_mm(frictions.len(), p.contact_area_mm2);
        (array.platen, array.chain_stiffness_n_per_mm) = (Platen::Rigid, chain);
        array
    }

    #[test]
    fn a_weak_chain_slips_as_uncoupled_blocks_and_a_stiff_one_as_one_lumped_block() {
        let loads = [250.0, 400.0, 100.0, 600.0];
        let mu = [0.9, 0.5, 0.7, 0.95];
        let uncoupled = slips(&array(&mu, None), &loads);
        let weak = slips(&array(&mu, Some(1e-9)), &loads);
        for i in 0..4 {
            assert!((weak[i] - uncoupled[i]).abs() < 1e-6, "{weak:?} vs {uncoupled:?}");
        }
        // A stiff chain moves as one block of friction sum mu FN and stiffness sum kL = 40 N/mm:
        // sum mu FN = 225 + 200 + 70 + 570 = 1065 N, so it sticks until 26.6 mm and slips the rest.
        let stiff = slips(&array(&mu, Some(1e9)), &loads);
        for s in &stiff {
            assert!((s - (50.0 - 1065.0 / 40.0)).abs() < 1e-3, "{stiff:?}");
        }
    }

    #[test]
    fn a_chained_blocks_slip_lies_between_none_and_the_stroke_and_a_neighbour_drags_it() {
        // Block 1 alone would stick (mu FN = 0.95 * 600 = 570 N > kL L = 500 N); chained to
        // blocks that slip early, the chain pulls it back and it slips too.
        let loads = [100.0, 600.0, 100.0];
        let mu = [0.3, 0.95, 0.3];
        assert_eq!(slips(&array(&mu, None), &loads)[1], 0.0);
        let chained = slips(&array(&mu, Some(20.0)), &loads);
        assert!(chained.iter().all(|s| (0.0..=50.0).contains(s)), "{chained:?}");
        assert!(chained[1] > 0.0 && chained[1] < chained[0], "{chained:?}");
        assert!((chained[0] - chained[2]).abs() < 1e-12, "symmetric: {chained:?}");
    }
}
