//! The closed forms as a model: Eqs. 23–24 where one block is constrained, otherwise the terminal
//! state of Sect. 2.3 (criterion and steady split), which holds as n goes to infinity.

use crate::analytic::dimensionless::DimensionlessMap;
use crate::analytic::{array, constrained, critical, terminal};
use crate::execute::{Model, Start};
use crate::outcome::{Approach, BlockOutcome, ModelFailure, ModelId, Outcome};
use crate::scenario::Scenario;

pub struct ClosedForm;

impl Model for ClosedForm {
    fn id(&self) -> ModelId {
        ModelId::ClosedForm
    }

    fn start(&self, scenario: &Scenario) -> Result<Start, ModelFailure> {
        if scenario.is_paper_pair() {
            return Ok(Start::Closed(Box::new(outcome(scenario))));
        }
        array::run::closed_form(scenario)
            .map(|outcome| Start::Closed(Box::new(outcome)))
            .map_err(|reason| ModelFailure { model: ModelId::ClosedForm, cycle: 0, reason })
    }

    fn not_applicable(&self, scenario: &Scenario) -> Option<String> {
        (!scenario.is_paper_pair()).then(|| array::run::no_closed_form(scenario)).flatten()
    }
}

fn outcome(scenario: &Scenario) -> Outcome {
    let p = scenario.params();
    let terminal = terminal::terminal_state(&p);
    let mut outcome = match constrained::solve(&p) {
        Some(solution) => {
            let n = scenario.cycles.count() as f64;
            Outcome {
                final_height_difference: Some(solution.height_difference(n)),
                final_load_fraction_a: Some(solution.load_fraction_a(n)),
                time_constant_cycles: solution.time_constant_cycles(),
                cycles: Some(scenario.cycles.count()),
                ..Outcome::new(terminal.regime)
            }
        }
        None => Outcome {
            final_height_difference: Some(terminal.height_difference),
            final_load_fraction_a: Some(terminal.load_fraction_a),
            ..Outcome::new(terminal.regime)
        },
    };
    let map = DimensionlessMap::new(&p);
    if let Some(law) = critical::algebraic_law(&map, &terminal).filter(|_| outcome.cycles.is_none()) {
        outcome.approach = Some(Approach::Algebraic);
        outcome.algebraic_rate_per_cycle = Some(law.rate_per_cycle);
        outcome.time_constant_cycles = Some(law.time_constant_cycles());
    }
    outcome.set_fixed_point_growth_rate(Some(map.growth_rate_per_cycle(terminal.height_difference)));
    pair_blocks(&p, &map, &mut outcome);
    outcome
}

/// The pair's closed-form outcome per block, as for N blocks: each block's load fraction and wear
/// per cycle at the end (Eqs. 1-5 at the final split), whether it sticks, and the carrying and
/// wearing counts. No heights: only their difference is fixed.
fn pair_blocks(p: &crate::scenario::Params, map: &DimensionlessMap, outcome: &mut Outcome) {
    let Some(f) = outcome.final_load_fraction_a else { return };
    let y = outcome.final_height_difference.unwrap_or(0.0);
    let (increment, wear_a) = map.cycle_at(y);
    let wear = [wear_a.eval(y), wear_a.eval(y) - increment.eval(y)];
    let loads = [f, 1.0 - f];
    let sides = crate::scenario::Side::BOTH;
    outcome.blocks = (0..2)
        .map(|i| BlockOutcome {
            name: crate::scenario::default_block_name(i),
            final_load_fraction: Some(loads[i]),
            final_height: None,
            final_wear_per_cycle: Some(wear[i]),
            sticking: Some(
                loads[i] > 0.0
                    && (p.block(sides[i]).constrained || p.traction_ratio(sides[i]) * loads[i] >= 1.0),
            ),
            lift_off_cycle: None,
        })
        .collect();
    outcome.carrying_blocks = Some(loads.iter().filter(|&&f| f > 0.0).count());
    outcome.wearing_blocks = Some(wear.iter().filter(|&&w| w > 0.0).count());
}
