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

/// c0 + c1 x + c2 x^2.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Quadratic {
    pub c0: f64,
    pub c1: f64,
    pub c2: f64,
}

impl Quadratic {
    /// Evaluated as (c0 + c1 x) + c2 (x x): the two halves run in parallel, which keeps the
    /// cycle-to-cycle dependency chain short.
    #[inline(always)]
    pub fn eval(&self, x: f64) -> f64 {
        (self.c0 + self.c1 * x) + self.c2 * (x * x)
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

    /// Runs `N` independent maps together for up to `cycles` cycles each, interleaved in one loop
    /// so that their dependency chains overlap (one chain alone waits on its floating-point
    /// latency). Each lane does exactly what [`advance`](Self::advance) does, in the same order of
    /// operations, so its state is bit-identical; a lane whose clamp changes stops there (it is
    /// moved to its new piece) while the others go on. Lanes with `active[i] == false` stay put.
    /// Returns the cycles each lane ran.
    pub fn advance_lanes<const N: usize>(
        maps: [&DimensionlessMap; N],
        states: &mut [MapState; N],
        active: [bool; N],
        cycles: u64,
    ) -> [u64; N] {
        Self::advance_lanes_portable(maps, states, active, cycles)
    }

    #[inline(always)]
    fn advance_lanes_portable<const N: usize>(
        maps: [&DimensionlessMap; N],
        states: &mut [MapState; N],
        active: [bool; N],
        cycles: u64,
    ) -> [u64; N] {
        let pieces: [Piece; N] = std::array::from_fn(|i| maps[i].pieces[states[i].piece]);
        let mut y: [f64; N] = std::array::from_fn(|i| states[i].height_difference);
        let mut height_a: [f64; N] = std::array::from_fn(|i| states[i].heights[0]);
        let mut height_b: [f64; N] = std::array::from_fn(|i| states[i].heights[1]);
        let mut done = [0u64; N];
        // Fast path: blocks of cycles stepped unconditionally, each lane's piece bounds checked
        // beside its chain. A block is kept only if every active lane stayed in its piece
        // throughout (then it is exactly what the careful loop below would have done);
        // otherwise it is undone and the careful loop takes over. The coefficients are laid out
        // lane by lane (one array per coefficient) so the lanes can share vector registers.
        const BLOCK: u64 = 64;
        let lane = |f: fn(&Piece) -> f64| -> [f64; N] { std::array::from_fn(|i| f(&pieces[i])) };
        let (lo, hi) = (lane(|p| p.y_lo), lane(|p| p.y_hi));
        let (a0, a1, a2) = (lane(|p| p.wear_a.c0), lane(|p| p.wear_a.c1), lane(|p| p.wear_a.c2));
        let (b0, b1, b2) = (lane(|p| p.wear_b.c0), lane(|p| p.wear_b.c1), lane(|p| p.wear_b.c2));
        let (i0, i1, i2) = (lane(|p| p.increment.c0), lane(|p| p.increment.c1), lane(|p| p.increment.c2));
        let mut remaining = cycles;
        while remaining >= BLOCK {
            let saved = (y, height_a, height_b);
            let mut inside = [true; N];
            for _ in 0..BLOCK {
                for i in 0..N {
                    let (x, xx) = (y[i], y[i] * y[i]);
                    inside[i] &= (x >= lo[i]) & (x < hi[i]);
                    // Quadratic::eval's order of operations: (c0 + c1 x) + c2 (x x).
                    height_a[i] += (a0[i] + a1[i] * x) + a2[i] * xx;
                    height_b[i] += (b0[i] + b1[i] * x) + b2[i] * xx;
                    y[i] = x + ((i0[i] + i1[i] * x) + i2[i] * xx);
                }
            }
            if (0..N).all(|i| inside[i] || !active[i]) {
                for i in 0..N {
                    if active[i] {
                        done[i] += BLOCK;
                    } else {
                        (y[i], height_a[i], height_b[i]) = (saved.0[i], saved.1[i], saved.2[i]);
                    }
                }
                remaining -= BLOCK;
            } else {
                (y, height_a, height_b) = saved;
                break;
            }
        }
        // Careful loop: a lane stops at the first cycle it starts outside its piece.
        let mut running = active;
        for _ in 0..remaining {
            let mut any = false;
            for i in 0..N {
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
        for i in 0..N {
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
