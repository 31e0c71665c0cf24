//! The Janus rig in rapier3d as a model: the rig (`rig`), the wear hook (`wear`), cycle jumping
//! (`jump`), the engine self-checks (`self_check`) and the run settings (`settings`).

mod jump;
pub mod rig;
pub mod self_check;
pub mod settings;
pub mod wear;

use crate::models::{Model, ModelFailure, ModelId, ModelRun, RunStatistics};
use crate::observe::Observe;
use crate::scenario::{Params, Scenario, Side};
use crate::trajectory::{self, Sample, Trajectory};
use jump::CycleJumper;
use rig::{Rig, RigFailure, StrokeMeasurement};
use settings::RapierSettings;
use wear::{Archard, WearHook};

/// The rig measures slips to ~0.2 % and loads to ~0.1 % (the self-checks' targets), so a wear
/// imbalance below 0.2 % of the run's largest wear per cycle cannot be told from zero (a
/// sticking block's creep, for one, sits far below it).
const RAPIER_RATE_RESOLUTION: f64 = 2e-3;

pub struct RapierRig;

impl Model for RapierRig {
    fn id(&self) -> ModelId {
        ModelId::Rapier
    }

    fn run(&self, scenario: &Scenario, observer: &mut dyn Observe) -> Result<ModelRun, ModelFailure> {
        let params = scenario.params();
        let settings = RapierSettings::from_overrides(&scenario.rapier);
        observer.init(ModelId::Rapier, scenario);
        let started = std::time::Instant::now();
        let mut cycle = 0;
        let fail =
            |cycle: u64, e: RigFailure| ModelFailure { model: ModelId::Rapier, cycle, reason: e.to_string() };

        let self_checks = self_check::run(&settings).map_err(|e| fail(0, e))?;
        let mut rig = Rig::new(&params, &settings);
        let hook = Archard::new(&params);
        let mut jumper = CycleJumper::new(settings.jump_error_budget, scenario.cycles);
        let mut trajectory = Trajectory::new(RAPIER_RATE_RESOLUTION);
        let mut worn_mm = [0.0; 2];
        let mut strokes = 0;
        rig.set_worn_heights(worn_mm).map_err(|e| fail(0, e))?;
        loop {
            let stroke = rig.stroke().map_err(|e| fail(cycle, e))?;
            strokes += 1;
            let wear_mm = Side::BOTH.map(|side| hook.wear_per_cycle_mm(side, &stroke));
            let sample = sample_of(&params, cycle, worn_mm, &stroke, wear_mm);
            observer.sample(ModelId::Rapier, &sample);
            trajectory.insert(sample);
            if cycle >= scenario.cycles {
                break;
            }
            let (batch, worn) =
                jumper.advance(worn_mm, wear_mm, params.height_scale_mm(), scenario.cycles - cycle);
            worn_mm = worn;
            cycle += batch;
            rig.set_worn_heights(worn_mm).map_err(|e| fail(cycle, e))?;
        }

        let mut outcome = trajectory::outcome(&trajectory);
        outcome.statistics = Some(RunStatistics {
            strokes_simulated: strokes,
            physics_steps: rig.steps(),
            estimated_jump_error: jumper.estimated_error(),
            wall_time_s: started.elapsed().as_secs_f64(),
        });
        let run = ModelRun { model: ModelId::Rapier, outcome, trajectory: Some(trajectory), self_checks };
        observer.finish(&run);
        Ok(run)
    }
}

fn sample_of(p: &Params, cycle: u64, worn_mm: [f64; 2], s: &StrokeMeasurement, wear_mm: [f64; 2]) -> Sample {
    let scale = p.height_scale_mm();
    Sample {
        cycle,
        height_a: worn_mm[0] / scale,
        height_b: worn_mm[1] / scale,
        height_difference: (worn_mm[0] - worn_mm[1]) / scale,
        load_fraction_a: s.load_n[0] / p.total_load_n,
        slip_fraction: s.slip_mm.map(|x| x / p.stroke_mm),
        wear_per_cycle: wear_mm.map(|w| w / scale),
    }
}
