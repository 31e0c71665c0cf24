//! The per-cycle map in dimensionless form: Eq. 12 generalised to per-block parameters.
//!
//! With heights H = kN h / FT (Eq. 9, the rig's kN) and y = H_a - H_b, block a's load fraction is
//! affine in y (Eq. 5 generalised, see [`crate::analytic::dimensional::load_split_n`]):
//!
//!   f(y) = f0 - g y,   f0 = kN_a/(kN_a + kN_b) + kappa (o_a - o_b)/FT,   g = kappa/kN,
//!
//! with kappa = kN_a kN_b/(kN_a + kN_b), and each block wears (load fraction) x (slip fraction)
//! x Xs per cycle (Eq. 12, Xs of Eq. 10 per block, r = mu FT/(kL L)):
//!
//!   dH_a = Xs_a f (1 - r_a f),   dH_b = Xs_b (1 - f)(1 - r_b (1 - f)),
//!
//! each factor clamped to its physical range. With equal blocks and no offset, f = (1 - y)/2 and
//! 1 - r_a f = So*_a + (1 - So*_a) y, which is Eq. 12 as printed. Between the points where a clamp
//! engages both wear terms are quadratics in y, so one cycle costs two quadratic evaluations and no
//! clamping: this is what makes billion-cycle runs cheap. How y is iterated (an origin plus an
//! offset) is in [`MapState`].

use crate::scenario::{Params, Side};

/// Evaluates `$call` (an inlined loop of `mul_add`s) compiled for AVX2 and FMA when this CPU has
/// them, else as built for the baseline target (where each `mul_add` is a library call, about 4x
/// slower, with the same bits). Only the instructions differ: a fused multiply-add rounds once
/// either way.
macro_rules! with_fma {
    ($call:expr) => {{
        #[cfg(target_arch = "x86_64")]
        {
            #[target_feature(enable = "avx2,fma")]
            fn compiled_for_fma<R>(run: impl FnOnce() -> R) -> R {
                run()
            }
            if has_avx2_and_fma() {
                // SAFETY: the CPU has both features, checked just above.
                return unsafe {
                    compiled_for_fma(
                        #[inline(always)]
                        || $call,
                    )
                };
            }
        }
        $call
    }};
}

/// Whether this CPU runs the code compiled for `target_feature = "avx2,fma"`.
#[cfg(target_arch = "x86_64")]
fn has_avx2_and_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// c0 + c1 x + c2 x^2.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Quadratic {
    pub c0: f64,
    pub c1: f64,
    pub c2: f64,
}

impl Quadratic {
    /// Horner's rule with fused multiply-adds, c0 + x (c1 + c2 x), each `mul_add` rounding once:
    /// two dependent operations from x (8 clock cycles on x86-64). `mul_add` is fused on every
    /// machine (a library call where the CPU has no FMA), so results are bit-identical
    /// everywhere; `with_fma!` compiles the hot loops for the FMA instruction where there is one.
    #[inline(always)]
    pub fn eval(&self, x: f64) -> f64 {
        self.c2.mul_add(x, self.c1).mul_add(x, self.c0)
    }

    /// p(alpha - beta y) as a quadratic in y.
    fn of_affine(self, alpha: f64, beta: f64) -> Quadratic {
        Quadratic {
            c0: self.c0 + self.c1 * alpha + self.c2 * alpha * alpha,
            c1: -beta * (self.c1 + 2.0 * self.c2 * alpha),
            c2: self.c2 * beta * beta,
        }
    }

    /// p(origin + z) as a quadratic in z.
    #[inline(always)]
    pub fn about(self, origin: f64) -> Quadratic {
        Quadratic { c0: self.eval(origin), c1: self.slope(origin), c2: self.c2 }
    }

    /// d/dx at x.
    pub fn slope(&self, x: f64) -> f64 {
        self.c1 + 2.0 * self.c2 * x
    }

    /// self - o.
    pub fn minus(self, o: Quadratic) -> Quadratic {
        Quadratic { c0: self.c0 - o.c0, c1: self.c1 - o.c1, c2: self.c2 - o.c2 }
    }
}

/// A stretch of y on which no clamp changes state.
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    pub(super) y_lo: f64,
    pub(super) y_hi: f64,
    /// Change of y in one cycle, dH_a - dH_b.
    pub(super) increment: Quadratic,
    /// dH_a in one cycle (dH_b is dH_a less the change of y).
    pub(super) wear_a: Quadratic,
}

impl Piece {
    /// The piece's cycle as functions of the offset z = y - origin.
    fn about(&self, origin: f64) -> LocalCycle {
        let mut next_offset = self.increment.about(origin);
        next_offset.c1 += 1.0;
        LocalCycle { next_offset, wear_a: self.wear_a.about(origin) }
    }

    /// How many cycles z -> `next_offset`(z) from `offset` about `origin` surely start inside
    /// the piece, so that their checks, `y_lo <= origin + z < y_hi` in floating point, can be
    /// skipped without changing a bit of the result.
    ///
    /// Reasoned on the offset, with the cycle's coefficients as they are (their rounding is
    /// the iteration's own): every check passes while z, as a real number, lies in
    /// [y_lo - origin, next_down(y_hi) - origin], since rounding is monotone and the bounds are
    /// doubles. Let d be z's distance to the nearer end, taken one ulp inward, and M the largest
    /// |c0 + (c1 - 1) z + c2 z^2| (the change of z per cycle) on [z - d, z + d]: while n M < d,
    /// n cycles cannot leave that window. One rounded cycle is off by at most a few ulps of
    /// |c0| + |c1 z| + |c2 z^2|; M is widened by `ROUNDING_BOUND` times that, well over ten times
    /// the worst case, and d and M by as much again for their own rounding.
    #[inline(always)]
    fn cycles_surely_inside(&self, next_offset: &Quadratic, origin: f64, offset: f64) -> u64 {
        let lowest = (self.y_lo - origin).next_up();
        let highest = (self.y_hi.next_down() - origin).next_down();
        let distance = (offset - lowest).min(highest - offset);
        // A NaN state proves nothing.
        if distance.is_nan() || distance <= 0.0 {
            return 0;
        }
        let Quadratic { c0, c1, c2 } = *next_offset;
        let change = Quadratic { c0, c1: c1 - 1.0, c2 };
        let window = (offset - distance)..=(offset + distance);
        let mut largest_change = change.eval(*window.start()).abs().max(change.eval(*window.end()).abs());
        let vertex = -change.c1 / (2.0 * c2);
        if window.contains(&vertex) {
            largest_change = largest_change.max(change.eval(vertex).abs());
        }
        let z = offset.abs() + distance;
        let rounding_per_cycle = ROUNDING_BOUND * (c0.abs() + c1.abs() * z + c2.abs() * z * z);
        let reach = distance * (1.0 - ROUNDING_BOUND);
        let step = largest_change * (1.0 + ROUNDING_BOUND) + rounding_per_cycle;
        // `as` saturates: an infinite quotient gives u64::MAX, NaN gives 0.
        ((reach / step) as u64).saturating_sub(1)
    }
}

/// A relative bound on the roundings in [`Piece::cycles_surely_inside`]: about 90 units of
/// roundoff (2^-53), where the worst case is a handful.
const ROUNDING_BOUND: f64 = 1e-14;

/// Fewer sure cycles than this are run checked: finding them costs about as much.
const FEWEST_UNCHECKED_CYCLES: u64 = 16;

/// One cycle about an origin (see [`MapState`]): z -> next_offset(z), and each block's wear.
#[derive(Debug, Clone, Copy)]
struct LocalCycle {
    /// z + dy(origin + z) = c0 + z (c1 + c2 z), with c1 = 1 + dy'(origin): its rounding of the
    /// 1 weighs on z, which stays below ORIGIN_PERIOD cycles' change, not on y.
    next_offset: Quadratic,
    wear_a: Quadratic,
}

impl LocalCycle {
    /// One cycle: the offset moved, block a's wear added. The offset's chain goes first, so that
    /// its fused multiply-adds come first in program order: same bits, and 3.64 ms against 4.00 ms
    /// per 2^20 steady-wear cycles in `cargo bench` here.
    #[inline(always)]
    fn run(&self, offset: &mut f64, worn_a: &mut f64) {
        let z = *offset;
        *offset = self.next_offset.eval(z);
        *worn_a += self.wear_a.eval(z);
    }
}

/// Cycles between origins: the state's y is rounded once per period, not once per cycle.
pub const ORIGIN_PERIOD: u64 = 1024;

/// The map, prepared for one parameter set.
#[derive(Debug, Clone)]
pub struct DimensionlessMap {
    pieces: Vec<Piece>,
    load_at_zero: f64,
    load_slope: f64,
}

/// The map's state after `cycle` cycles: heights H of Eq. 9, each the sum of its wear (Eq. 4).
///
/// The difference y drives the map and is iterated on its own (not recomputed from two large,
/// nearly equal heights), as an origin plus an offset: every [`ORIGIN_PERIOD`] cycles y is rounded
/// once into a new origin, and in between the offset z = y - origin is iterated with the cycle
/// re-expanded about that origin. Two things follow. y rounds at ulp(y) once a period instead of
/// every cycle; and the cycle-to-cycle chain is two fused multiply-adds (8 clock cycles on
/// x86-64), not two and an add (12), which sets the speed of a billion-cycle run (docs/errata.md,
/// "The map's arithmetic"). The wear since the origin is summed the same way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapState {
    pub cycle: u64,
    piece: usize,
    origin: f64,
    origin_heights: [f64; 2],
    /// y - origin.
    offset: f64,
    /// Block a's wear since the origin; block b's is that less the offset (the change of y).
    worn_a: f64,
    /// Cycles since the origin, below [`ORIGIN_PERIOD`].
    since_origin: u64,
}

impl MapState {
    /// y = H_a - H_b.
    pub fn height_difference(&self) -> f64 {
        self.origin + self.offset
    }

    /// H_a and H_b.
    pub fn heights(&self) -> [f64; 2] {
        [self.origin_heights[0] + self.worn_a, self.origin_heights[1] + (self.worn_a - self.offset)]
    }

    /// Moves the state `cycles` on, y by `change` and H_a by `wear_a` (H_b by `wear_a - change`),
    /// on its piece: a step taken other than cycle by cycle ([`super::macro_steps`]). The new y
    /// is the new origin.
    pub(super) fn jump(&mut self, cycles: u64, change: f64, wear_a: f64) {
        self.move_origin();
        self.cycle += cycles;
        self.origin_heights[0] += wear_a;
        self.origin_heights[1] += wear_a - change;
        self.origin += change;
    }

    /// Ends a period: y and the heights are rounded into the new origin.
    fn move_origin(&mut self) {
        (self.origin, self.origin_heights) = (self.height_difference(), self.heights());
        (self.offset, self.worn_a, self.since_origin) = (0.0, 0.0, 0);
    }
}

impl DimensionlessMap {
    pub fn new(p: &Params) -> DimensionlessMap {
        let [a, b] = &p.blocks;
        let (ka, kb) = (a.normal_stiffness_n_per_mm, b.normal_stiffness_n_per_mm);
        let kappa = p.load_transfer_stiffness_n_per_mm();
        let load_at_zero =
            ka / (ka + kb) + kappa * (a.height_offset_mm - b.height_offset_mm) / p.total_load_n;
        let load_slope = kappa / p.reference_normal_stiffness_n_per_mm;
        let (xa, xb) = (p.wear_potential(Side::A), p.wear_potential(Side::B));
        let (ra, rb) = (p.traction_ratio(Side::A), p.traction_ratio(Side::B));

        // Load fractions where a clamp engages: lift-off of either block, and full stick of a
        // (r_a f = 1) or of b (r_b (1 - f) = 1).
        let mut breaks_f = vec![0.0, 1.0];
        if ra > 0.0 {
            breaks_f.push(1.0 / ra);
        }
        if rb > 0.0 {
            breaks_f.push(1.0 - 1.0 / rb);
        }
        let mut breaks_y: Vec<f64> = breaks_f.iter().map(|f| (load_at_zero - f) / load_slope).collect();
        breaks_y.sort_by(f64::total_cmp);
        breaks_y.dedup();

        let mut bounds = vec![f64::NEG_INFINITY];
        bounds.extend(&breaks_y);
        bounds.push(f64::INFINITY);
        let pieces = bounds
            .windows(2)
            .map(|w| {
                let (lo, hi) = (w[0], w[1]);
                let probe = match (lo.is_finite(), hi.is_finite()) {
                    (true, true) => 0.5 * (lo + hi),
                    (false, true) => hi - 1.0,
                    (true, false) => lo + 1.0,
                    (false, false) => 0.0,
                };
                let f = load_at_zero - load_slope * probe;
                let (wear_a_f, wear_b_f) = wear_in_load_fraction(f, xa, xb, ra, rb);
                let wear_a = wear_a_f.of_affine(load_at_zero, load_slope);
                let wear_b = wear_b_f.of_affine(load_at_zero, load_slope);
                Piece { y_lo: lo, y_hi: hi, increment: wear_a.minus(wear_b), wear_a }
            })
            .collect();
        DimensionlessMap { pieces, load_at_zero, load_slope }
    }

    /// The piece `state` is on.
    pub(super) fn piece_of(&self, state: &MapState) -> &Piece {
        &self.pieces[state.piece]
    }

    /// Unworn blocks at cycle 0.
    pub fn start(&self) -> MapState {
        MapState {
            cycle: 0,
            piece: self.locate(0.0),
            origin: 0.0,
            origin_heights: [0.0, 0.0],
            offset: 0.0,
            worn_a: 0.0,
            since_origin: 0,
        }
    }

    /// Block a's load fraction FN_a/FT at height difference y, clamped to [0, 1].
    pub fn load_fraction_a(&self, height_difference: f64) -> f64 {
        (self.load_at_zero - self.load_slope * height_difference).clamp(0.0, 1.0)
    }

    /// d(y_{n+1})/d(y_n) - 1 at height difference y: the per-cycle growth of a small
    /// perturbation of a fixed point at y (positive: the fixed point repels, it is unstable).
    pub fn growth_rate_per_cycle(&self, height_difference: f64) -> f64 {
        self.pieces[self.locate(height_difference)].increment.slope(height_difference)
    }

    /// The change of y and block a's wear in one cycle, as quadratics in y, on the piece (the
    /// stretch where no clamp changes) that holds y.
    pub fn cycle_at(&self, height_difference: f64) -> (Quadratic, Quadratic) {
        let piece = &self.pieces[self.locate(height_difference)];
        (piece.increment, piece.wear_a)
    }

    /// Runs up to `cycles` cycles and returns how many ran. It returns early, with the state moved
    /// to its new piece, when a clamp engages or releases (a block starts or stops sticking, or
    /// lifts off): callers record those moments.
    pub fn advance(&self, state: &mut MapState, cycles: u64) -> u64 {
        with_fma!(self.advance_portable::<true>(state, cycles))
    }

    /// [`advance`](Self::advance) as built for the baseline target; with `SKIP_SURE_CHECKS`
    /// false, every cycle's piece check is made (the tests' reference).
    #[inline(always)]
    fn advance_portable<const SKIP_SURE_CHECKS: bool>(&self, state: &mut MapState, cycles: u64) -> u64 {
        let piece = self.pieces[state.piece];
        let mut local = piece.about(state.origin);
        let mut done = 0;
        while done < cycles {
            let run = (cycles - done).min(ORIGIN_PERIOD - state.since_origin);
            let (origin, mut z, mut worn_a) = (state.origin, state.offset, state.worn_a);
            let mut ran = 0;
            // Cycles sure to stay in the piece run without its check (the same operations).
            if SKIP_SURE_CHECKS {
                while ran + FEWEST_UNCHECKED_CYCLES <= run {
                    let sure = piece.cycles_surely_inside(&local.next_offset, origin, z).min(run - ran);
                    if sure < FEWEST_UNCHECKED_CYCLES {
                        break;
                    }
                    (0..sure).for_each(|_| local.run(&mut z, &mut worn_a));
                    ran += sure;
                }
            }
            while ran < run && (piece.y_lo..piece.y_hi).contains(&(origin + z)) {
                local.run(&mut z, &mut worn_a);
                ran += 1;
            }
            (state.offset, state.worn_a) = (z, worn_a);
            state.since_origin += ran;
            state.cycle += ran;
            done += ran;
            if state.since_origin == ORIGIN_PERIOD {
                state.move_origin();
                local = piece.about(state.origin);
            }
            if ran < run {
                state.piece = self.locate(state.height_difference());
                break;
            }
        }
        done
    }

    /// Runs [`LANES`] independent maps together for up to `cycles` cycles each, interleaved in one
    /// loop so that their dependency chains overlap (one chain alone waits on its floating-point
    /// latency). Each lane does exactly what [`advance`](Self::advance) does, in the same order of
    /// operations, so its state is bit-identical; a lane whose clamp changes stops there (it is
    /// moved to its new piece) while the others go on. Lanes with `active[i] == false` stay put.
    /// Returns the cycles each lane ran.
    pub fn advance_lanes(
        maps: [&DimensionlessMap; LANES],
        states: &mut [MapState; LANES],
        active: [bool; LANES],
        cycles: u64,
    ) -> [u64; LANES] {
        with_fma!(Self::advance_lanes_portable(maps, states, active, cycles))
    }

    #[inline(always)]
    fn advance_lanes_portable(
        maps: [&DimensionlessMap; LANES],
        states: &mut [MapState; LANES],
        active: [bool; LANES],
        cycles: u64,
    ) -> [u64; LANES] {
        // Fast path: blocks of ORIGIN_PERIOD cycles stepped unconditionally, each lane's piece
        // bounds checked beside its chain (unless every lane is sure to stay inside, see
        // `Lanes::run`). A block is kept only if every active lane stayed in its
        // piece throughout (then it is exactly what `advance` would have done); otherwise it is
        // undone, and each lane finishes the cycles alone through `advance`, stopping at its
        // clamp change.
        let mut lanes = Lanes::of(maps.map(|m| &m.pieces[..]), states);
        let mut done = [0u64; LANES];
        let mut remaining = cycles;
        while remaining >= ORIGIN_PERIOD {
            let saved = lanes.state;
            let inside = lanes.period(active);
            if (0..LANES).any(|i| active[i] && !inside[i]) {
                lanes.state = saved;
                break;
            }
            remaining -= ORIGIN_PERIOD;
            (0..LANES).for_each(|i| done[i] += ORIGIN_PERIOD);
        }
        for i in (0..LANES).filter(|&i| active[i]) {
            lanes.state.store(i, done[i], &mut states[i]);
            done[i] += maps[i].advance_portable::<true>(&mut states[i], remaining);
        }
        std::array::from_fn(|i| if active[i] { done[i] } else { 0 })
    }

    /// Runs until `state` reaches `cycle` (through any clamp changes).
    pub fn run_to(&self, state: &mut MapState, cycle: u64) {
        while state.cycle < cycle {
            let more = cycle - state.cycle;
            self.advance(state, more);
        }
    }

    /// Runs exactly one cycle.
    pub fn step(&self, state: &mut MapState) {
        while self.advance(state, 1) == 0 {}
    }

    fn locate(&self, y: f64) -> usize {
        assert!(!y.is_nan(), "the height difference became NaN");
        self.pieces.iter().position(|p| y >= p.y_lo && y < p.y_hi).unwrap_or(self.pieces.len() - 1)
    }
}

/// Maps run together by [`DimensionlessMap::advance_lanes`]: four fill one AVX2 vector.
pub const LANES: usize = 4;

/// Lanes run together: each one's current piece and its state, one array per quantity so that
/// the lanes share vector registers.
struct Lanes<'a> {
    pieces: [&'a Piece; LANES],
    y_lo: [f64; LANES],
    y_hi: [f64; LANES],
    state: LaneStates,
}

/// [`MapState`] for every lane, with each lane's [`LocalCycle`] about its origin.
#[derive(Clone, Copy)]
struct LaneStates {
    origin: [f64; LANES],
    origin_heights: [[f64; LANES]; 2],
    offset: [f64; LANES],
    worn_a: [f64; LANES],
    since_origin: [u64; LANES],
    /// c0, c1, c2 of each lane's next_offset and wear_a.
    next_offset: [[f64; LANES]; 3],
    wear_a: [[f64; LANES]; 3],
}

impl LaneStates {
    /// Writes lane `i` back into its state, `cycles` cycles on (its piece is unchanged).
    fn store(&self, i: usize, cycles: u64, state: &mut MapState) {
        state.cycle += cycles;
        state.origin = self.origin[i];
        state.origin_heights = [self.origin_heights[0][i], self.origin_heights[1][i]];
        state.offset = self.offset[i];
        state.worn_a = self.worn_a[i];
        state.since_origin = self.since_origin[i];
    }
}

impl<'a> Lanes<'a> {
    fn of(pieces: [&'a [Piece]; LANES], states: &[MapState; LANES]) -> Lanes<'a> {
        let lane = |f: &dyn Fn(&MapState) -> f64| -> [f64; LANES] { std::array::from_fn(|i| f(&states[i])) };
        let zeros = [[0.0; LANES]; 3];
        let pieces: [&Piece; LANES] = std::array::from_fn(|i| &pieces[i][states[i].piece]);
        let mut lanes = Lanes {
            pieces,
            y_lo: std::array::from_fn(|i| pieces[i].y_lo),
            y_hi: std::array::from_fn(|i| pieces[i].y_hi),
            state: LaneStates {
                origin: lane(&|s| s.origin),
                origin_heights: [lane(&|s| s.origin_heights[0]), lane(&|s| s.origin_heights[1])],
                offset: lane(&|s| s.offset),
                worn_a: lane(&|s| s.worn_a),
                since_origin: std::array::from_fn(|i| states[i].since_origin),
                next_offset: zeros,
                wear_a: zeros,
            },
        };
        (0..LANES).for_each(|i| lanes.expand_about_origin(i));
        lanes
    }

    /// Lane `i`'s cycle about its current origin, as [`Piece::about`] gives it.
    fn expand_about_origin(&mut self, i: usize) {
        let local = self.pieces[i].about(self.state.origin[i]);
        let st = &mut self.state;
        for (to, q) in [(&mut st.next_offset, local.next_offset), (&mut st.wear_a, local.wear_a)] {
            (to[0][i], to[1][i], to[2][i]) = (q.c0, q.c1, q.c2);
        }
    }

    /// [`ORIGIN_PERIOD`] cycles of every lane, unconditionally, each lane moving its origin where
    /// `advance` would (once in the period: its cycles since the origin are the same at the end).
    /// Returns, per lane, whether it started every cycle inside its piece (for active lanes).
    #[inline(always)]
    fn period(&mut self, active: [bool; LANES]) -> [bool; LANES] {
        let due: [u64; LANES] = std::array::from_fn(|i| ORIGIN_PERIOD - self.state.since_origin[i]);
        let mut ends = [0; LANES + 1];
        ends[..LANES].copy_from_slice(&due);
        ends[LANES] = ORIGIN_PERIOD;
        ends.sort_unstable();
        let (mut inside, mut at) = ([true; LANES], 0);
        for end in ends {
            if end == at {
                continue;
            }
            let ran = self.run(end - at, active);
            inside = std::array::from_fn(|i| inside[i] & ran[i]);
            at = end;
            for i in (0..LANES).filter(|&i| due[i] == end) {
                let st = &mut self.state;
                // MapState::move_origin's operations.
                st.origin_heights[0][i] += st.worn_a[i];
                st.origin_heights[1][i] += st.worn_a[i] - st.offset[i];
                st.origin[i] += st.offset[i];
                (st.offset[i], st.worn_a[i]) = (0.0, 0.0);
                self.expand_about_origin(i);
            }
        }
        inside
    }

    /// `cycles` cycles of every lane about its origin. Returns, per lane, whether it started
    /// every one inside its piece (for active lanes). The checks are left out where every active
    /// lane is sure to stay inside ([`Piece::cycles_surely_inside`]).
    #[inline(always)]
    fn run(&mut self, cycles: u64, active: [bool; LANES]) -> [bool; LANES] {
        let st = &self.state;
        let sure = (0..LANES).filter(|&i| active[i]).all(|i| {
            let next_offset =
                Quadratic { c0: st.next_offset[0][i], c1: st.next_offset[1][i], c2: st.next_offset[2][i] };
            self.pieces[i].cycles_surely_inside(&next_offset, st.origin[i], st.offset[i]) >= cycles
        });
        #[cfg(target_arch = "x86_64")]
        if has_avx2_and_fma() {
            // SAFETY: the CPU has both features, checked just above.
            return unsafe {
                if sure {
                    self.run_avx2::<false>(cycles)
                } else {
                    self.run_avx2::<true>(cycles)
                }
            };
        }
        if sure {
            self.run_portable::<false>(cycles)
        } else {
            self.run_portable::<true>(cycles)
        }
    }

    /// The loop of [`DimensionlessMap::advance`], lane by lane, with each cycle's piece check
    /// if `CHECK` (else every lane counts as inside).
    #[inline(always)]
    fn run_portable<const CHECK: bool>(&mut self, cycles: u64) -> [bool; LANES] {
        let eval = |c: &[[f64; LANES]; 3], i: usize, z: f64| c[2][i].mul_add(z, c[1][i]).mul_add(z, c[0][i]);
        let st = &mut self.state;
        let mut inside = [true; LANES];
        for _ in 0..cycles {
            for (i, inside) in inside.iter_mut().enumerate() {
                let z = st.offset[i];
                if CHECK {
                    *inside &= (self.y_lo[i]..self.y_hi[i]).contains(&(st.origin[i] + z));
                }
                st.worn_a[i] += eval(&st.wear_a, i, z);
                st.offset[i] = eval(&st.next_offset, i, z);
            }
        }
        inside
    }

    /// The same operations in the same order as [`run_portable`](Self::run_portable), four lanes
    /// to a vector: an add, a comparison and a fused multiply-add round alike in either form.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn run_avx2<const CHECK: bool>(&mut self, cycles: u64) -> [bool; LANES] {
        use std::arch::x86_64::*;
        // SAFETY: every pointer is to a [f64; 4], which an unaligned 256-bit load or store covers.
        let load = |a: &[f64; LANES]| unsafe { _mm256_loadu_pd(a.as_ptr()) };
        let store = |a: &mut [f64; LANES], v| unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
        let quadratic = |c: &[[f64; LANES]; 3]| [load(&c[0]), load(&c[1]), load(&c[2])];
        let eval = |c: &[__m256d; 3], z| _mm256_fmadd_pd(_mm256_fmadd_pd(c[2], z, c[1]), z, c[0]);
        let st = &mut self.state;
        let (lo, hi, origin) = (load(&self.y_lo), load(&self.y_hi), load(&st.origin));
        let (next_offset, wear_a) = (quadratic(&st.next_offset), quadratic(&st.wear_a));
        let (mut z, mut worn_a) = (load(&st.offset), load(&st.worn_a));
        let mut inside = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
        for _ in 0..cycles {
            if CHECK {
                let y = _mm256_add_pd(origin, z);
                let in_piece =
                    _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(y, lo), _mm256_cmp_pd::<_CMP_LT_OQ>(y, hi));
                inside = _mm256_and_pd(inside, in_piece);
            }
            worn_a = _mm256_add_pd(worn_a, eval(&wear_a, z));
            z = eval(&next_offset, z);
        }
        store(&mut st.offset, z);
        store(&mut st.worn_a, worn_a);
        let mask = _mm256_movemask_pd(inside);
        std::array::from_fn(|i| mask & (1 << i) != 0)
    }
}

/// dH_a and dH_b per cycle as quadratics in block a's load fraction f, with the clamps that hold
/// at `f` (Eq. 12: Xs x load fraction x slip fraction).
fn wear_in_load_fraction(f: f64, xa: f64, xb: f64, ra: f64, rb: f64) -> (Quadratic, Quadratic) {
    let constant = |c: f64| Quadratic { c0: c, c1: 0.0, c2: 0.0 };
    if f <= 0.0 {
        return (constant(0.0), constant(xb * (1.0 - rb).max(0.0)));
    }
    if f >= 1.0 {
        return (constant(xa * (1.0 - ra).max(0.0)), constant(0.0));
    }
    let wear_a = if ra * f < 1.0 { Quadratic { c0: 0.0, c1: xa, c2: -xa * ra } } else { constant(0.0) };
    // (1 - f)(1 - rb (1 - f)) = (1 - rb) + (2 rb - 1) f - rb f^2
    let wear_b = if rb * (1.0 - f) < 1.0 {
        Quadratic { c0: xb * (1.0 - rb), c1: xb * (2.0 * rb - 1.0), c2: -xb * rb }
    } else {
        constant(0.0)
    };
    (wear_a, wear_b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn steady_and_zero_wear_maps() -> [DimensionlessMap; LANES] {
        std::array::from_fn(|k| {
            let mut s = Scenario::table1();
            s.blocks[1].friction = [0.40, 0.95, 0.52, 0.48][k];
            s.blocks[0].friction = s.blocks[1].friction - 0.05;
            DimensionlessMap::new(&s.params())
        })
    }

    /// The loops compiled for FMA give the same bits as the baseline build, in which each
    /// `mul_add` is the library's correctly rounded fma.
    #[test]
    fn the_fma_loops_give_the_bits_of_the_baseline_build() {
        for map in &steady_and_zero_wear_maps() {
            let (mut fast, mut baseline) = (map.start(), map.start());
            for _ in 0..20 {
                map.advance(&mut fast, 997);
                map.advance_portable::<true>(&mut baseline, 997);
            }
            assert_eq!(fast, baseline);
        }
        let maps = steady_and_zero_wear_maps();
        let states: [MapState; LANES] = std::array::from_fn(|i| maps[i].start());
        let pieces = std::array::from_fn(|i| &maps[i].pieces[..]);
        let (mut fast, mut baseline) = (Lanes::of(pieces, &states), Lanes::of(pieces, &states));
        for cycles in [1, 63, 64, 200, 5] {
            let (inside_fast, inside_baseline) =
                (fast.run(cycles, [true; LANES]), baseline.run_portable::<true>(cycles));
            assert_eq!(inside_fast, inside_baseline);
            assert_eq!(
                (fast.state.offset, fast.state.worn_a),
                (baseline.state.offset, baseline.state.worn_a)
            );
        }
    }

    /// Lanes at different points of their origin period (one stopped at a clamp change, the
    /// others not) still move each origin where a run alone would.
    #[test]
    fn lanes_out_of_phase_match_runs_alone() {
        let maps = steady_and_zero_wear_maps();
        let refs: [&DimensionlessMap; LANES] = std::array::from_fn(|i| &maps[i]);
        let mut states: [MapState; LANES] = std::array::from_fn(|i| maps[i].start());
        let mut alone = states;
        for (i, cycles) in [5, 17, 40, 63].into_iter().enumerate() {
            maps[i].advance(&mut states[i], cycles);
            maps[i].advance(&mut alone[i], cycles);
        }
        for _ in 0..30 {
            let done = DimensionlessMap::advance_lanes(refs, &mut states, [true; LANES], 1000);
            for i in 0..LANES {
                let mut left = done[i];
                while left > 0 {
                    left -= maps[i].advance(&mut alone[i], left);
                }
            }
            // The run alone moves to its new piece only on its next call; all else is the same.
            let iterated =
                |s: &MapState| (s.cycle, s.origin, s.offset, s.origin_heights, s.worn_a, s.since_origin);
            assert_eq!(states.map(|s| iterated(&s)), alone.map(|s| iterated(&s)));
        }
    }

    /// Rigs that cross pieces (both terminal states, lift-off, offsets, Xs up to 0.3) and
    /// ones that do not.
    fn rigs_over_the_regimes() -> Vec<DimensionlessMap> {
        let mut maps = Vec::new();
        for mu_b in [0.15, 0.40, 0.50, 0.52, 0.80, 0.95] {
            for dmu in [-0.05, 0.0, 0.01, 0.10] {
                for wear_rate in [1e-9, 1e-6, 1e-5, 1e-4, 6e-3] {
                    for (kn_b, offset_mm) in [(100.0, 0.0), (150.0, 0.002)] {
                        let mut s = Scenario::table1();
                        (s.blocks[1].friction, s.blocks[0].friction) = (mu_b, mu_b - dmu);
                        s.rig.wear_rate_mm3_per_n_mm = wear_rate;
                        (s.blocks[1].normal_stiffness_n_per_mm, s.blocks[0].height_offset_mm) =
                            (Some(kn_b), offset_mm);
                        maps.push(DimensionlessMap::new(&s.params()));
                    }
                }
            }
        }
        maps
    }

    /// Skipping the checks of cycles sure to stay in their piece changes no bit: every call
    /// stops at the same cycle, with the same state, as checking every cycle; over calls of
    /// many lengths, and with the lanes' unchecked loops as well.
    #[test]
    fn skipping_the_checks_of_sure_cycles_changes_no_bit() {
        let sure_from = |map: &DimensionlessMap, s: &MapState| {
            let piece = &map.pieces[s.piece];
            piece.cycles_surely_inside(&piece.about(s.origin).next_offset, s.origin, s.offset)
        };
        let maps = rigs_over_the_regimes();
        let (mut cycles, mut sure_at_calls, mut piece_changes) = (0, 0, 0);
        for map in &maps {
            let (mut skipping, mut checking) = (map.start(), map.start());
            let mut length = 1u64;
            while skipping.cycle < 300_000 {
                length = (length * 7919 + 13) % 40_000 + 1;
                sure_at_calls += sure_from(map, &skipping).min(length);
                let ran = map.advance(&mut skipping, length);
                assert_eq!(ran, map.advance_portable::<false>(&mut checking, length));
                assert_eq!(skipping, checking);
                cycles += ran;
                piece_changes += u64::from(ran < length);
            }
        }
        // Both paths were taken: many cycles were sure, and runs crossed pieces.
        assert!(sure_at_calls > cycles / 4, "{sure_at_calls} of {cycles} cycles sure");
        assert!(piece_changes > 100, "{piece_changes} piece changes");

        let mut groups_sure = [0, 0];
        for group in maps.chunks_exact(LANES) {
            let states: [MapState; LANES] = std::array::from_fn(|i| group[i].start());
            let pieces = std::array::from_fn(|i| &group[i].pieces[..]);
            let (mut skipping, mut checking) = (Lanes::of(pieces, &states), Lanes::of(pieces, &states));
            groups_sure[usize::from((0..LANES).all(|i| sure_from(&group[i], &states[i]) >= 1000))] += 1;
            for cycles in [1000, 24, 5000, 3] {
                // Lanes run on unconditionally past their pieces (and may reach NaN): compare bits.
                let bits = |l: &Lanes| (l.state.offset.map(f64::to_bits), l.state.worn_a.map(f64::to_bits));
                let inside = skipping.run(cycles, [true; LANES]);
                assert_eq!(inside, checking.run_portable::<true>(cycles));
                assert_eq!(bits(&skipping), bits(&checking));
            }
        }
        assert!(groups_sure[0] > 0 && groups_sure[1] > 0, "lane groups unsure and sure: {groups_sure:?}");
    }
}
