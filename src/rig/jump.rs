//! Cycle jumping: one simulated stroke stands for a batch of N cycles. The map's cycles are
//! discrete (cycle i wears by the rate at heights i-1, Eq. 4), so a batch adds the sum of N
//! per-cycle wears, with the rate extrapolated linearly from the last two strokes (a discrete
//! second-order Adams–Bashforth rule): N w + N (N - 1)/2 (w - w_prev)/N_prev. A batch of one cycle
//! is then exactly one step of the map; longer batches err as N^3.
//!
//! Error control: when the next stroke has measured the rate at the predicted state, the batch
//! just taken is checked against the sum with the rate interpolated between both ends; the local
//! error of the extrapolated sum is 5/6 of that difference (Milne's estimate), in dH. The next
//! batch is sized so that its estimate takes its share of the run's error budget
//! (budget x N / cycles); the shares add up to the budget over the run. The first batch is one
//! cycle; each batch at most doubles the previous one. A budget of zero simulates every stroke.
//! Every batch is estimated, the last included ([`CycleJumper::finish`]); one whose estimate
//! exceeds its share is taken again at half the length (the rig model rewinds for it).
//!
//! The rate watched is that of the heights' differences, which is all a platen sees: dH for the
//! pair, each block's height less the first block's ([`watched_rates`]); the
//! estimate is the largest over them.

/// Picks batch sizes, advances worn heights, and adds up the estimated error.
#[derive(Debug, Clone)]
pub struct CycleJumper {
    budget: f64,
    total_cycles: u64,
    /// (cycles, watched rates at its start in H per cycle, wear per cycle at its start [mm]) of
    /// the last two batches, newest first.
    history: Vec<(u64, Vec<f64>, Vec<f64>)>,
    estimated_error: f64,
}

impl CycleJumper {
    pub fn new(budget: f64, total_cycles: u64) -> CycleJumper {
        CycleJumper { budget, total_cycles, history: Vec::with_capacity(2), estimated_error: 0.0 }
    }

    /// Given the wear per cycle just measured at `worn_mm`, returns the next batch's length (at
    /// most `remaining`) and the worn heights at its end. `height_scale_mm` is FT/kN (Eq. 9).
    pub fn advance(
        &mut self,
        worn_mm: &[f64],
        wear_mm: &[f64],
        height_scale_mm: f64,
        remaining: u64,
    ) -> (u64, Vec<f64>) {
        let rate = watched_rates(wear_mm, height_scale_mm);
        let batch = match self.last_batch_error(&rate) {
            None => 1,
            Some((last, error, order)) => self.next_length(last, error, order),
        }
        .min(remaining)
        .max(1);

        let increment: Vec<f64> = match self.history.first() {
            // Wear cannot run backwards: an extrapolated rate below zero (a block that just began
            // to stick) counts as zero.
            Some((n_prev, _, previous)) => {
                let n = batch as f64;
                let slope = 0.5 * (n - 1.0) / *n_prev as f64;
                wear_mm.iter().zip(previous).map(|(w, p)| n * (w + slope * (w - p)).max(0.0)).collect()
            }
            None => wear_mm.iter().map(|w| batch as f64 * w).collect(),
        };
        self.history.insert(0, (batch, rate, wear_mm.to_vec()));
        self.history.truncate(2);
        (batch, worn_mm.iter().zip(&increment).map(|(h, dh)| h + dh).collect())
    }

    /// The local error estimate of the batch just taken, now that the stroke at its end measured
    /// `rate` (dH per cycle): (its length, the estimate, the order of the error in its length).
    /// `None` before the first batch.
    fn last_batch_error(&self, rate: &[f64]) -> Option<(u64, f64, f64)> {
        let largest = |error: &dyn Fn(usize) -> f64| (0..rate.len()).map(error).fold(0.0, f64::max);
        match self.history.as_slice() {
            [] => None,
            [(n, r0, _)] => {
                // A constant-rate batch errs by (N - 1)/2 times the rate change over it.
                Some((*n, largest(&|i| 0.5 * (*n as f64 - 1.0) * (rate[i] - r0[i]).abs()), 2.0))
            }
            [(n, r1, _), (n_prev, r0, _), ..] => {
                let (length, n, n_prev) = (*n, *n as f64, *n_prev as f64);
                let error = |i: usize| {
                    let extrapolated = 0.5 * (n - 1.0) * n / n_prev * (r1[i] - r0[i]);
                    let interpolated = 0.5 * (n - 1.0) * (rate[i] - r1[i]);
                    5.0 / 6.0 * (extrapolated - interpolated).abs()
                };
                Some((length, largest(&error), 3.0))
            }
        }
    }

    /// Adds the last batch's estimate once the stroke at the run's final cycle has measured
    /// `wear_mm`, so that every batch is estimated, the last included.
    pub fn finish(&mut self, wear_mm: &[f64], height_scale_mm: f64) {
        let rate = watched_rates(wear_mm, height_scale_mm);
        if let Some((_, error, _)) = self.last_batch_error(&rate) {
            self.estimated_error += error;
        }
    }

    /// The estimated dH error the run may accumulate.
    pub fn budget(&self) -> f64 {
        self.budget
    }

    /// Whether the batch just taken, now that the stroke at its end measured `wear_mm`, stayed
    /// within its share of the budget (budget x N / cycles). A batch of one cycle always does:
    /// it is exactly one step of the map (module docs).
    pub fn batch_within_share(&self, wear_mm: &[f64], height_scale_mm: f64) -> bool {
        let rate = watched_rates(wear_mm, height_scale_mm);
        match self.last_batch_error(&rate) {
            Some((n, error, _)) if n > 1 && self.budget > 0.0 => error <= self.share(n),
            _ => true,
        }
    }

    fn share(&self, cycles: u64) -> f64 {
        self.budget * cycles as f64 / self.total_cycles as f64
    }

    /// Adds the error of the batch just checked and sizes the next one for an error of order
    /// `order` in the batch length.
    fn next_length(&mut self, last: u64, error: f64, order: f64) -> u64 {
        self.estimated_error += error;
        if self.budget == 0.0 {
            return 1;
        }
        let share = self.share(last);
        let growth = if error > 0.0 { (share / error).powf(1.0 / order).min(2.0) } else { 2.0 };
        ((last as f64 * growth).floor() as u64).max(1)
    }

    /// Sum of the local error estimates so far, in dH.
    pub fn estimated_error(&self) -> f64 {
        self.estimated_error
    }
}

/// The rates of the heights' differences in H per cycle: each later block's wear less the first
/// block's, over FT/kN (for a pair -dH's rate, whose size is all the estimate uses).
fn watched_rates(wear_mm: &[f64], height_scale_mm: f64) -> Vec<f64> {
    wear_mm[1..].iter().map(|w| (w - wear_mm[0]) / height_scale_mm).collect()
}

#[cfg(test)]
mod tests {
    use super::CycleJumper;

    /// Worn heights after running the jumper on exactly known per-cycle wear `wear(n)` [mm]
    /// (height scale 1 mm), as (cycles covered, worn heights, strokes taken).
    fn jump_through(budget: f64, cycles: u64, wear: impl Fn(u64) -> [f64; 2]) -> (u64, Vec<f64>, u64) {
        let mut jumper = CycleJumper::new(budget, cycles);
        let (mut cycle, mut worn, mut strokes) = (0, vec![0.0; 2], 0);
        while cycle < cycles {
            let (batch, next) = jumper.advance(&worn, &wear(cycle), 1.0, cycles - cycle);
            assert!(batch >= 1 && batch <= cycles - cycle);
            (cycle, worn, strokes) = (cycle + batch, next, strokes + 1);
        }
        (cycle, worn, strokes)
    }

    #[test]
    fn a_zero_budget_simulates_every_stroke() {
        let (cycle, worn, strokes) = jump_through(0.0, 50, |_| [1e-3, 2e-3]);
        assert_eq!((cycle, strokes), (50, 50));
        assert!((worn[0] - 0.05).abs() < 1e-15 && (worn[1] - 0.1).abs() < 1e-15, "{worn:?}");
    }

    #[test]
    fn constant_wear_is_jumped_exactly_with_batches_that_double() {
        let (cycle, worn, strokes) = jump_through(1e-3, 1 << 20, |_| [1e-6, 3e-6]);
        assert_eq!(cycle, 1 << 20);
        // 1, 1, 2, 4, ... doubling: about log2 of the run, not one stroke per cycle.
        assert!(strokes <= 25, "{strokes} strokes");
        let n = (1u64 << 20) as f64;
        assert!((worn[0] / (1e-6 * n) - 1.0).abs() < 1e-12 && (worn[1] / (3e-6 * n) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn linearly_changing_wear_is_summed_exactly() {
        // w(n) = w0 + c n: the discrete AB2 sum is exact for a linear rate (the estimate is zero).
        let wear = |n: u64| [1e-6 + 1e-12 * n as f64, 0.0];
        let cycles = 10_000;
        let (_, worn, _) = jump_through(1e-3, cycles, wear);
        let exact: f64 = (0..cycles).map(|n| wear(n)[0]).sum();
        assert!((worn[0] / exact - 1.0).abs() < 1e-9, "{} vs {exact}", worn[0]);
    }

    #[test]
    fn the_error_estimate_stays_within_the_budget_on_curved_wear() {
        let mut jumper = CycleJumper::new(1e-4, 20_000);
        let wear = |n: u64| [1e-5 * (-(n as f64) / 3000.0).exp(), 0.0];
        let (mut cycle, mut worn) = (0, vec![0.0; 2]);
        while cycle < 20_000 {
            let (batch, next) = jumper.advance(&worn, &wear(cycle), 1.0, 20_000 - cycle);
            (cycle, worn) = (cycle + batch, next);
        }
        let exact: f64 = (0..20_000).map(|n| wear(n)[0]).sum();
        assert!(jumper.estimated_error() <= 1e-4 * 1.5, "estimate {:e}", jumper.estimated_error());
        assert!((worn[0] - exact).abs() <= 1e-4, "error {:e}", (worn[0] - exact).abs());
    }
}
