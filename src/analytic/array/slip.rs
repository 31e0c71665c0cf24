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

/// The event-driven stroke of a chain, O(log N) per event: only the run of slipping blocks that an
/// event merges changes, and only the two sticking blocks beside it see different neighbours.
/// Each run keeps its two end positions as affine functions of its two boundary positions
/// ([`RunEnds`]), so a merge is O(1); the next event comes off a heap of each sticking block's
/// limit crossing (ties to the first in list order). The positions at the end of the stroke are
/// solved once, run by run. (Re-solving every run and rescanning every block at each event, as
/// this did before, cost O(N^2) a stroke: 90 s for 1e6 cycles of 64 chained pads.)
fn chain(array: &BlockArray, load_n: &[f64], kc: f64) -> Vec<f64> {
    let n = array.len();
    let mut stroke = ChainStroke {
        array,
        kc,
        limit: array.blocks.iter().zip(load_n).map(|(b, &f)| b.friction * f).collect(),
        slipping: vec![false; n],
        ends: vec![RunEnds::default(); n],
        first_of: (0..n).collect(),
        last_of: (0..n).collect(),
        crossing: vec![f64::INFINITY; n],
        events: std::collections::BinaryHeap::new(),
    };
    for i in 0..n {
        stroke.schedule(i, 0.0);
    }
    while let Some(std::cmp::Reverse((bits, m))) = stroke.events.pop() {
        let at = f64::from_bits(bits);
        if !stroke.slipping[m] && at == stroke.crossing[m] {
            stroke.slip(m, at);
        } // else superseded by a later schedule, or already slipping
    }
    let length = array.stroke_mm;
    let (a, b) = slipping_positions(array, &stroke.limit, &stroke.slipping, kc);
    (0..n)
        .map(|i| if stroke.slipping[i] { (length - (a[i] + b[i] * length)).max(0.0) } else { 0.0 })
        .collect()
}

/// One chained stroke in progress.
struct ChainStroke<'a> {
    array: &'a BlockArray,
    kc: f64,
    /// mu_i FN_i.
    limit: Vec<f64>,
    slipping: Vec<bool>,
    /// Indexed by a run's first block: its ends.
    ends: Vec<RunEnds>,
    /// A run's first block, from its last (valid at runs' ends only), and its last from its first.
    first_of: Vec<usize>,
    last_of: Vec<usize>,
    /// Each sticking block's latest scheduled crossing of its limit.
    crossing: Vec<f64>,
    /// (s as bits, block): non-negative doubles order as their bits; the index breaks ties.
    events: std::collections::BinaryHeap<std::cmp::Reverse<(u64, usize)>>,
}

impl ChainStroke<'_> {
    /// A slipping block's position along the stroke, u = a + b s, from its run's ends (a run's
    /// boundaries are sticking blocks, which move with the slider, or the chain's ends).
    fn position(&self, j: usize) -> (f64, f64) {
        let first = self.first_of[j];
        let e = if j == first { self.ends[first].first } else { self.ends[first].last };
        (e[0], e[1] + e[2])
    }

    /// Schedules sticking block `i`'s limit crossing, from slider position `s` on.
    fn schedule(&mut self, i: usize, s: f64) {
        if self.slipping[i] || self.array.blocks[i].constrained {
            return;
        }
        // f_i(s) = kL s + kc sum_j (s - u_j(s)), linear: alpha + beta s.
        let (mut alpha, mut beta) = (0.0, self.array.blocks[i].lateral_stiffness_n_per_mm);
        for j in neighbours(i, self.array.len()) {
            let (aj, bj) = if self.slipping[j] { self.position(j) } else { (0.0, 1.0) };
            alpha -= self.kc * aj;
            beta += self.kc * (1.0 - bj);
        }
        // The s where it reaches its limit (at once if it is already there).
        let at = if alpha + beta * s >= self.limit[i] { s } else { (self.limit[i] - alpha) / beta };
        self.crossing[i] = at;
        if at < self.array.stroke_mm {
            self.events.push(std::cmp::Reverse((at.to_bits(), i)));
        }
    }

    /// Block `m` starts to slip at slider position `s`: it joins the runs beside it, and the
    /// sticking blocks just outside the joined run are scheduled again.
    fn slip(&mut self, m: usize, s: f64) {
        let n = self.array.len();
        self.slipping[m] = true;
        let (left, right) = ((m > 0).then(|| m - 1), (m + 1 < n).then_some(m + 1));
        let run_left = left.filter(|&j| self.slipping[j]).map(|j| self.first_of[j]);
        let run_right = right.filter(|&j| self.slipping[j]);
        let joined = RunEnds::join(
            run_left.map(|f| self.ends[f]),
            run_right.map(|f| self.ends[f]),
            (left.is_some(), right.is_some()),
            self.array.blocks[m].lateral_stiffness_n_per_mm,
            self.limit[m],
            self.kc,
        );
        let first = run_left.unwrap_or(m);
        let last = run_right.map_or(m, |f| self.last_of[f]);
        self.ends[first] = joined;
        (self.last_of[first], self.first_of[last]) = (last, first);
        for j in [first.checked_sub(1), (last + 1 < n).then_some(last + 1)].into_iter().flatten() {
            self.schedule(j, s);
        }
    }
}

/// A run of slipping blocks: its first and last block's positions as c0 + c1 B_first + c2 B_last,
/// with B_first and B_last the positions of the blocks just outside it (a coefficient is 0 where
/// the chain ends).
#[derive(Debug, Clone, Copy, Default)]
struct RunEnds {
    first: [f64; 3],
    last: [f64; 3],
}

impl RunEnds {
    /// The run made when block `m` (lateral stiffness `kl`, friction limit `limit`) starts to
    /// slip, joining the runs ending just before it and starting just after it, if any.
    /// `has_neighbours`: whether blocks exist on its left and right. Block m's equilibrium,
    /// (kL + kc deg) u_m - kc u_left - kc u_right = limit, with each neighbour's position an
    /// affine function of its run's outer boundary and u_m (or the neighbour itself a boundary),
    /// gives u_m as an affine function of the new run's two boundaries; the new ends follow.
    fn join(
        left: Option<RunEnds>,
        right: Option<RunEnds>,
        (has_left, has_right): (bool, bool),
        kl: f64,
        limit: f64,
        kc: f64,
    ) -> RunEnds {
        // u_left = l0 + l1 B_first + l2 u_m; u_right = r0 + r1 u_m + r2 B_last.
        let neighbour =
            |run: Option<RunEnds>, exists: bool, inner: fn(&RunEnds) -> [f64; 3], boundary: usize| {
                match run {
                    Some(run) => inner(&run),
                    None if exists => {
                        let mut e = [0.0; 3];
                        e[boundary] = 1.0; // the neighbour sticks: it is the boundary
                        e
                    }
                    None => [0.0; 3],
                }
            };
        let l = neighbour(left, has_left, |r| r.last, 1);
        let r = neighbour(right, has_right, |r| r.first, 2);
        let degree = f64::from(u8::from(has_left) + u8::from(has_right));
        let diagonal = kl + kc * degree - kc * l[2] - kc * r[1];
        let um = [(limit + kc * (l[0] + r[0])) / diagonal, kc * l[1] / diagonal, kc * r[2] / diagonal];
        // An end of a joined run, e0 + e1 B_outer + e2 u_m (left run) or e0 + e1 u_m + e2 B_outer.
        let through_m = |e: [f64; 3], m_at: usize| -> [f64; 3] {
            let (direct, outer) = if m_at == 2 { (e[2], 1) } else { (e[1], 2) };
            let mut out = [e[0] + direct * um[0], direct * um[1], direct * um[2]];
            out[outer] += e[outer];
            out
        };
        RunEnds {
            first: left.map_or(um, |run| through_m(run.first, 2)),
            last: right.map_or(um, |run| through_m(run.last, 1)),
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

    /// The stroke solved as before: every run re-solved and every sticking block rescanned at each
    /// event, O(N^2) a stroke. The reference the event-heap solve is checked against.
    fn chain_by_full_solves(array: &BlockArray, load_n: &[f64], kc: f64) -> Vec<f64> {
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

    proptest::proptest! {
        /// Chains of 1 to 40 blocks with random frictions, loads, stiffnesses and held blocks:
        /// the event-heap solve gives the full solves' slips.
        #[test]
        fn the_event_heap_solve_gives_the_full_solves_slips(
            blocks in proptest::collection::vec((0.05f64..1.2, 0.0f64..900.0, 2.0f64..30.0, proptest::bool::weighted(0.1)), 1..40),
            kc in 0.01f64..200.0,
        ) {
            let mut a = array(&blocks.iter().map(|b| b.0).collect::<Vec<_>>(), Some(kc));
            for (block, b) in a.blocks.iter_mut().zip(&blocks) {
                (block.lateral_stiffness_n_per_mm, block.constrained) = (b.2, b.3);
            }
            let loads: Vec<f64> = blocks.iter().map(|b| b.1).collect();
            let (fast, reference) = (chain(&a, &loads, kc), chain_by_full_solves(&a, &loads, kc));
            for (f, r) in fast.iter().zip(&reference) {
                proptest::prop_assert!((f - r).abs() <= 1e-9 * a.stroke_mm, "{fast:?} against {reference:?}");
            }
        }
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
