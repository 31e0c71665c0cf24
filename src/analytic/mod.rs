//! The paper's reduced model and its closed forms.
//!
//! - [`dimensional`]: the per-cycle model in physical units, Eqs. 1–5 (the reference arithmetic).
//! - [`dimensionless`]: the same map in the dimensionless form of Eq. 12, generalised to per-block
//!   parameters, arranged for speed (a piecewise quadratic in the height difference).
//! - [`terminal`]: which terminal state a run reaches and where (Sect. 2.3, Eqs. 13–19 rederived).
//! - [`constrained`]: the one-block-wears case, Eqs. 20–24.
//! - [`critical`]: the algebraic approach on the criterion, where the linear rate vanishes.
//! - [`macro_steps`]: the map in error-controlled steps of many cycles (`exact: false`).
//! - [`map_model`] and [`closed_form`]: the two as models the comparator runs.
//! - [`array`]: N blocks and their couplings (rigid or tilting platen, a lateral chain): the load
//!   and slip solves, the N-block map, the rigid platen's closed forms.

pub mod array;
pub mod closed_form;
pub mod constrained;
pub mod critical;
pub mod dimensional;
pub mod dimensionless;
pub mod lanes;
pub mod macro_steps;
pub mod map_model;
pub mod terminal;

use crate::outcome::Outcome;

/// The growth rate per cycle of a small disturbance of the state a run ended on (its
/// `growth_rate_per_cycle`): the pair's map (`map`, Eq. 12) at the final dH, else the largest of
/// `array`'s N - 1 rates at a rigid platen's steady split (`array::run::growth_rate_at_end`).
pub fn fixed_point_growth_rate(
    map: Option<&dimensionless::DimensionlessMap>,
    array: &array::BlockArray,
    outcome: &Outcome,
) -> Option<f64> {
    match map {
        Some(map) => Some(map.growth_rate_per_cycle(outcome.final_height_difference.unwrap_or(0.0))),
        None => array::run::growth_rate_at_end(array, outcome),
    }
}
