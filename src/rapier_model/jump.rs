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

/// Picks batch sizes, advances worn heights, and adds up the estimated error.
#[derive(Debug, Clone)]
pub struct CycleJumper {
    budget: f64,
    total_cycles: u64,
    /// (cycles, rate at its start in dH per cycle, wear per cycle at its start [mm]) of the last
    /// two batches, newest first.
    history: Vec<(u64, f64, [f64; 2])>,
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
        worn_mm: [f64; 2],
        wear_mm: [f64; 2],
        height_scale_mm: f64,
        remaining: u64,
    ) -> (u64, [f64; 2]) {
        let rate = (wear_mm[0] - wear_mm[1]) / height_scale_mm;
        let batch = match self.history.as_slice() {
            [] => 1,
            [(n, r0, _)] => {
                // A constant-rate batch errs by (N - 1)/2 times the rate change over it.
                let error = 0.5 * (*n as f64 - 1.0) * (rate - r0).abs();
                self.next_length(*n, error, 2.0)
            }
            [(n, r1, _), (n_prev, r0, _), ..] => {
                let (n, n_prev) = (*n as f64, *n_prev as f64);
                let extrapolated = 0.5 * (n - 1.0) * n / n_prev * (r1 - r0);
                let interpolated = 0.5 * (n - 1.0) * (rate - r1);
                self.next_length(n as u64, 5.0 / 6.0 * (extrapolated - interpolated).abs(), 3.0)
            }
        }
        .min(remaining)
        .max(1);

        let increment: [f64; 2] = match self.history.first() {
            // Wear cannot run backwards: an extrapolated rate below zero (a block that just began
            // to stick) counts as zero.
            Some((n_prev, _, previous)) => {
                let n = batch as f64;
                let slope = 0.5 * (n - 1.0) / *n_prev as f64;
                [0, 1].map(|i| n * (wear_mm[i] + slope * (wear_mm[i] - previous[i])).max(0.0))
            }
            None => wear_mm.map(|w| batch as f64 * w),
        };
        self.history.insert(0, (batch, rate, wear_mm));
        self.history.truncate(2);
        (batch, [worn_mm[0] + increment[0], worn_mm[1] + increment[1]])
    }

    /// Adds the error of the batch just checked and sizes the next one for an error of order
    /// `order` in the batch length.
    fn next_length(&mut self, last: u64, error: f64, order: f64) -> u64 {
        self.estimated_error += error;
        if self.budget == 0.0 {
            return 1;
        }
        let share = self.budget * last as f64 / self.total_cycles as f64;
        let growth = if error > 0.0 { (share / error).powf(1.0 / order).min(2.0) } else { 2.0 };
        ((last as f64 * growth).floor() as u64).max(1)
    }

    /// Sum of the local error estimates so far, in dH.
    pub fn estimated_error(&self) -> f64 {
        self.estimated_error
    }
}
