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
use rig::{Rig, RigFailure, RigFrame, StrokeMeasurement};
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
        let mut cycle = 0;
        let fail =
            |cycle: u64, e: RigFailure| ModelFailure::simulation(ModelId::Rapier, cycle, e.to_string());

        let self_checks = self_check::run(&settings).map_err(|e| fail(0, e))?;
        let mut rig = Rig::new(&params, &settings);
        let hook = Archard::new(&params);
        let mut jumper = CycleJumper::new(settings.jump_error_budget, scenario.cycles);
        let mut trajectory = Trajectory::new(RAPIER_RATE_RESOLUTION);
        let mut worn_mm = [0.0; 2];
        rig.set_worn_heights(worn_mm).map_err(|e| fail(0, e))?;
        loop {
            if crate::observe::interrupted() {
                return Err(ModelFailure::interrupted(ModelId::Rapier, cycle));
            }
            let watched = observer.watch_stroke(ModelId::Rapier, cycle, scenario.cycles);
            let stroke = if watched {
                let mut watch = |frame: &RigFrame| observer.rig_frame(ModelId::Rapier, cycle, frame);
                rig.stroke(Some(&mut watch))
            } else {
                rig.stroke(None)
            }
            .map_err(|e| fail(cycle, e))?;
            observer.rig_frame(ModelId::Rapier, cycle, &rig.frame());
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
            strokes_simulated: trajectory.samples().len() as u64,
            physics_steps: rig.steps(),
            estimated_jump_error: jumper.estimated_error(),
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
