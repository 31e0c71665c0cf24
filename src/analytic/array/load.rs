//! How the platen's load FT splits over the blocks (COUPLINGS.md, couplings 1 and 2).
//!
//! Block i's normal spring is compressed by z + theta d_i - w_i, with w_i = h_i - o_i its worn
//! height less its offset, z the platen's position and theta its tilt; a spring in tension has
//! lifted off: FN_i = kN_i max(0, z + theta d_i - w_i). The platen sits where its potential energy
//!
//!   E(z, theta) = sum_i kN_i/2 max(0, z + theta d_i - w_i)^2 + k_theta theta^2 / 2 - FT z
//!
//! is least: dE/dz = 0 is the force balance sum FN_i = FT, dE/dtheta = 0 the moment balance
//! sum FN_i d_i + k_theta theta = 0. E is convex, so the balance is unique where it is strictly
//! convex. The rigid platen (theta = 0) is solved exactly by water-filling over the blocks sorted
//! by w; the tilting platen by Newton's method on E with a backtracking line search, whose active
//! set (the blocks in contact) changes as the iterate moves: each step solves the 2x2 system of
//! the blocks in contact.

use super::{BlockArray, Platen};

/// The platen's equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Loads {
    /// FN_i [N].
    pub load_n: Vec<f64>,
    /// z [mm], in the frame where w_i is measured.
    pub platen_mm: f64,
    /// theta [rad] (0 for the rigid platen).
    pub tilt_rad: f64,
}

/// The loads for worn heights h_i [mm].
pub fn split(array: &BlockArray, worn_mm: &[f64]) -> Loads {
    let gaps: Vec<f64> = array.blocks.iter().zip(worn_mm).map(|(b, &h)| h - b.height_offset_mm).collect();
    let stiffness: Vec<f64> = array.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).collect();
    let z = rigid_platen_mm(array, worn_mm);
    let (platen_mm, tilt_rad) = match array.platen {
        Platen::Rigid => (z, 0.0),
        Platen::Tilting { rotational_stiffness_n_mm_per_rad } => {
            // Solved on the heights less the least of them: the balance depends on their
            // differences only, and worn heights grow without bound. On the full heights the
            // gaps' rounding outgrows Newton's 1e-12 FT once they reach ~6e4 mm (tilting_triple
            // after 5e7 cycles), and every solve then ran all its iterations: 2.4 us a cycle,
            // not 0.13.
            let least = gaps.iter().copied().fold(f64::INFINITY, f64::min);
            let relative: Vec<f64> = gaps.iter().map(|w| w - least).collect();
            let (z_relative, tilt, _) = tilting(
                &stiffness,
                &array.positions_mm,
                &relative,
                array.total_load_n,
                rotational_stiffness_n_mm_per_rad,
                z - least,
            );
            (z_relative + least, tilt)
        }
    };
    let load_n = (0..gaps.len())
        .map(|i| stiffness[i] * (platen_mm + tilt_rad * array.positions_mm[i] - gaps[i]).max(0.0))
        .collect();
    Loads { load_n, platen_mm, tilt_rad }
}

/// The rigid platen's z [mm] for worn heights h_i: with every block in contact when the platen
/// that would make reaches them all (one pass, no allocation: the common case, and the map's
/// inner loop), else by water-filling.
pub fn rigid_platen_mm(array: &BlockArray, worn_mm: &[f64]) -> f64 {
    let (mut k, mut kw) = (0.0, 0.0);
    for (b, &h) in array.blocks.iter().zip(worn_mm) {
        k += b.normal_stiffness_n_per_mm;
        kw += b.normal_stiffness_n_per_mm * (h - b.height_offset_mm);
    }
    let z = (array.total_load_n + kw) / k;
    if array.blocks.iter().zip(worn_mm).all(|(b, &h)| z > h - b.height_offset_mm) {
        return z;
    }
    let gaps: Vec<f64> = array.blocks.iter().zip(worn_mm).map(|(b, &h)| h - b.height_offset_mm).collect();
    let stiffness: Vec<f64> = array.blocks.iter().map(|b| b.normal_stiffness_n_per_mm).collect();
    water_filling(&stiffness, &gaps, array.total_load_n)
}

/// The z with sum_i k_i max(0, z - w_i) = FT: blocks join in order of w until the next one's w
/// lies above the platen they would make.
fn water_filling(stiffness: &[f64], w: &[f64], total_load_n: f64) -> f64 {
    let mut order: Vec<usize> = (0..w.len()).collect();
    order.sort_by(|&a, &b| w[a].total_cmp(&w[b]));
    let (mut k, mut kw) = (0.0, 0.0);
    for (rank, &i) in order.iter().enumerate() {
        k += stiffness[i];
        kw += stiffness[i] * w[i];
        let z = (total_load_n + kw) / k;
        if order.get(rank + 1).is_none_or(|&next| z <= w[next]) {
            return z;
        }
    }
    unreachable!("the last block always closes the loop")
}

/// Newton steps on E(z, theta) from the rigid platen's z, until the force and moment balances
/// hold to 1e-12 of FT (and FT times the largest |d|): (z, theta, the steps taken, at most 200).
fn tilting(k: &[f64], d: &[f64], w: &[f64], ft: f64, k_theta: f64, z0: f64) -> (f64, f64, usize) {
    let energy = |z: f64, t: f64| {
        let springs: f64 = (0..w.len()).map(|i| 0.5 * k[i] * (z + t * d[i] - w[i]).max(0.0).powi(2)).sum();
        springs + 0.5 * k_theta * t * t - ft * z
    };
    let arm = d.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1.0);
    let (mut z, mut t) = (z0, 0.0);
    for steps in 0..200 {
        let (mut gz, mut gt, mut s0, mut s1, mut s2) = (-ft, k_theta * t, 0.0, 0.0, k_theta);
        for i in 0..w.len() {
            let gap = z + t * d[i] - w[i];
            if gap > 0.0 {
                gz += k[i] * gap;
                gt += k[i] * gap * d[i];
                s0 += k[i];
                s1 += k[i] * d[i];
                s2 += k[i] * d[i] * d[i];
            }
        }
        if gz.abs() <= 1e-12 * ft && gt.abs() <= 1e-12 * ft * arm {
            return (z, t, steps);
        }
        // A tiny ridge keeps the step finite where the blocks in contact cannot resist a tilt
        // (one block on a free hinge): the line search then finds the blocks that can.
        let ridge = 1e-12 * (s0 + s2 / (arm * arm)).max(f64::MIN_POSITIVE);
        let (h00, h01, h11) = (s0 + ridge, s1, s2 + ridge * arm * arm);
        let det = h00 * h11 - h01 * h01;
        let (dz, dt) = (-(h11 * gz - h01 * gt) / det, -(h00 * gt - h01 * gz) / det);
        let (e0, slope) = (energy(z, t), gz * dz + gt * dt);
        let mut step = 1.0;
        while step > 1e-30 && energy(z + step * dz, t + step * dt) > e0 + 1e-4 * step * slope {
            step *= 0.5;
        }
        (z, t) = (z + step * dz, t + step * dt);
    }
    (z, t, 200)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::array::default_positions_mm;
    use crate::analytic::dimensional;
    use crate::scenario::Scenario;

    fn table1_array(blocks: usize, platen: Platen) -> BlockArray {
        let p = Scenario::table1().params();
        let mut array = BlockArray::of_pair(&p);
        array.blocks = vec![p.blocks[0]; blocks];
        array.positions_mm = default_positions_mm(blocks, p.contact_area_mm2);
        array.platen = platen;
        array
    }

    #[test]
    fn two_blocks_on_the_rigid_platen_split_as_eq5() {
        let mut s = Scenario::table1();
        s.blocks[0].normal_stiffness_n_per_mm = Some(130.0);
        s.blocks[1].height_offset_mm = 0.4;
        let p = s.params();
        let array = BlockArray::of_pair(&p);
        for worn in [[0.0, 0.0], [1.0, 0.0], [0.3, 2.0], [20.0, 0.0], [0.0, 20.0]] {
            let eq5 = dimensional::load_split_n(&p, worn);
            let loads = split(&array, &worn).load_n;
            for i in 0..2 {
                assert!((loads[i] - eq5[i]).abs() <= 1e-9 * p.total_load_n, "{worn:?}: {loads:?} vs {eq5:?}");
            }
        }
    }

    #[test]
    fn every_rigid_split_balances_ft_and_lifts_off_the_most_worn() {
        let array = table1_array(5, Platen::Rigid);
        let worn = [0.0, 3.0, 1.0, 12.0, 0.5];
        let loads = split(&array, &worn);
        assert!((loads.load_n.iter().sum::<f64>() - 1000.0).abs() < 1e-9);
        assert_eq!(loads.load_n[3], 0.0, "12 mm worn is beyond FT/kN of the others: lifted off");
        // Equal kN: the loads differ by kN times the height differences of blocks in contact.
        assert!((loads.load_n[0] - loads.load_n[1] - 100.0 * 3.0).abs() < 1e-9);
    }

    #[test]
    fn a_stiff_torsional_spring_is_the_rigid_platen_and_a_free_hinged_pair_shares_equally() {
        let worn = [0.0, 1.5, 0.2, 0.9];
        let rigid = split(&table1_array(4, Platen::Rigid), &worn).load_n;
        let stiff =
            split(&table1_array(4, Platen::Tilting { rotational_stiffness_n_mm_per_rad: 1e13 }), &worn);
        for i in 0..4 {
            assert!((stiff.load_n[i] - rigid[i]).abs() < 1e-3, "{:?} vs {rigid:?}", stiff.load_n);
        }
        let pair = table1_array(2, Platen::Tilting { rotational_stiffness_n_mm_per_rad: 0.0 });
        for worn in [[0.0, 0.0], [3.0, 0.0], [0.0, 7.5]] {
            let loads = split(&pair, &worn);
            assert!(
                (loads.load_n[0] - 500.0).abs() < 1e-9 && (loads.load_n[1] - 500.0).abs() < 1e-9,
                "{loads:?}"
            );
        }
    }

    /// The balance depends on height differences only: heights worn 1e5 mm further split as the
    /// unworn ones, and the solve on them (less the least height) takes as few Newton steps; on
    /// the full heights it could not meet 1e-12 FT through their rounding and took all 200.
    #[test]
    fn a_tilting_split_far_worn_is_the_split_near_zero_and_converges_as_fast() {
        let mut array = table1_array(3, Platen::Tilting { rotational_stiffness_n_mm_per_rad: 1e5 });
        array.positions_mm = vec![-40.0, 0.0, 40.0];
        let worn = [0.3, 0.0, 0.7];
        let far: Vec<f64> = worn.iter().map(|h| h + 1.2e5).collect();
        let (near_loads, far_loads) = (split(&array, &worn).load_n, split(&array, &far).load_n);
        for (n, f) in near_loads.iter().zip(&far_loads) {
            assert!((n - f).abs() <= 1e-6, "{near_loads:?} vs {far_loads:?}");
        }
        let (k, d) = (vec![100.0; 3], array.positions_mm.clone());
        let solve = |w: &[f64]| {
            let least = w.iter().copied().fold(f64::INFINITY, f64::min);
            let relative: Vec<f64> = w.iter().map(|w| w - least).collect();
            tilting(&k, &d, &relative, 1000.0, 1e5, 1000.0 / 300.0 + relative.iter().sum::<f64>() / 3.0).2
        };
        assert!(solve(&far) <= solve(&worn) + 2, "{} steps far, {} near", solve(&far), solve(&worn));
        let unshifted = tilting(&k, &d, &far, 1000.0, 1e5, 1000.0 / 300.0 + far.iter().sum::<f64>() / 3.0).2;
        assert_eq!(unshifted, 200, "the full heights' rounding: why split solves on the differences");
    }

    #[test]
    fn a_tilting_split_keeps_both_balances_and_no_spring_in_tension() {
        let mut array = table1_array(5, Platen::Tilting { rotational_stiffness_n_mm_per_rad: 2e5 });
        array.positions_mm = vec![-60.0, -25.0, 0.0, 10.0, 55.0];
        let worn = [0.0, 4.0, 1.0, 12.0, 0.5];
        let loads = split(&array, &worn);
        let moment: f64 = loads.load_n.iter().zip(&array.positions_mm).map(|(f, d)| f * d).sum::<f64>()
            + 2e5 * loads.tilt_rad;
        assert!((loads.load_n.iter().sum::<f64>() - 1000.0).abs() < 1e-8, "{loads:?}");
        assert!(moment.abs() < 1e-6 * 1000.0 * 60.0, "moment {moment}");
        for ((load, d), w) in loads.load_n.iter().zip(&array.positions_mm).zip(worn) {
            let gap = loads.platen_mm + loads.tilt_rad * d - w;
            assert!(*load == 0.0 && gap <= 1e-9 || (load - 100.0 * gap).abs() < 1e-9, "{load} at gap {gap}");
        }
    }
}
