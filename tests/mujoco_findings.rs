//! What MuJoCo 3.17's soft, convex contacts do to the rig (docs/engine-findings.md, "MuJoCo
//! 3.17.0"), each measured on the shipped rig and held by a test: when one fails, MuJoCo (or the
//! rig's settings) changed and the finding and its settings must be measured again.
#![cfg(feature = "mujoco")]

use janus::analytic::array::BlockArray;
use janus::mujoco_model::engine::MujocoRig;
use janus::mujoco_model::settings::{Cone, MujocoExtras};
use janus::outcome::{CheckValue, ModelId};
use janus::rapier_model::engine_f64::RapierRig;
use janus::rig::contract::{EngineRig, RigFailure};
use janus::rig::self_check::{self, CREEP_TOLERANCE};
use janus::rig::settings::RigSettings;
use janus::scenario::Scenario;

mod common;
use common::rig::{contact_losses, contact_losses_on, table1_rig};

/// MuJoCo's own defaults (solref 0.02 s, damping ratio 1; solimp 0.9 / 0.95 over 0.001; the
/// pyramidal cone; no noslip) are made for robots of a few kg: under Table 1's 500 N on a 0.1 kg
/// block the contact gives way and the block sinks through the slider while the rig settles.
#[test]
fn mujocos_default_contacts_let_a_loaded_block_sink_through_the_slider() {
    let defaults = MujocoExtras {
        substeps: 1,
        cone: Cone::Pyramidal,
        impratio: 1.0,
        noslip_iterations: 0,
        contact_time_constant_s: 0.02,
        contact_damping_ratio: 1.0,
        contact_impedance_at_touch: 0.9,
        contact_impedance_deep: 0.95,
        contact_impedance_width_mm: 0.001,
    };
    let mut rig = table1_rig::<MujocoRig>(&defaults);
    let settled = rig.set_worn_heights(&[0.0, 0.0]);
    assert!(matches!(settled, Err(RigFailure::FellThrough(..))), "{settled:?}");
}

/// MuJoCo's friction is soft too: a block the mechanics holds (mu FT = 900 N > kL L = 500 N)
/// creeps along the slider under the lateral spring, 4.9 mm of the 50 mm stroke (measured) where
/// the self-check allows 5e-3 mm. The noslip solver (10 iterations, the rig's default) solves
/// the friction again without that softness: 2e-9 mm.
#[test]
fn without_the_noslip_solver_a_block_that_should_stick_creeps() {
    let creep = |extras: MujocoExtras| {
        let checks = self_check::run::<MujocoRig>(ModelId::Mujoco, &RigSettings::default(), &extras).unwrap();
        let check = checks.iter().find(|c| c.name.ends_with("sticking_block_creep_mm")).unwrap();
        let CheckValue::Number(mm) = check.actual else { panic!("{check:?}") };
        mm
    };
    let without = creep(MujocoExtras { noslip_iterations: 0, ..MujocoExtras::default() });
    assert!(without > 1.0, "creep without noslip {without} mm: MuJoCo's friction holds now");
    let with = creep(MujocoExtras::default());
    assert!(with.abs() < CREEP_TOLERANCE * Scenario::table1().rig.stroke_mm, "creep with noslip {with} mm");
}

/// A lightly loaded block that slips chatters: MuJoCo's convex contact model pushes a sliding
/// contact apart along its normal, and once the block's load is too small for its penetration to
/// absorb the push, the block leaves the slider for some steps and lands again harder. On Table 1's
/// pair worn apart by 0 to 7 mm (block a at 500 to 150 N) it never lost its contact in a whole rig
/// step, and carried at most 1.1 % more than the spring's load; at 9 mm (50 N) it lost it on 47 of
/// the stroke's 1000 rig steps (measured), with a stroke-mean load 6.2 % above the spring's
/// (53.12 N against 50.03 N in rapier, the spring solution to 1e-4). Archard wear follows the
/// load: the slipping block wears faster than the map's as the pair nears the zero-wear state
/// (docs/engine-findings.md, MuJoCo 3).
#[test]
fn a_lightly_loaded_slipping_block_chatters_in_mujoco() {
    let mujoco = MujocoExtras::default();
    let (lost_at_7mm, _) = contact_losses::<MujocoRig>(&mujoco, 7.0);
    assert_eq!(lost_at_7mm, 0, "at 7 mm block a lost its contact on {lost_at_7mm} steps");
    let (lost_at_9mm, mujoco_load) = contact_losses::<MujocoRig>(&mujoco, 9.0);
    let (rapier_lost, rapier_load) = contact_losses::<RapierRig>(&Default::default(), 9.0);
    assert_eq!(rapier_lost, 0, "rapier's block stays on the slider");
    assert!(
        lost_at_9mm > 20,
        "at 9 mm block a lost its contact on only {lost_at_9mm} steps: the finding is gone"
    );
    let excess = mujoco_load / rapier_load - 1.0;
    assert!(excess > 0.03, "at 9 mm block a's mean load is {excess:+.3} off rapier's: the finding is gone");
}

/// Block a's load where the scenario's self-check splits the pair 1 mm apart (450 N by Eq. 5), on
/// engine rig `R`.
fn split_load_a<R: EngineRig>(model: ModelId, scenario: &Scenario, extras: &R::Extras) -> f64 {
    let checks = self_check::run_on_scenario::<R>(model, scenario, &RigSettings::default(), extras).unwrap();
    let check = checks.iter().find(|c| c.name.ends_with("scenario.load_split_n_a_at_1mm")).unwrap();
    match check.actual {
        CheckValue::Number(v) => v,
        ref other => panic!("{other:?}"),
    }
}

/// MuJoCo 5: a block held to the slider (`constrained: true`, a child body of the slider in
/// MuJoCo) takes about 0.4 N more than its share of the load, so the free block's first-stroke
/// slip is 5.0433 mm against Eq. 7's 5.000 (0.87 %, the self-check's tolerance 0.2 %); the same
/// pair with neither held splits within 0.1 N, and rapier splits the held pair within 1e-3 N.
#[test]
fn a_block_held_to_the_slider_takes_more_than_its_share() {
    let held =
        Scenario::from_ron(&std::fs::read_to_string("scenarios/constrained.ron").unwrap(), "constrained")
            .unwrap();
    let mut free = held.clone();
    free.blocks[1].constrained = false;
    let mujoco = MujocoExtras::default();
    let held_mujoco = split_load_a::<MujocoRig>(ModelId::Mujoco, &held, &mujoco);
    let free_mujoco = split_load_a::<MujocoRig>(ModelId::Mujoco, &free, &mujoco);
    let held_rapier = split_load_a::<RapierRig>(ModelId::Rapier, &held, &Default::default());
    assert!((held_rapier - 450.0).abs() < 1e-2, "rapier's held pair: a carries {held_rapier} N");
    assert!((free_mujoco - 450.0).abs() < 0.15, "MuJoCo's free pair: a carries {free_mujoco} N");
    assert!(
        450.0 - held_mujoco > 0.3,
        "MuJoCo's held pair: a carries {held_mujoco} N against 450: the finding is gone"
    );
}

/// A scenario's `mujoco:` block reaches the rig key by key; what it leaves out keeps the measured
/// defaults (docs/mujoco-settings.md).
#[test]
fn a_scenarios_mujoco_block_sets_the_rigs_settings() {
    let mut s = Scenario::table1();
    assert_eq!(MujocoRig::extras_for(&MujocoExtras::default(), &s), MujocoExtras::default());
    s.mujoco.substeps = Some(4);
    s.mujoco.cone = Some(Cone::Pyramidal);
    s.mujoco.contact_impedance_width = Some(0.1);
    let extras = MujocoRig::extras_for(&MujocoExtras::default(), &s);
    assert_eq!(
        extras,
        MujocoExtras {
            substeps: 4,
            cone: Cone::Pyramidal,
            contact_impedance_width_mm: 0.1,
            ..MujocoExtras::default()
        }
    );
}

/// The chatter against what may govern it (issue 29; docs/mujoco-settings.md, "Chatter"): the
/// slider's speed (stroke duration), MuJoCo's time step (substeps) and the load, on Table 1's pair
/// worn 4, 7 and 9 mm apart. Prints the table: per row the steps of a stroke on which the lightly
/// loaded block lost its contact, and its stroke-mean load's error against rapier's (the spring
/// solution to 1e-4) on the same stroke. A measurement, not a check:
/// `cargo test --features mujoco --test mujoco_findings -- --ignored --nocapture chatter_table`.
#[test]
#[ignore]
fn chatter_table() {
    let differences_mm = [4.0, 7.0, 9.0];
    println!("| total load (N) | stroke (s) | substeps | MuJoCo step (s) | d = 4 mm | d = 7 mm | d = 9 mm |");
    println!("|---|---|---|---|---|---|---|");
    for total_load_n in [1000.0, 2000.0] {
        for stroke_duration_s in [0.5, 1.0, 2.0, 4.0] {
            let settings = RigSettings { stroke_duration_s, ..RigSettings::default() };
            let mut scenario = Scenario::table1();
            scenario.rig.total_load_n = total_load_n;
            let array = BlockArray::of_pair(&scenario.params());
            let reference: Vec<f64> = differences_mm
                .iter()
                .map(|&d| {
                    contact_losses_on(RapierRig::new(&array, &settings, &Default::default()).unwrap(), d).1
                })
                .collect();
            for substeps in [1, 2, 4, 8] {
                let extras = MujocoExtras { substeps, ..MujocoExtras::default() };
                let cells: Vec<String> = differences_mm
                    .iter()
                    .zip(&reference)
                    .map(|(&d, spring)| {
                        let (lost, load) =
                            contact_losses_on(MujocoRig::new(&array, &settings, &extras).unwrap(), d);
                        format!(
                            "{lost} of {} steps, {:+.2} %",
                            settings.stroke_steps(),
                            100.0 * (load / spring - 1.0)
                        )
                    })
                    .collect();
                println!(
                    "| {total_load_n} | {stroke_duration_s} | {substeps} | {:.2e} | {} |",
                    settings.timestep_s / substeps as f64,
                    cells.join(" | ")
                );
            }
        }
    }
}

/// One cycle's wear of Table 1's blocks at the worn states below [mm].
const WEAR_PER_STROKE_MM: f64 = 1e-4;

/// Block a's stroke-mean load [N] on `strokes` + 1 strokes of Table 1's pair, the first worn
/// `d_mm` apart and each next one cycle's wear further, as a run without jumps takes them.
fn loads_one_cycle_apart(rig: &mut MujocoRig, d_mm: f64, strokes: usize) -> Vec<f64> {
    (0..=strokes)
        .map(|i| {
            rig.set_worn_heights(&[d_mm + i as f64 * WEAR_PER_STROKE_MM, 0.0]).unwrap();
            rig.stroke(None).unwrap().load_n[0]
        })
        .collect()
}

/// The increments of `loads` from stroke to stroke, their mean and their rms about it [N].
fn increments(loads: &[f64]) -> (Vec<f64>, f64, f64) {
    let steps: Vec<f64> = loads.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = (loads[loads.len() - 1] - loads[0]) / steps.len() as f64;
    let rms = (steps.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / steps.len() as f64).sqrt();
    (steps, mean, rms)
}

/// The shape of MuJoCo's per-stroke scatter (issue 29; engine findings, MuJoCo 4): each stroke
/// at a state one cycle's wear (1e-4 mm) further apart, as a run without jumps takes them, on
/// Table 1's pair worn 5, 7 and 9 mm apart, against MuJoCo's step. Prints per row and d the
/// mean increment of block a's stroke-mean load per stroke (the springs': -5.000e-3 N), the rms
/// of the increments about it (the per-stroke scatter), and the strokes whose increment is more
/// than 10 % off the median one (the steps between plateaus). A measurement, not a check:
/// `cargo test --features mujoco --test mujoco_findings -- --ignored --nocapture load_steps_table`.
#[test]
#[ignore]
fn load_steps_table() {
    const STROKES: usize = 200;
    println!("| substeps | d = 5 mm | d = 7 mm | d = 9 mm |");
    println!("|---|---|---|---|");
    for substeps in [1, 2, 4, 8] {
        let extras = MujocoExtras { substeps, ..MujocoExtras::default() };
        let mut rig = table1_rig::<MujocoRig>(&extras);
        let cells: Vec<String> = [5.0, 7.0, 9.0]
            .iter()
            .map(|&d| {
                let (steps, mean, rms) = increments(&loads_one_cycle_apart(&mut rig, d, STROKES));
                let mut sorted = steps.clone();
                sorted.sort_by(f64::total_cmp);
                let median = sorted[STROKES / 2];
                let off = steps.iter().filter(|x| (*x - median).abs() > 0.1 * median.abs()).count();
                format!("{mean:.2e} N, rms {rms:.1e} N, {off} steps")
            })
            .collect();
        println!("| {substeps} | {} |", cells.join(" | "));
    }
}

/// MuJoCo's per-stroke scatter (finding 4) is not noise: it is the stroke-mean load as a rough
/// function of the worn heights. A stroke at the same heights, after a stroke elsewhere, repeats
/// the load within 1e-7 of it (measured 3.4e-8; a fresh rig repeats it bit for bit), while the
/// increments of 40 strokes one cycle's wear (1e-4 mm) apart scatter by 0.21 N rms (measured),
/// 42 times the springs' 5e-3 N (the test asks for 4). So repeating strokes at one state cannot
/// measure it, and a window of consecutive strokes averages it only as far as its heights
/// spread (the plateaus of finding 4).
#[test]
fn the_scatter_is_a_function_of_the_worn_heights_not_of_the_stroke() {
    let mut rig = table1_rig::<MujocoRig>(&MujocoExtras::default());
    let loads = loads_one_cycle_apart(&mut rig, 9.0, 40);
    let repeated = loads_one_cycle_apart(&mut rig, 9.0, 0)[0];
    let repeat_difference = (repeated - loads[0]).abs() / loads[0];
    assert!(
        repeat_difference < 1e-7,
        "a stroke at the same heights moved by {repeat_difference:.1e} of its load"
    );
    let (_, _, rms) = increments(&loads);
    let springs_increment_n = 5e-3;
    assert!(
        rms > 4.0 * springs_increment_n,
        "increments scatter by {rms:.1e} N only: MuJoCo's load is smooth now"
    );
}
