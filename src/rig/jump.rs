//! Cycle jumping: one simulated stroke, or the mean of a window of them, stands for a batch of N
//! cycles. The map's cycles are discrete (cycle i wears by the rate at heights i-1, Eq. 4), so a
//! batch adds the sum of N per-cycle wears, with the rate extrapolated linearly from the last two
//! points the rate is known at (a discrete second-order Adams–Bashforth rule). From points at
//! cycles x1 < x2 with rates r1, r2, a batch starting at cycle s adds
//! N r2 + N a (r2 - r1)/(x2 - x1), a = s - x2 + (N - 1)/2. For a point that is the stroke at s
//! itself this is N w + N (N - 1)/2 (w - w_prev)/N_prev; a batch of one cycle is then exactly one
//! step of the map, and longer batches err as N^3.
//!
//! **Systematic error** (the rate's curvature): when the next point has measured the rate past
//! the batch, the batch is checked against the sum with the rate interpolated between the points
//! on either side of it. For two strokes, equally spaced, the extrapolated sum's local error is 5/6
//! of that difference (Milne's estimate); with a window's mean among the points the whole
//! difference is taken, which bounds Milne's fraction. The next batch is sized so that its
//! estimate takes its share of the systematic budget (budget x N / cycles); the shares add up to
//! the budget over the run. Each batch at most doubles the previous one. A budget of zero
//! simulates every stroke. Every batch is checked, the last included ([`CycleJumper::finish`]);
//! one of single strokes whose estimate exceeds its share is taken again at half the length (the
//! rig model rewinds for it).
//!
//! **Statistical error** (per-stroke scatter): an engine with soft or regularised contacts
//! measures a rate that scatters from stroke to stroke about its trend (MuJoCo, finding 4). A
//! batch then carries the scatter of its extrapolated rate times its length, and Milne's estimate,
//! which differences single strokes, reads the scatter as curvature: batches stall at one or two
//! cycles. So the jumper measures the scatter and averages it down:
//! - **Measuring it.** A window is a run of single-cycle strokes, each the engine's own step (no
//!   jump error). A stall opens one: [`STALLED_STROKES`] single strokes in a row that covered two
//!   cycles each or less on average. A short window ([`WINDOW_MIN_STROKES`]) measures the
//!   per-stroke scatter s from fourth differences, which a cubic trend leaves at zero (a fast
//!   run curves over eight cycles) and white scatter at 70 s^2. A longer one
//!   ([`SCATTER_WINDOW_STROKES`], once scatter is known to matter) measures it about a parabola
//!   (K - 3 degrees of freedom) with its lag-1 autocorrelation rho: the effective per-stroke
//!   variance is s_e^2 = s^2 (1 + rho)/(1 - rho) (an AR(1) series, rho in [0, 0.9]), and the
//!   window's mean rate is the trend at its centroid (exact for a linear trend), with variance
//!   s_e^2 / K; its least-squares slope has variance s_e^2 / Sxx. For the report, the rig model
//!   also takes a short window of single-cycle strokes on from the run's final state
//!   ([`CycleJumper::measure_scatter`]), so that an engine that never stalls reports its scatter
//!   too. (Strokes repeated at one state would not measure it: MuJoCo's scatter is its rate's
//!   roughness over the worn heights, and a stroke repeated at the same heights gives the same
//!   loads to 3e-8.)
//! - **When it matters.** Single strokes do while z s_e stays within the systematic share per
//!   cycle, budget / cycles: Milne's estimate on equal steps differences three strokes, about
//!   N s_e of scatter against a share of budget x N / cycles. A window whose scatter passes this
//!   (a stall that was curvature) hands on to its last two strokes, as if it had been taken one
//!   cycle at a time, which it was. Batches from single strokes are sized by the systematic rule
//!   and cut to their variance share (below) from the last scatter measured; before any window
//!   has measured it they carry none, so an engine that never stalls jumps as it always did.
//!   (Sized by the systematic rule alone, MuJoCo's table1 ran its zero-wear tail in batches
//!   doubling to 28612 cycles from the scatter measured at cycle 31354: its statistical error
//!   came to 1.3e-3, past its half of the 2e-3 budget.)
//! - **Averaging it down.** Otherwise the window's mean is a point. A batch's extrapolated sum is
//!   a linear combination N (1 + a/dx) r2 - N (a/dx) r1 of two points' rates (or N (r2 + a m2)
//!   with the window's own slope m2, whichever has the smaller variance), so its variance is
//!   N^2 [(1 + a/dx)^2 v2 + (a/dx)^2 v1]. The variances of the batches add (the windows are
//!   disjoint; two batches that share a point correlate, which this neglects), and the run's
//!   statistical error is [`STATISTICAL_SIGMAS`] standard deviations of their sum. Each batch may
//!   take its share of that budget, (budget / (2 z))^2 x N / cycles, so that z standard
//!   deviations of the run stay within half the budget however the batches fall; the window
//!   fills until its mean allows the batch the systematic rule asks for, or a batch at least as
//!   long as the window (which at least halves the strokes), sliding past
//!   [`WINDOW_MAX_STROKES`]. Since a window's variance falls as 1/K while a batch's grows as N^2,
//!   a batch of N cycles needs K of order N x cycles x (2 z s_e / budget)^2 strokes: the strokes
//!   over the run add up to about cycles^2 (2 z s_e / budget)^2 whatever the batch lengths (the
//!   Monte Carlo rate). After a window's batch the next window decides again.
//! - **The systematic part under scatter.** Milne's difference D between window means carries
//!   their scatter, var D, computable from the points' variances. For the batches from single
//!   strokes the estimate is sqrt(max(D^2 - var D, 0)), whose square is unbiased for the
//!   curvature's part. For those from window means that is not enough: with the window means'
//!   scatter sigma_m, D scatters by about N sigma_m whatever the length, against a share of
//!   budget x N / cycles (MuJoCo on table1: twenty times the share), so an estimate of the
//!   scatter's size would hold the batches at a few cycles a window. There D is added *signed*:
//!   curvature errors are coherent and add up, the scatter in them cancels as a sum of
//!   independent terms and is counted with the variance (var D added to it). A batch from a
//!   window's mean is sized by |D| + z sqrt(var D) (all that the signed sum may carry from it,
//!   and more: sized by the resolved part alone, a curvature no single check resolves added up
//!   coherently to three times the budget on the rough-decay test below). Its share is half the
//!   systematic share (the other half of the budget is the statistical one), or a quarter of what
//!   the errors carried leave of the systematic line, whichever is larger; a quarter, because the
//!   order-3 growth rule meets an error eight times the last on a doubled batch. The line is half
//!   the budget vested (below), and before the peak no less than the single strokes' full shares
//!   of the cycles so far, budget x cycle / cycles (they may have spent them: MuJoCo on table1
//!   had, and its windows then stalled at one cycle each). It is checked when the next window is complete, never taken back on a single
//!   stroke's word.
//! - **Errors that decay.** The rig is autonomous: its wear per cycle is a function of the worn
//!   heights alone (the map's Eq. 4; the engine's state is rebuilt at each stroke). For the pair
//!   the state that matters is dH alone, and two trajectories of a one-dimensional autonomous
//!   flow are time shifts of each other: an error e made where the rate is r is the trajectory
//!   shifted by e / r cycles, and is r(t) e / r at any later cycle t. On an approach to either
//!   end state r(t) decays, and so do the errors made before it; where r grows (away from a
//!   symmetric start) they grow with it. So for a pair the errors of the batches from window
//!   means are carried as time shifts (their sum S, signed, and the sum T of their variances
//!   over r^2) and amount to |r(t)| |S| and r(t)^2 T at each later point; r at the batch is
//!   taken z standard deviations low and r(t) z high, so neither end undercounts, and a batch
//!   whose rate is not resolved (|r| within z standard deviations of zero) is carried as made.
//!   The bound reported is the largest, over the points, of what these amount to there plus what
//!   the batches from single strokes have added up to by then (never decayed). A batch from a
//!   window's mean may take either its variance share as before, or what the carried variance
//!   leaves of (budget / 2z)^2 x the fraction vested: the decayed errors' part is free again.
//!   Vested is all of it once the rate has measurably passed its peak (the window mean's rate z
//!   standard deviations high below the largest one measured z low): from there on, on a
//!   one-dimensional approach to an end state, no carried error grows again. Before it, errors
//!   grow with the rate, and the vested fraction is that of the cycles up to the batch's end, as
//!   the shares add up. The strokes then scale with the run's length times the memory (about the
//!   time constant), not with the length squared. For N blocks the errors live in N - 1
//!   dimensions, where a time shift is one direction of many; they are carried as made (the
//!   bound as before). On the rough-decay test (a pair, 1e5 cycles, time constant 5000, 2 %
//!   scatter in plateaus) this takes 4500 to 5800 strokes (seeds 1 to 3: 10600 to 11900 before),
//!   and the worst error over the trajectory stays within the bound on all twelve seeds (closest:
//!   1.44e-3 against 1.44e-3, where plateaus outlast a window and its scatter reads low). MuJoCo
//!   on table1: 4331 strokes, 27528 before; 2779 with single-stroke batches cut (above) and the
//!   rig's loads read over whole rig steps (engine findings, MuJoCo 3).
//! - On an engine without scatter (rapier, avian) no window opens: every point is a single
//!   stroke and the batches are those of the systematic rule, as before windows existed.
//!
//! The rate watched is that of the heights' differences, which is all a platen sees: dH for the
//! pair, each block's height less the first block's ([`watched_rates`]); the estimates are the
//! largest over them.

/// Standard deviations of the summed jump variance in the reported error bound.
pub const STATISTICAL_SIGMAS: f64 = 3.0;
/// A stall: this many single strokes in a row that covered two cycles each or less on average,
/// the systematic rule alone spending a stroke per cycle or two. A few short batches are
/// curvature (a block that begins to stick, a fast run's start, f32's roundoff); scatter holds
/// them there. A slower pace is not a stall: MuJoCo's scatter holds `soft_lateral.ron`'s 1e6
/// cycles at 5 cycles a stroke, but a stall at a pace of 4096 strokes a run also opened windows
/// on rapier-f32's roundoff (below_criterion: 1022 strokes became 4851, its time constant moved
/// by 0.3 of its tolerance), which a clean engine must not see.
pub const STALLED_STROKES: usize = 32;
/// Single-cycle strokes a window needs before its scatter is estimated (5 degrees of freedom):
/// the window a stall opens, and the strokes repeated at a run's end for the report.
pub const WINDOW_MIN_STROKES: usize = 8;
/// The strokes a window averages at least once scatter has stalled single strokes. Milne's
/// difference of three window means scatters by about N s_e / sqrt(K); with 32 strokes it stays
/// near the systematic share on the seeded test below (2 % scatter, 1e5 cycles: 8 strokes a
/// window left the systematic sum at the budget, 32 at about half of it).
pub const SCATTER_WINDOW_STROKES: usize = 32;
/// The most strokes a window averages (it slides past them), which bounds its curvature bias,
/// r'' K^2 / 24, and the cost of its fit.
pub const WINDOW_MAX_STROKES: usize = 1024;
/// The largest lag-1 autocorrelation of the scatter that is believed from a window.
const LARGEST_AUTOCORRELATION: f64 = 0.9;

/// Picks batch sizes, advances worn heights, and adds up the estimated error.
#[derive(Debug, Clone)]
pub struct CycleJumper {
    budget: f64,
    total_cycles: u64,
    /// The last two points the rates are known at, newest first.
    points: Vec<Point>,
    /// The batch taken from the newest point, until the next point has checked it.
    pending: Option<Batch>,
    /// Single-cycle strokes being averaged into the next point; `None` while each stroke is one.
    window: Option<Vec<Stroke>>,
    /// The effective per-stroke variance of each watched rate, as the last window measured it.
    scatter: Vec<f64>,
    /// The systematic rule's next length when no batch is pending: one cycle at the start, the
    /// rule's length kept while a window fills.
    next_length: u64,
    /// The batch lengths the last [`STALLED_STROKES`] single strokes took.
    recent_batches: std::collections::VecDeque<u64>,
    /// The strokes the next window averages at least: [`WINDOW_MIN_STROKES`] at the start,
    /// [`SCATTER_WINDOW_STROKES`] once the scatter has stalled single strokes.
    window_strokes: usize,
    systematic_error: f64,
    statistical_variance: f64,
    /// The errors of batches taken from window means, carried forward.
    window_errors: WindowErrors,
    /// Sums over the windows of (degrees of freedom x the squared relative scatter) and of the
    /// degrees of freedom, for the pooled scatter; the largest wear per cycle a stroke measured
    /// [mm].
    scatter_squares: f64,
    scatter_degrees: f64,
    largest_wear_mm: f64,
}

/// Where the rates are known: one stroke, or a window's mean.
#[derive(Debug, Clone)]
struct Point {
    /// The stroke's cycle, or the window's centroid.
    cycle: f64,
    /// Watched rates [H per cycle].
    rates: Vec<f64>,
    wear_mm: Vec<f64>,
    /// The variance of each watched rate here.
    variance: Vec<f64>,
    /// A window's own fitted slopes per cycle (watched rates, wear) and the variance of each
    /// watched slope: the extrapolation of the run's first window, which has no point before it.
    own_slopes: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

impl Point {
    fn averaged(&self) -> bool {
        self.own_slopes.is_some()
    }
}

/// How a batch is extrapolated from its point: the offset a of its mean cycle from the point,
/// the slopes per cycle of the watched rates and of the wear, and the variance of each watched
/// rate's batch mean.
struct Extrapolation {
    offset: f64,
    rate_slopes: Vec<f64>,
    wear_slopes: Vec<f64>,
    variance: Vec<f64>,
    /// Each watched slope's variance, and its covariance with the point's rate.
    slope_variance: Vec<f64>,
    slope_rate_covariance: Vec<f64>,
    /// Between two single strokes (Milne's 5/6 applies), and the error's order in the length.
    between_strokes: bool,
    order: f64,
}

#[derive(Debug, Clone)]
struct Batch {
    cycles: u64,
    /// Taken from a window's mean: its errors are carried by [`WindowErrors`], with the rate
    /// each watched error decays by, if it does ([`CycleJumper::decay_rates`]).
    from_window: bool,
    decay_rates: Vec<Option<f64>>,
    /// The fraction of the budget its systematic estimate may take.
    systematic_fraction: f64,
    /// Its mean cycle's offset from its point, and the watched rates' slopes it extrapolated with.
    offset: f64,
    rate_slopes: Vec<f64>,
    slope_variance: Vec<f64>,
    slope_rate_covariance: Vec<f64>,
    between_strokes: bool,
    order: f64,
}

#[derive(Debug, Clone)]
struct Stroke {
    cycle: u64,
    rates: Vec<f64>,
    wear_mm: Vec<f64>,
}

/// A batch checked against the point after it.
#[derive(Debug, Clone)]
struct Checked {
    cycles: u64,
    /// The estimate the next length is sized by: for a batch from single strokes the
    /// curvature's part, sqrt(max(D^2 - var D, 0)); for one from a window's mean all that the
    /// signed sum may carry, |D| + z sqrt(var D).
    error: f64,
    share: f64,
    order: f64,
    /// Each watched rate's signed difference D and its variance from the points' scatter.
    differences: Vec<f64>,
    difference_variances: Vec<f64>,
    from_window: bool,
    decay_rates: Vec<Option<f64>>,
}

/// The errors of the batches taken from window means, per watched rate, carried forward as the
/// module docs derive: where the error decays with the rate (a pair), as time shifts (the error
/// over the rate it was made at), else in H as made. Systematic estimates add signed (curvature
/// errors are coherent; the scatter in them cancels and is counted with the variance).
#[derive(Debug, Clone, Default)]
struct WindowErrors {
    shift: Vec<f64>,
    shift_variance: Vec<f64>,
    held: Vec<f64>,
    held_variance: Vec<f64>,
    /// The largest systematic error and variance at any point, with those of the batches from
    /// single strokes.
    largest_systematic: f64,
    largest_variance: f64,
    /// The largest rate a window's mean has measured (z standard deviations low), for a pair.
    peak_rate: f64,
}

impl WindowErrors {
    fn charge(&mut self, watched: usize, error: f64, variance: f64, decay_rate: Option<f64>) {
        for v in [&mut self.shift, &mut self.shift_variance, &mut self.held, &mut self.held_variance] {
            if v.len() < watched + 1 {
                v.resize(watched + 1, 0.0);
            }
        }
        match decay_rate {
            Some(rate) => {
                self.shift[watched] += error / rate;
                self.shift_variance[watched] += variance / (rate * rate);
            }
            None => {
                self.held[watched] += error;
                self.held_variance[watched] += variance;
            }
        }
    }

    /// What they amount to at `point` (its rates bounded above by z standard deviations, so
    /// that a time shift is not undercounted where the rate scatters), with a batch of
    /// `variance` per watched rate about to be taken there, decaying by `decay_rates`: the
    /// systematic error and the variance, each the largest over the watched rates.
    fn at(&self, point: &Point, added: &[f64], decay_rates: &[Option<f64>]) -> (f64, f64) {
        let (mut systematic, mut variance) = (0.0f64, 0.0f64);
        for j in 0..point.rates.len() {
            let get = |v: &[f64]| v.get(j).copied().unwrap_or(0.0);
            let rate = point.rates[j].abs() + STATISTICAL_SIGMAS * point.variance[j].sqrt();
            let add = added.get(j).copied().unwrap_or(0.0);
            let (shifted, held) = match decay_rates.get(j).copied().flatten() {
                Some(r) => (add / (r * r), 0.0),
                None => (0.0, add),
            };
            systematic = systematic.max(rate * get(&self.shift).abs() + get(&self.held).abs());
            variance = variance
                .max(rate * rate * (get(&self.shift_variance) + shifted) + get(&self.held_variance) + held);
        }
        (systematic, variance)
    }

    /// Takes the bound at `point`: what they amount to there, with what the batches from single
    /// strokes have added up to by then (`systematic`, `variance`; never decayed).
    fn observe(&mut self, point: &Point, systematic: f64, variance: f64) {
        let (carried, carried_variance) = self.at(point, &[], &[]);
        self.largest_systematic = self.largest_systematic.max(systematic + carried);
        self.largest_variance = self.largest_variance.max(variance + carried_variance);
        if let Some((low, _)) = Self::rate_bounds(point) {
            self.peak_rate = self.peak_rate.max(low);
        }
    }

    /// A pair's window mean's rate, z standard deviations low and high.
    fn rate_bounds(point: &Point) -> Option<(f64, f64)> {
        (point.rates.len() == 1 && point.averaged()).then(|| {
            let (rate, spread) = (point.rates[0].abs(), STATISTICAL_SIGMAS * point.variance[0].sqrt());
            (rate - spread, rate + spread)
        })
    }

    /// Whether a pair's rate at `point` has measurably passed its peak (z standard deviations
    /// high, below the peak z low): from there on it decays, a one-dimensional approach to an
    /// end state, and no error carried grows again.
    fn past_peak(&self, point: &Point) -> bool {
        Self::rate_bounds(point).is_some_and(|(_, high)| high < self.peak_rate)
    }
}

impl CycleJumper {
    pub fn new(budget: f64, total_cycles: u64) -> CycleJumper {
        CycleJumper {
            budget,
            total_cycles,
            points: Vec::with_capacity(2),
            pending: None,
            window: None,
            scatter: Vec::new(),
            next_length: 1,
            recent_batches: std::collections::VecDeque::with_capacity(STALLED_STROKES + 1),
            window_strokes: WINDOW_MIN_STROKES,
            systematic_error: 0.0,
            statistical_variance: 0.0,
            window_errors: WindowErrors::default(),
            scatter_squares: 0.0,
            scatter_degrees: 0.0,
            largest_wear_mm: 0.0,
        }
    }

    /// Given the wear per cycle the stroke at `cycle` measured at `worn_mm`, returns the next
    /// batch's length (at most `at_most`) and the worn heights at its end. `height_scale_mm` is
    /// FT/kN (Eq. 9).
    pub fn advance(
        &mut self,
        cycle: u64,
        worn_mm: &[f64],
        wear_mm: &[f64],
        height_scale_mm: f64,
        at_most: u64,
    ) -> (u64, Vec<f64>) {
        let unit = || (1, worn_mm.iter().zip(wear_mm).map(|(h, w)| h + w).collect());
        if self.budget == 0.0 {
            return unit();
        }
        let stroke =
            Stroke { cycle, rates: watched_rates(wear_mm, height_scale_mm), wear_mm: wear_mm.to_vec() };
        let at_most = at_most.max(1);
        self.largest_wear_mm = wear_mm.iter().copied().fold(self.largest_wear_mm, f64::max);
        match self.window.take() {
            Some(mut strokes) => {
                strokes.push(stroke);
                if strokes.len() > WINDOW_MAX_STROKES {
                    strokes.remove(0);
                }
                if strokes.len() < self.window_strokes.min(WINDOW_MAX_STROKES) {
                    self.window = Some(strokes);
                    return unit();
                }
                let (point, scatter, wear_variance) = window_point(&strokes, Trend::of_window(strokes.len()));
                if self.scatter_allows_single_strokes(&scatter) {
                    // Scatter that does not matter (a stall that was curvature): on from the
                    // window's last two strokes, as if it had been taken one cycle at a time,
                    // which it was.
                    self.record_scatter(strokes.len(), &point, wear_variance, scatter);
                    let checked =
                        self.pending.as_ref().map(|b| self.check(b, &self.stroke_point(&strokes[0])));
                    self.commit(checked);
                    self.points = vec![self.stroke_point(&strokes[strokes.len() - 2])];
                    let point = self.stroke_point(&strokes[strokes.len() - 1]);
                    let batch = self.statistical_length(cycle, &point, 2.min(at_most));
                    return (batch, self.jump(cycle, point, batch, 1.0, worn_mm));
                }
                let (systematic, checked) = self.systematic_length(&point, at_most);
                let allowed = self.statistical_length(cycle, &point, systematic);
                let long_enough =
                    allowed >= systematic || (allowed >= 2 && allowed as usize >= strokes.len());
                if !long_enough {
                    self.window = Some(strokes);
                    return unit();
                }
                self.record_scatter(strokes.len(), &point, wear_variance, scatter);
                self.commit(checked);
                self.window_errors.observe(&point, self.systematic_error, self.statistical_variance);
                let batch = allowed.min(systematic);
                let worn = self.jump(cycle, point, batch, 0.5, worn_mm);
                self.window = Some(Vec::new());
                self.window_strokes = SCATTER_WINDOW_STROKES;
                (batch, worn)
            }
            None => {
                let point = self.stroke_point(&stroke);
                let (systematic, checked) = self.systematic_length(&point, at_most);
                // And within its variance share, once a window has measured the scatter.
                let length = self.statistical_length(cycle, &point, systematic);
                self.commit(checked);
                self.window_errors.observe(&point, self.systematic_error, self.statistical_variance);
                self.recent_batches.push_back(length);
                if self.recent_batches.len() > STALLED_STROKES {
                    self.recent_batches.pop_front();
                }
                let covered: u64 = self.recent_batches.iter().sum();
                if self.recent_batches.len() == STALLED_STROKES && covered <= 2 * STALLED_STROKES as u64 {
                    // Stalled: a window measures whether it is scatter, after this stroke.
                    self.recent_batches.clear();
                    self.next_length = systematic;
                    self.window_strokes = WINDOW_MIN_STROKES;
                    self.points.insert(0, point);
                    self.points.truncate(2);
                    self.window = Some(Vec::new());
                    return unit();
                }
                (length, self.jump(cycle, point, length, 1.0, worn_mm))
            }
        }
    }

    /// A single stroke's point, with the scatter last measured.
    fn stroke_point(&self, stroke: &Stroke) -> Point {
        Point {
            cycle: stroke.cycle as f64,
            rates: stroke.rates.clone(),
            wear_mm: stroke.wear_mm.clone(),
            variance: (0..stroke.rates.len()).map(|i| self.scatter.get(i).copied().unwrap_or(0.0)).collect(),
            own_slopes: None,
        }
    }

    /// The next batch's length by the systematic rule (at most `at_most`), and the pending batch
    /// checked against `point`.
    fn systematic_length(&self, point: &Point, at_most: u64) -> (u64, Option<Checked>) {
        let checked = self.pending.as_ref().map(|batch| self.check(batch, point));
        let length = match &checked {
            None => self.next_length,
            Some(c) => {
                let growth =
                    if c.error > 0.0 { (c.share / c.error).powf(1.0 / c.order).min(2.0) } else { 2.0 };
                ((c.cycles as f64 * growth).floor() as u64).max(1)
            }
        };
        (length.min(at_most), checked)
    }

    /// The pending batch, started from the newest point, checked against `next`: the difference
    /// D between its sum and the sum with the rate interpolated from its point to `next`, less the
    /// part the points' scatter explains, in quadrature: sqrt(max(D^2 - var D, 0)), whose square
    /// is unbiased for the curvature's part (the scatter's is the statistical error).
    fn check(&self, batch: &Batch, next: &Point) -> Checked {
        let from = &self.points[0];
        let factor = if batch.between_strokes && !next.averaged() { 5.0 / 6.0 } else { 1.0 };
        let weight = factor * batch.cycles as f64 * batch.offset;
        let dx = next.cycle - from.cycle;
        let (differences, difference_variances): (Vec<f64>, Vec<f64>) = (0..next.rates.len())
            .map(|i| {
                let interpolated = (next.rates[i] - from.rates[i]) / dx;
                let difference = weight * (batch.rate_slopes[i] - interpolated);
                let variance = weight.powi(2)
                    * (batch.slope_variance[i]
                        + (from.variance[i] + next.variance[i]) / (dx * dx)
                        + 2.0 * batch.slope_rate_covariance[i] / dx);
                (difference, variance)
            })
            .unzip();
        let error = differences
            .iter()
            .zip(&difference_variances)
            .map(|(d, v)| {
                if batch.from_window {
                    d.abs() + STATISTICAL_SIGMAS * v.sqrt()
                } else {
                    (d * d - v).max(0.0).sqrt()
                }
            })
            .fold(0.0, f64::max);
        let mut share = batch.systematic_fraction * self.share(batch.cycles);
        if batch.from_window {
            // Or a quarter of what the errors carried leave of the systematic line: half the
            // budget, vested; before the peak no less than the single strokes' shares so far.
            let carried = self.window_errors.at(next, &[], &[]).0 + self.systematic_error;
            let line = 0.5 * self.budget * (2.0 * self.vested(next, next.cycle as u64)).min(1.0);
            share = share.max(0.25 * (line - carried));
        }
        Checked {
            cycles: batch.cycles,
            error,
            share,
            order: batch.order,
            differences,
            difference_variances,
            from_window: batch.from_window,
            decay_rates: batch.decay_rates.clone(),
        }
    }

    /// Counts a checked batch's systematic estimate: from single strokes, added as before; from a
    /// window's mean, signed and carried forward, the scatter in the estimate counted with the
    /// variance.
    fn commit(&mut self, checked: Option<Checked>) {
        if let Some(c) = checked {
            if c.from_window {
                for j in 0..c.differences.len() {
                    self.window_errors.charge(
                        j,
                        c.differences[j],
                        c.difference_variances[j],
                        c.decay_rates[j],
                    );
                }
            } else {
                self.systematic_error += c.error;
            }
            self.pending = None;
        }
    }

    /// How a batch of `cycles` starting at `start` extrapolates from `point`: with the slope
    /// from the point before it or the point's own (a window's), whichever gives the batch's
    /// mean rate the smaller variance, else with none (a constant rate).
    fn extrapolation(&self, start: u64, point: &Point, cycles: u64) -> Extrapolation {
        let offset = start as f64 - point.cycle + 0.5 * (cycles as f64 - 1.0);
        let largest = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        let from_before = self.points.first().map(|before| {
            let dx = point.cycle - before.cycle;
            let slopes = |from: &[f64], to: &[f64]| -> Vec<f64> {
                from.iter().zip(to).map(|(b, now)| (now - b) / dx).collect()
            };
            let ratio = offset / dx;
            let n = point.rates.len();
            Extrapolation {
                offset,
                rate_slopes: slopes(&before.rates, &point.rates),
                wear_slopes: slopes(&before.wear_mm, &point.wear_mm),
                variance: (0..n)
                    .map(|i| (1.0 + ratio).powi(2) * point.variance[i] + ratio * ratio * before.variance[i])
                    .collect(),
                slope_variance: (0..n)
                    .map(|i| (point.variance[i] + before.variance[i]) / (dx * dx))
                    .collect(),
                slope_rate_covariance: (0..n).map(|i| point.variance[i] / dx).collect(),
                between_strokes: !before.averaged() && !point.averaged(),
                order: 3.0,
            }
        });
        let own = point.own_slopes.as_ref().map(|(rate_slopes, wear_slopes, slope_variance)| Extrapolation {
            offset,
            rate_slopes: rate_slopes.clone(),
            wear_slopes: wear_slopes.clone(),
            variance: point
                .variance
                .iter()
                .zip(slope_variance)
                .map(|(v, s)| v + offset * offset * s)
                .collect(),
            slope_variance: slope_variance.clone(),
            slope_rate_covariance: vec![0.0; point.rates.len()],
            between_strokes: false,
            order: 3.0,
        });
        match (from_before, own) {
            (Some(b), Some(o)) => {
                if largest(&o.variance) < largest(&b.variance) {
                    o
                } else {
                    b
                }
            }
            (Some(e), None) | (None, Some(e)) => e,
            (None, None) => Extrapolation {
                offset,
                rate_slopes: vec![0.0; point.rates.len()],
                wear_slopes: vec![0.0; point.wear_mm.len()],
                variance: point.variance.clone(),
                slope_variance: vec![0.0; point.rates.len()],
                slope_rate_covariance: vec![0.0; point.rates.len()],
                between_strokes: false,
                order: 2.0,
            },
        }
    }

    /// The variance of a batch's extrapolated sum, per watched rate; zero for a single stroke
    /// standing for its own cycle.
    fn batch_variances(&self, start: u64, point: &Point, cycles: u64) -> Vec<f64> {
        if cycles == 1 && !point.averaged() {
            return vec![0.0; point.rates.len()];
        }
        let n = cycles as f64;
        self.extrapolation(start, point, cycles).variance.iter().map(|v| n * n * v).collect()
    }

    /// The rate each watched error of a batch from `point` decays by, if it does: for a pair
    /// (one watched rate) at a window's mean, the rate less [`STATISTICAL_SIGMAS`] standard
    /// deviations where that stays above zero (module docs); `None` (carried in H, as made)
    /// for N blocks, at single strokes, or where the rate is not resolved.
    fn decay_rates(point: &Point) -> Vec<Option<f64>> {
        let decays = point.rates.len() == 1 && point.averaged();
        point
            .rates
            .iter()
            .zip(&point.variance)
            .map(|(r, v)| Some(r.abs() - STATISTICAL_SIGMAS * v.sqrt()).filter(|low| decays && *low > 0.0))
            .collect()
    }

    /// The fraction of the run's budget that the errors carried from window means, with those of
    /// the batches from single strokes, may amount to at a batch from `point` ending at cycle
    /// `end`: all of it once a pair's rate has measurably passed its peak (no carried error grows
    /// again), else the share of the cycles up to `end`, as the batches' shares add up.
    fn vested(&self, point: &Point, end: u64) -> f64 {
        if self.window_errors.past_peak(point) {
            1.0
        } else {
            (end as f64 / self.total_cycles as f64).min(1.0)
        }
    }

    /// The variance a batch of `cycles` may add: its share of (budget / 2z)^2.
    fn variance_share(&self, cycles: u64) -> f64 {
        (0.5 * self.budget / STATISTICAL_SIGMAS).powi(2) * cycles as f64 / self.total_cycles as f64
    }

    /// The longest batch from `point`, up to `longest`, whose variance fits its share (one cycle
    /// if none does). The variance over the share grows with the length, so bisect.
    /// From a window's mean, the batch may also take what the carried errors leave of the
    /// budget vested at its end ([`CycleJumper::vested`]; the errors made before it having
    /// decayed).
    fn statistical_length(&self, start: u64, point: &Point, longest: u64) -> u64 {
        let decay_rates = Self::decay_rates(point);
        let fits = |n: u64| {
            let variances = self.batch_variances(start, point, n);
            let largest = variances.iter().copied().fold(0.0, f64::max);
            largest <= self.variance_share(n)
                || point.averaged()
                    && self.statistical_variance + self.window_errors.at(point, &variances, &decay_rates).1
                        <= (0.5 * self.budget / STATISTICAL_SIGMAS).powi(2) * self.vested(point, start + n)
        };
        if fits(longest) {
            return longest;
        }
        let (mut good, mut bad) = (1, longest);
        while bad - good > 1 {
            let middle = good + (bad - good) / 2;
            if fits(middle) {
                good = middle;
            } else {
                bad = middle;
            }
        }
        good
    }

    /// Whether single strokes will do with per-stroke variances `scatter`: [`STATISTICAL_SIGMAS`]
    /// of it stay within the share per cycle of the systematic budget (Milne's estimate on equal
    /// steps differences three strokes, about N s of scatter, against a share of budget x N /
    /// cycles), and so within the variance share of a batch of two cycles.
    fn scatter_allows_single_strokes(&self, scatter: &[f64]) -> bool {
        let largest = scatter.iter().copied().fold(0.0, f64::max);
        STATISTICAL_SIGMAS * largest.sqrt() <= self.budget / self.total_cycles as f64
            && 4.0 * largest <= self.variance_share(2)
    }

    /// Keeps a window's scatter for the points to come, and pools it for the report.
    fn record_scatter(&mut self, strokes: usize, point: &Point, wear_variance: f64, scatter: Vec<f64>) {
        self.scatter = scatter;
        let mean_wear_mm = point.wear_mm.iter().copied().fold(0.0, f64::max);
        self.pool_relative_scatter(strokes - 3, mean_wear_mm, wear_variance);
    }

    /// Pools a relative scatter for the report: the largest block wear's variance per stroke
    /// over the square of the largest mean wear, with its degrees of freedom, where anything
    /// wears (at least 1e-3 of the largest wear per cycle measured: at a zero-wear end the ratio
    /// is of two roundoffs).
    fn pool_relative_scatter(&mut self, degrees: usize, mean_wear_mm: f64, variance: f64) {
        if mean_wear_mm > 1e-3 * self.largest_wear_mm {
            self.scatter_squares += degrees as f64 * variance / (mean_wear_mm * mean_wear_mm);
            self.scatter_degrees += degrees as f64;
        }
    }

    /// Takes a batch of `cycles` from `point` (the rig at `start`, worn by `worn_mm`): adds its
    /// variance, makes `point` the newest and the batch pending, and returns the worn heights at
    /// its end.
    fn jump(
        &mut self,
        start: u64,
        point: Point,
        cycles: u64,
        systematic_fraction: f64,
        worn_mm: &[f64],
    ) -> Vec<f64> {
        let variances = self.batch_variances(start, &point, cycles);
        let decay_rates = Self::decay_rates(&point);
        if point.averaged() {
            for (j, v) in variances.iter().enumerate() {
                self.window_errors.charge(j, 0.0, *v, decay_rates[j]);
            }
        } else {
            self.statistical_variance += variances.iter().copied().fold(0.0, f64::max);
        }
        let e = self.extrapolation(start, &point, cycles);
        let from_window = point.averaged();
        let n = cycles as f64;
        // Wear cannot run backwards: an extrapolated rate below zero (a block that just began to
        // stick) counts as zero.
        let worn = worn_mm
            .iter()
            .zip(point.wear_mm.iter().zip(&e.wear_slopes))
            .map(|(h, (w, slope))| h + n * (w + slope * e.offset).max(0.0))
            .collect();
        self.points.insert(0, point);
        self.points.truncate(2);
        self.pending = Some(Batch {
            cycles,
            from_window,
            decay_rates,
            systematic_fraction,
            offset: e.offset,
            rate_slopes: e.rate_slopes,
            slope_variance: e.slope_variance,
            slope_rate_covariance: e.slope_rate_covariance,
            between_strokes: e.between_strokes,
            order: e.order,
        });
        worn
    }

    /// Adds the last batch's estimate once the stroke at the run's final cycle has measured
    /// `wear_mm`, so that every batch is estimated, the last included.
    pub fn finish(&mut self, cycle: u64, wear_mm: &[f64], height_scale_mm: f64) {
        let stroke =
            Stroke { cycle, rates: watched_rates(wear_mm, height_scale_mm), wear_mm: wear_mm.to_vec() };
        let point = self.stroke_point(&stroke);
        let checked = self.pending.as_ref().map(|batch| self.check(batch, &point));
        self.commit(checked);
        self.window_errors.observe(&point, self.systematic_error, self.statistical_variance);
        // A window still open (a run that could not jump at all) reports its scatter too.
        if let Some(strokes) = self.window.take().filter(|s| s.len() >= WINDOW_MIN_STROKES) {
            let (point, scatter, wear_variance) = window_point(&strokes, Trend::of_window(strokes.len()));
            self.record_scatter(strokes.len(), &point, wear_variance, scatter);
        }
    }

    /// Measures the scatter of single-cycle strokes taken on from one state (`wear_mm` per
    /// stroke, the first at `first_cycle`) about a parabola (K - 3 degrees of freedom; on 16
    /// strokes of white scatter 95 % of estimates fall within 0.62 to 1.37 of it, from fourth
    /// differences within 0.44 to 1.63): the rig model's strokes after the run's last cycle, so
    /// that an engine whose run never needed a window reports its scatter too. The report only:
    /// a batch taken from single strokes before any window measured the scatter is counted
    /// without variance (charging it a scatter measured at another state put rapier-f32 and
    /// avian over their budgets on above_criterion and array8_heavy).
    pub fn measure_scatter(&mut self, first_cycle: u64, wear_mm: &[Vec<f64>], height_scale_mm: f64) {
        let strokes: Vec<Stroke> = (first_cycle..)
            .zip(wear_mm)
            .map(|(cycle, w)| Stroke { cycle, rates: watched_rates(w, height_scale_mm), wear_mm: w.clone() })
            .collect();
        for w in wear_mm {
            self.largest_wear_mm = w.iter().copied().fold(self.largest_wear_mm, f64::max);
        }
        let (point, _, wear_variance) = window_point(&strokes, Trend::Parabola);
        let mean_wear_mm = point.wear_mm.iter().copied().fold(0.0, f64::max);
        self.pool_relative_scatter(strokes.len() - 3, mean_wear_mm, wear_variance);
    }

    /// The largest wear per cycle of a block that any stroke measured [mm].
    pub fn largest_wear_mm(&self) -> f64 {
        self.largest_wear_mm
    }

    /// The estimated dH error the run may accumulate.
    pub fn budget(&self) -> f64 {
        self.budget
    }

    /// Whether the batch just taken, now that the stroke at `cycle` after it measured `wear_mm`,
    /// stayed within its share of the budget (budget x N / cycles). A batch of one cycle always
    /// does: it is exactly one step of the map (module docs). Batches from a window's mean are
    /// checked when the next window is complete, not here.
    pub fn batch_within_share(&self, cycle: u64, wear_mm: &[f64], height_scale_mm: f64) -> bool {
        match &self.pending {
            Some(batch) if batch.cycles > 1 && self.window.is_none() && !self.points[0].averaged() => {
                let stroke = Stroke {
                    cycle,
                    rates: watched_rates(wear_mm, height_scale_mm),
                    wear_mm: wear_mm.to_vec(),
                };
                let checked = self.check(batch, &self.stroke_point(&stroke));
                checked.error <= checked.share
            }
            _ => true,
        }
    }

    fn share(&self, cycles: u64) -> f64 {
        self.budget * cycles as f64 / self.total_cycles as f64
    }

    /// The error bound, in dH: the systematic estimates' sum plus [`STATISTICAL_SIGMAS`]
    /// standard deviations of the statistical part.
    pub fn estimated_error(&self) -> f64 {
        self.systematic_error() + self.statistical_error()
    }

    /// Sum of the systematic (curvature) estimates, in dH.
    pub fn systematic_error(&self) -> f64 {
        self.systematic_error.max(self.window_errors.largest_systematic)
    }

    /// [`STATISTICAL_SIGMAS`] standard deviations of the jumped cycles' summed scatter, in dH.
    pub fn statistical_error(&self) -> f64 {
        STATISTICAL_SIGMAS * self.statistical_variance.max(self.window_errors.largest_variance).sqrt()
    }

    /// The per-stroke scatter of the blocks' wear per cycle relative to the largest block's mean
    /// wear per cycle, pooled (root mean square by degrees of freedom) over the windows averaged
    /// and the strokes repeated at the end; zero if there were none where anything wears.
    pub fn relative_scatter(&self) -> f64 {
        if self.scatter_degrees > 0.0 {
            (self.scatter_squares / self.scatter_degrees).sqrt()
        } else {
            0.0
        }
    }
}

/// What a window's scatter is measured about.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Trend {
    /// A trend of degree three, from fourth differences (white scatter leaves them at variance
    /// 70 s^2): a short window, over which a fast run may curve to third order (eight cycles).
    Cubic,
    /// A least-squares parabola (K - 3 degrees of freedom).
    Parabola,
}

impl Trend {
    /// The jumper's windows: a parabola from [`SCATTER_WINDOW_STROKES`] strokes on.
    fn of_window(strokes: usize) -> Trend {
        if strokes < SCATTER_WINDOW_STROKES {
            Trend::Cubic
        } else {
            Trend::Parabola
        }
    }
}

/// A window of single-cycle strokes as one point: its centroid, mean rates and least-squares
/// slopes, with the variance of each mean and slope; the effective per-stroke variance of each
/// watched rate, measured about `trend` so that a rate that curves over the window is not read
/// as scatter; and the blocks' largest wear variance per stroke.
fn window_point(strokes: &[Stroke], trend: Trend) -> (Point, Vec<f64>, f64) {
    let k = strokes.len() as f64;
    let cycles: Vec<f64> = strokes.iter().map(|s| s.cycle as f64).collect();
    let centroid = cycles.iter().sum::<f64>() / k;
    // Polynomials orthogonal over the window's (symmetric) cycles: 1, x, x^2 - Sxx/K.
    let linear: Vec<f64> = cycles.iter().map(|c| c - centroid).collect();
    let sxx: f64 = linear.iter().map(|x| x * x).sum();
    let quadratic: Vec<f64> = linear.iter().map(|x| x * x - sxx / k).collect();
    let sqq: f64 = quadratic.iter().map(|q| q * q).sum();
    // Mean, slope, residual variance and lag-1 autocorrelation of one series.
    let fit = |series: &dyn Fn(&Stroke) -> f64| -> (f64, f64, f64, f64) {
        let values: Vec<f64> = strokes.iter().map(series).collect();
        let mean = values.iter().sum::<f64>() / k;
        let along =
            |basis: &[f64], norm: f64| basis.iter().zip(&values).map(|(b, v)| b * v).sum::<f64>() / norm;
        let (slope, curvature) = (along(&linear, sxx), along(&quadratic, sqq));
        let residuals: Vec<f64> = (0..strokes.len())
            .map(|j| values[j] - mean - slope * linear[j] - curvature * quadratic[j])
            .collect();
        let squares: f64 = residuals.iter().map(|e| e * e).sum();
        if trend == Trend::Cubic {
            let fourth: Vec<f64> =
                values.windows(5).map(|v| v[0] - 4.0 * v[1] + 6.0 * v[2] - 4.0 * v[3] + v[4]).collect();
            let variance = fourth.iter().map(|d| d * d).sum::<f64>() / (70.0 * fourth.len() as f64);
            return (mean, slope, variance, 0.0);
        }
        let lagged: f64 = residuals.windows(2).map(|e| e[0] * e[1]).sum();
        let rho = if squares > 0.0 { (lagged / squares).clamp(0.0, LARGEST_AUTOCORRELATION) } else { 0.0 };
        (mean, slope, squares / (k - 3.0), rho)
    };
    let watched: Vec<_> = (0..strokes[0].rates.len()).map(|i| fit(&|s| s.rates[i])).collect();
    let wear: Vec<_> = (0..strokes[0].wear_mm.len()).map(|i| fit(&|s| s.wear_mm[i])).collect();
    let scatter: Vec<f64> = watched.iter().map(|&(_, _, s2, rho)| s2 * (1.0 + rho) / (1.0 - rho)).collect();
    let point = Point {
        cycle: centroid,
        rates: watched.iter().map(|w| w.0).collect(),
        wear_mm: wear.iter().map(|w| w.0).collect(),
        variance: scatter.iter().map(|s| s / k).collect(),
        own_slopes: Some((
            watched.iter().map(|w| w.1).collect(),
            wear.iter().map(|w| w.1).collect(),
            scatter.iter().map(|s| s / sxx).collect(),
        )),
    };
    (point, scatter, wear.iter().map(|w| w.2).fold(0.0, f64::max))
}

/// The rates of the heights' differences in H per cycle: each later block's wear less the first
/// block's, over FT/kN (for a pair -dH's rate, whose size is all the estimate uses).
fn watched_rates(wear_mm: &[f64], height_scale_mm: f64) -> Vec<f64> {
    wear_mm[1..].iter().map(|w| (w - wear_mm[0]) / height_scale_mm).collect()
}

#[cfg(test)]
mod tests {
    use super::CycleJumper;
    use rand_chacha::rand_core::SeedableRng;
    use rand_distr::Distribution as _;

    /// Runs the jumper on known per-cycle wear `wear(n)` [mm] (height scale 1 mm) as the rig
    /// model does, a batch over its share taken again at half the length: (the jumper, worn
    /// heights, strokes taken).
    fn jump_through(
        budget: f64,
        cycles: u64,
        mut wear: impl FnMut(u64) -> [f64; 2],
    ) -> (CycleJumper, Vec<f64>, u64) {
        let (jumper, worn, strokes, _) = jump_through_states(budget, cycles, |n, _| wear(n));
        (jumper, worn, strokes)
    }

    /// As [`jump_through`], with the wear a function of the cycle and the worn heights, and the
    /// worn heights at each batch's end, by cycle.
    #[allow(clippy::type_complexity)]
    fn jump_through_states(
        budget: f64,
        cycles: u64,
        mut wear: impl FnMut(u64, &[f64]) -> [f64; 2],
    ) -> (CycleJumper, Vec<f64>, u64, Vec<(u64, Vec<f64>)>) {
        let mut jumper = CycleJumper::new(budget, cycles);
        let (mut cycle, mut worn, mut strokes) = (0, vec![0.0; 2], 0);
        let mut path = Vec::new();
        let mut measured = wear(0, &worn);
        while cycle < cycles {
            let before = jumper.clone();
            let (mut batch, mut next) = jumper.advance(cycle, &worn, &measured, 1.0, cycles - cycle);
            loop {
                assert!(batch >= 1 && batch <= cycles - cycle);
                strokes += 1;
                let after = wear(cycle + batch, &next);
                if jumper.batch_within_share(cycle + batch, &after, 1.0) {
                    (cycle, worn, measured) = (cycle + batch, next, after);
                    path.push((cycle, worn.clone()));
                    break;
                }
                jumper = before.clone();
                (batch, next) = jumper.advance(cycle, &worn, &measured, 1.0, batch / 2);
            }
        }
        jumper.finish(cycle, &measured, 1.0);
        (jumper, worn, strokes + 1, path)
    }

    #[test]
    fn a_zero_budget_simulates_every_stroke() {
        let (jumper, worn, strokes) = jump_through(0.0, 50, |_| [1e-3, 2e-3]);
        assert_eq!(strokes, 51, "one stroke per cycle, and the last state");
        assert_eq!(jumper.estimated_error(), 0.0);
        assert!((worn[0] - 0.05).abs() < 1e-15 && (worn[1] - 0.1).abs() < 1e-15, "{worn:?}");
    }

    #[test]
    fn constant_wear_is_jumped_exactly_with_batches_that_double() {
        let (jumper, worn, strokes) = jump_through(1e-3, 1 << 20, |_| [1e-6, 3e-6]);
        // 1, 2, 4, 8, ... doubling: about log2 of the run.
        assert!(strokes <= 22, "{strokes} strokes");
        assert!(jumper.relative_scatter() < 1e-12, "{}", jumper.relative_scatter());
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
        let wear = |n: u64| [1e-5 * (-(n as f64) / 3000.0).exp(), 0.0];
        let (jumper, worn, _) = jump_through(1e-4, 20_000, wear);
        let exact: f64 = (0..20_000).map(|n| wear(n)[0]).sum();
        assert!(jumper.estimated_error() <= 1e-4 * 1.5, "estimate {:e}", jumper.estimated_error());
        assert!((worn[0] - exact).abs() <= 1e-4, "error {:e}", (worn[0] - exact).abs());
    }

    /// Curved wear with a seeded relative scatter on each stroke's wear: (worn heights, the
    /// jumper, strokes), and the scatter-free sum.
    fn scattered(relative: f64, seed: u64) -> (Vec<f64>, CycleJumper, u64, f64) {
        let mean = |n: u64| [1e-6 * (1.0 + (-(n as f64) / 20_000.0).exp()), 4e-6];
        let normal = rand_distr::Normal::new(0.0, relative).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let cycles = 100_000;
        let (jumper, worn, strokes) = jump_through(1e-3, cycles, |n| {
            let [a, b] = mean(n);
            [a * (1.0 + normal.sample(&mut rng)), b * (1.0 + normal.sample(&mut rng))]
        });
        let exact: f64 = (0..cycles).map(|n| mean(n)[1] - mean(n)[0]).sum();
        (worn, jumper, strokes, exact)
    }

    #[test]
    fn scattered_wear_is_averaged_down_and_its_error_bounded() {
        let (_, clean, clean_strokes, _) = scattered(0.0, 1);
        // Without scatter no window is needed.
        assert!(clean.statistical_error() < 1e-8 && clean.relative_scatter() == 0.0, "{clean:?}");
        // The watched rate (b's wear less a's) scatters by s_e = 0.02 x sqrt(4^2 + 2^2) 1e-6 at
        // most; the Monte Carlo count of strokes (module docs) is cycles^2 (2 z s_e / budget)^2.
        let scatter = 0.02 * (16.0f64 + 4.0).sqrt() * 1e-6;
        let fewest = (1e5 * 2.0 * super::STATISTICAL_SIGMAS * scatter / 1e-3).powi(2);
        for seed in 1..=5 {
            let (worn, jumper, strokes, exact) = scattered(0.02, seed);
            let actual = ((worn[1] - worn[0]) - exact).abs();
            // Single strokes could not jump at all: each differs from its neighbour by ~1e-7 per
            // cycle, against a systematic share of 1e-8.
            assert!(
                (strokes as f64) < 5.0 * fewest,
                "seed {seed}: {strokes} strokes for 1e5 cycles, against {fewest:.0} at best ({clean_strokes} clean)"
            );
            assert!(
                actual <= jumper.estimated_error(),
                "seed {seed}: error {actual:.2e} against the estimate {:.2e}",
                jumper.estimated_error()
            );
            assert!(
                jumper.estimated_error() <= 1e-3,
                "seed {seed}: {:.2e} over the budget",
                jumper.estimated_error()
            );
            let measured = jumper.relative_scatter();
            assert!((measured / 0.02 - 1.0).abs() < 0.2, "seed {seed}: scatter {measured}");
        }
    }

    /// An autonomous pair like a rig's (the wear a function of the worn heights alone): block b
    /// sticks, block a wears at k (1 - h) with h its worn height, so dH approaches 1 with time
    /// constant 1/k = 5000 cycles; the wear scatters by 2 % as a rough function of the state,
    /// a seeded normal factor constant over each 1e-3 of h (about five cycles at the start,
    /// MuJoCo's plateaus), so that each seed is one engine.
    fn rough_decay(seed: u64) -> impl Fn(&[f64]) -> [f64; 2] {
        move |worn: &[f64]| {
            let plateau = (worn[0] / 1e-3).floor() as u64;
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed.wrapping_mul(1 << 32) ^ plateau);
            let factor = 1.0 + rand_distr::Normal::new(0.0, 0.02).unwrap().sample(&mut rng);
            [2e-4 * (1.0 - worn[0]).max(0.0) * factor, 0.0]
        }
    }

    #[test]
    fn errors_made_from_window_means_decay_with_the_rate_and_stay_bounded() {
        let cycles = 100_000;
        for seed in 1..=12 {
            let wear = rough_decay(seed);
            let (jumper, _, strokes, path) = jump_through_states(2e-3, cycles, |_, worn| wear(worn));
            // The engine's own trajectory, every cycle.
            let mut exact = vec![vec![0.0; 2]];
            for _ in 0..cycles {
                let h = exact.last().unwrap().clone();
                let w = wear(&h);
                exact.push(vec![h[0] + w[0], h[1] + w[1]]);
            }
            let worst = path
                .iter()
                .map(|(c, worn)| {
                    ((worn[1] - worn[0]) - (exact[*c as usize][1] - exact[*c as usize][0])).abs()
                })
                .fold(0.0, f64::max);
            eprintln!(
                "seed {seed}: {strokes} strokes, worst {worst:.2e}, estimate {:.2e} ({:.2e} + {:.2e}), scatter {:.3}",
                jumper.estimated_error(),
                jumper.systematic_error(),
                jumper.statistical_error(),
                jumper.relative_scatter()
            );
            assert!(worst <= jumper.estimated_error(), "seed {seed}: error {worst:.2e} over its estimate");
            // Carried as made, the same runs took 10600 to 11900 strokes (seeds 1 to 3).
            assert!(strokes <= 7000, "seed {seed}: {strokes} strokes: do the errors decay?");
            assert!(
                jumper.estimated_error() <= 2e-3,
                "seed {seed}: {:.2e} over the budget",
                jumper.estimated_error()
            );
        }
    }
}
