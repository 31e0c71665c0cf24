//! The closed forms as a model: Eqs. 23–24 where one block is constrained, otherwise the terminal
//! state of Sect. 2.3 (criterion and steady split), which holds as n goes to infinity.

use crate::analytic::dimensionless::DimensionlessMap;
use crate::analytic::{array, constrained, terminal};
use crate::execute::{Model, Start};
use crate::outcome::{ModelFailure, ModelId, Outcome};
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
    let growth = DimensionlessMap::new(&p).growth_rate_per_cycle(terminal.height_difference);
    outcome.set_fixed_point_growth_rate(Some(growth));
    outcome
}
