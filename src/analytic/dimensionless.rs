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
//! clamping: this is what makes billion-cycle runs cheap.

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
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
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

/// c0 + c1 x + c2 x^2.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Quadratic {
    pub c0: f64,
    pub c1: f64,
    pub c2: f64,
}

impl Quadratic {
    /// Horner's rule with fused multiply-adds, c0 + x (c1 + c2 x), each `mul_add` rounding once.
    /// From x that is two fused operations (8 clock cycles on x86-64 against 12 for the
    /// (c0 + c1 x) + c2 (x x) of earlier versions), which sets the speed of a billion-cycle run;
    /// its rounding error against a double-double iteration is the same (docs/errata.md, "The
    /// map's arithmetic"). `mul_add` is fused on every machine (a library call where the CPU has
    /// no FMA), so results are bit-identical everywhere; `with_fma!` compiles the hot loops for
    /// the FMA instruction where the CPU has one.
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

    /// d/dx at x.
    fn slope(&self, x: f64) -> f64 {
        self.c1 + 2.0 * self.c2 * x
    }

    fn minus(self, o: Quadratic) -> Quadratic {
        Quadratic { c0: self.c0 - o.c0, c1: self.c1 - o.c1, c2: self.c2 - o.c2 }
    }
}

/// A stretch of y on which no clamp changes state.
#[derive(Debug, Clone, Copy)]
struct Piece {
    y_lo: f64,
    y_hi: f64,
    /// Change of y in one cycle, dH_a - dH_b. Added to y rather than folded into a quadratic for
    /// the new y: folding puts 1 + O(Xs) in a coefficient, whose rounding would bias every cycle.
    increment: Quadratic,
    /// dH_a and dH_b in one cycle.
    wear_a: Quadratic,
    wear_b: Quadratic,
}

/// The map, prepared for one parameter set.
#[derive(Debug, Clone)]
pub struct DimensionlessMap {
    pieces: Vec<Piece>,
    load_at_zero: f64,
    load_slope: f64,
}

/// The map's state after `cycle` cycles: heights H of Eq. 9, each the sum of its wear (Eq. 4).
/// The difference y is iterated on its own (it alone drives the map), so it is not recomputed
/// from two large, nearly equal heights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapState {
    pub cycle: u64,
    /// y = H_a - H_b.
    pub height_difference: f64,
    pub heights: [f64; 2],
    piece: usize,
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
                Piece { y_lo: lo, y_hi: hi, increment: wear_a.minus(wear_b), wear_a, wear_b }
            })
            .collect();
        DimensionlessMap { pieces, load_at_zero, load_slope }
    }

    /// Unworn blocks at cycle 0.
    pub fn start(&self) -> MapState {
        self.state_at(0, 0.0, [0.0, 0.0])
    }

    /// A state to resume from (for example a recorded sample).
    pub fn state_at(&self, cycle: u64, height_difference: f64, heights: [f64; 2]) -> MapState {
        MapState { cycle, height_difference, heights, piece: self.locate(height_difference) }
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

    /// Runs up to `cycles` cycles and returns how many ran. It returns early, with the state moved
    /// to its new piece, when a clamp engages or releases (a block starts or stops sticking, or
    /// lifts off): callers record those moments.
    pub fn advance(&self, state: &mut MapState, cycles: u64) -> u64 {
        with_fma!(self.advance_portable(state, cycles))
    }

    #[inline(always)]
    fn advance_portable(&self, state: &mut MapState, cycles: u64) -> u64 {
        let piece = self.pieces[state.piece];
        let (mut y, [mut height_a, mut height_b]) = (state.height_difference, state.heights);
        let mut done = 0;
        while done < cycles && y >= piece.y_lo && y < piece.y_hi {
            height_a += piece.wear_a.eval(y);
            height_b += piece.wear_b.eval(y);
            y += piece.increment.eval(y);
            done += 1;
        }
        state.cycle += done;
        state.height_difference = y;
        state.heights = [height_a, height_b];
        if done < cycles {
            state.piece = self.locate(y);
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
        let pieces: [Piece; LANES] = std::array::from_fn(|i| maps[i].pieces[states[i].piece]);
        let mut y: [f64; LANES] = std::array::from_fn(|i| states[i].height_difference);
        let mut height_a: [f64; LANES] = std::array::from_fn(|i| states[i].heights[0]);
        let mut height_b: [f64; LANES] = std::array::from_fn(|i| states[i].heights[1]);
        let mut done = [0u64; LANES];
        // Fast path: blocks of cycles stepped unconditionally, each lane's piece bounds checked
        // beside its chain. A block is kept only if every active lane stayed in its piece
        // throughout (then it is exactly what the careful loop below would have done);
        // otherwise it is undone and the careful loop takes over.
        let lanes = LanePieces::of(&pieces);
        let mut remaining = cycles;
        while remaining >= LANE_BLOCK {
            let saved = (y, height_a, height_b);
            let inside = lanes.block(&mut y, &mut height_a, &mut height_b);
            if (0..LANES).all(|i| inside[i] || !active[i]) {
                for i in 0..LANES {
                    if active[i] {
                        done[i] += LANE_BLOCK;
                    } else {
                        (y[i], height_a[i], height_b[i]) = (saved.0[i], saved.1[i], saved.2[i]);
                    }
                }
                remaining -= LANE_BLOCK;
            } else {
                (y, height_a, height_b) = saved;
                break;
            }
        }
        // Careful loop: a lane stops at the first cycle it starts outside its piece.
        let mut running = active;
        for _ in 0..remaining {
            let mut any = false;
            for i in 0..LANES {
                let p = &pieces[i];
                let inside = running[i] && y[i] >= p.y_lo && y[i] < p.y_hi;
                let (a, b, next) = (
                    height_a[i] + p.wear_a.eval(y[i]),
                    height_b[i] + p.wear_b.eval(y[i]),
                    y[i] + p.increment.eval(y[i]),
                );
                if inside {
                    (height_a[i], height_b[i], y[i]) = (a, b, next);
                    done[i] += 1;
                }
                running[i] = inside;
                any |= inside;
            }
            if !any {
                break;
            }
        }
        for i in 0..LANES {
            let state = &mut states[i];
            state.cycle += done[i];
            state.height_difference = y[i];
            state.heights = [height_a[i], height_b[i]];
            if active[i] && done[i] < cycles {
                state.piece = maps[i].locate(y[i]);
            }
        }
        done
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

/// Cycles the lanes' fast path steps between checks that every lane is still in its piece.
const LANE_BLOCK: u64 = 64;

/// Each lane's piece, laid out one array per coefficient so that the lanes share vector
/// registers.
struct LanePieces {
    y_lo: [f64; LANES],
    y_hi: [f64; LANES],
    wear_a: [[f64; LANES]; 3],
    wear_b: [[f64; LANES]; 3],
    increment: [[f64; LANES]; 3],
}

impl LanePieces {
    fn of(pieces: &[Piece; LANES]) -> LanePieces {
        let lane = |f: &dyn Fn(&Piece) -> f64| -> [f64; LANES] { std::array::from_fn(|i| f(&pieces[i])) };
        let coefficients = |q: fn(&Piece) -> Quadratic| -> [[f64; LANES]; 3] {
            [lane(&|p| q(p).c0), lane(&|p| q(p).c1), lane(&|p| q(p).c2)]
        };
        LanePieces {
            y_lo: lane(&|p| p.y_lo),
            y_hi: lane(&|p| p.y_hi),
            wear_a: coefficients(|p| p.wear_a),
            wear_b: coefficients(|p| p.wear_b),
            increment: coefficients(|p| p.increment),
        }
    }

    /// [`LANE_BLOCK`] cycles of every lane, unconditionally. Returns, per lane, whether it started
    /// every one of them inside its piece.
    #[inline(always)]
    fn block(
        &self,
        y: &mut [f64; LANES],
        height_a: &mut [f64; LANES],
        height_b: &mut [f64; LANES],
    ) -> [bool; LANES] {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has both features, checked just above.
            return unsafe { self.block_avx2(y, height_a, height_b) };
        }
        self.block_portable(y, height_a, height_b)
    }

    #[inline(always)]
    fn block_portable(
        &self,
        y: &mut [f64; LANES],
        height_a: &mut [f64; LANES],
        height_b: &mut [f64; LANES],
    ) -> [bool; LANES] {
        let eval = |c: &[[f64; LANES]; 3], i: usize, x: f64| c[2][i].mul_add(x, c[1][i]).mul_add(x, c[0][i]);
        let mut inside = [true; LANES];
        for _ in 0..LANE_BLOCK {
            for i in 0..LANES {
                let x = y[i];
                inside[i] &= (x >= self.y_lo[i]) & (x < self.y_hi[i]);
                height_a[i] += eval(&self.wear_a, i, x);
                height_b[i] += eval(&self.wear_b, i, x);
                y[i] = x + eval(&self.increment, i, x);
            }
        }
        inside
    }

    /// The same operations in the same order as [`block_portable`](Self::block_portable), four
    /// lanes to a vector: an add and a fused multiply-add round alike in either form.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn block_avx2(
        &self,
        y: &mut [f64; LANES],
        height_a: &mut [f64; LANES],
        height_b: &mut [f64; LANES],
    ) -> [bool; LANES] {
        use std::arch::x86_64::*;
        // SAFETY: every pointer is to a [f64; 4], which an unaligned 256-bit load or store covers.
        let load = |a: &[f64; LANES]| unsafe { _mm256_loadu_pd(a.as_ptr()) };
        let store = |a: &mut [f64; LANES], v| unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
        let quadratic = |c: &[[f64; LANES]; 3]| [load(&c[0]), load(&c[1]), load(&c[2])];
        let eval = |c: &[__m256d; 3], x| _mm256_fmadd_pd(_mm256_fmadd_pd(c[2], x, c[1]), x, c[0]);
        let (lo, hi) = (load(&self.y_lo), load(&self.y_hi));
        let (wear_a, wear_b, increment) =
            (quadratic(&self.wear_a), quadratic(&self.wear_b), quadratic(&self.increment));
        let (mut yv, mut a, mut b) = (load(y), load(height_a), load(height_b));
        let mut inside = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
        for _ in 0..LANE_BLOCK {
            let x = yv;
            let in_piece =
                _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(x, lo), _mm256_cmp_pd::<_CMP_LT_OQ>(x, hi));
            inside = _mm256_and_pd(inside, in_piece);
            a = _mm256_add_pd(a, eval(&wear_a, x));
            b = _mm256_add_pd(b, eval(&wear_b, x));
            yv = _mm256_add_pd(x, eval(&increment, x));
        }
        store(y, yv);
        store(height_a, a);
        store(height_b, b);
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
            s.b.friction = [0.40, 0.95, 0.52, 0.48][k];
            s.a.friction = s.b.friction - 0.05;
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
                map.advance_portable(&mut baseline, 997);
            }
            assert_eq!(fast, baseline);
        }
        let maps = steady_and_zero_wear_maps();
        let pieces: [Piece; LANES] = std::array::from_fn(|i| maps[i].pieces[maps[i].start().piece]);
        let lanes = LanePieces::of(&pieces);
        let start = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let (mut fast, mut baseline) = (start, start);
        for _ in 0..50 {
            let inside_fast = lanes.block(&mut fast.0, &mut fast.1, &mut fast.2);
            let inside_baseline = lanes.block_portable(&mut baseline.0, &mut baseline.1, &mut baseline.2);
            assert_eq!((inside_fast, fast), (inside_baseline, baseline));
        }
    }
}
