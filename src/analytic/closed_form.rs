//! The closed forms as a model: Eqs. 23–24 where one block is constrained, otherwise the terminal
//! state of Sect. 2.3 (criterion and steady split), which holds as n goes to infinity.

use crate::analytic::{constrained, terminal};
use crate::models::{Model, ModelFailure, ModelId, ModelRun, Outcome};
use crate::observe::Observe;
use crate::scenario::Scenario;

pub struct ClosedForm;

impl Model for ClosedForm {
    fn id(&self) -> ModelId {
        ModelId::ClosedForm
    }

    fn run(&self, scenario: &Scenario, observer: &mut dyn Observe) -> Result<ModelRun, ModelFailure> {
        observer.init(ModelId::ClosedForm, scenario);
        let run = ModelRun {
            model: ModelId::ClosedForm,
            outcome: outcome(scenario),
            trajectory: None,
            self_checks: Vec::new(),
        };
        observer.finish(&run);
        Ok(run)
    }
}

fn outcome(scenario: &Scenario) -> Outcome {
    let p = scenario.params();
    let terminal = terminal::terminal_state(&p);
    match constrained::solve(&p) {
        Some(solution) => {
            let n = scenario.cycles as f64;
            Outcome {
                regime: terminal.regime,
                final_height_difference: Some(solution.height_difference(n)),
                final_load_fraction_a: Some(solution.load_fraction_a(n)),
                time_constant_cycles: solution.time_constant_cycles(),
                cycles: Some(scenario.cycles),
                more_cycles_needed: None,
                statistics: None,
            }
        }
        None => Outcome {
            regime: terminal.regime,
            final_height_difference: Some(terminal.height_difference),
            final_load_fraction_a: Some(terminal.load_fraction_a),
            time_constant_cycles: None,
            cycles: None,
            more_cycles_needed: None,
            statistics: None,
        },
    }
}
