//! Running a sweep's members: in parallel on `jobs` threads, each member through the same
//! executor and comparison as `janus validate`. Only each member's outcome and checks are kept
//! (trajectories are dropped as a member finishes), so memory grows with the member count by one
//! small record each.

use super::definition::{Member, Sweep};
use crate::analytic::dimensionless::{DimensionlessMap, MapState};
use crate::analytic::lanes::{self, LANES};
use crate::analytic::map_model::PrecomputedMap;
use crate::compare::{self, ScenarioResult};
use crate::execute::{self, pool, Model, StopFlag};
use crate::observe::Unobserved;
use crate::outcome::ModelId;
use crate::scenario::LoadedScenario;
use rayon::prelude::*;

/// Which members a run takes: all, or those with index = K-1 (mod N) for `--shard K/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based.
    pub number: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { number: 1, count: 1 };

    pub fn takes(&self, index: usize) -> bool {
        index % self.count == self.number - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.number, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard takes K/N with 1 <= K <= N (for example 2/8), got {s:?}");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (number, count) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if number == 0 || count == 0 || number > count {
            return Err(bad());
        }
        Ok(Shard { number, count })
    }
}

/// One member's result.
#[derive(Debug, Clone)]
pub struct MemberResult {
    pub member: Member,
    pub result: ScenarioResult,
}

/// Runs `members` (of `sweep`) and returns their results in member order; members the stop
/// flag kept from starting are left out (the caller reports the run as interrupted).
/// `on_member_done` sees each member as it finishes, trajectories included (the progress bar, the
/// recorder, the journal); only the outcomes are kept after it.
///
/// Map members run in lanes: up to [`LANES`] members of the same length, run exactly, share one
/// interleaved loop (`analytic::lanes`), bit for bit the runs alone; the groups, and the members'
/// other models, run on `jobs` threads.
pub fn run(
    sweep: &Sweep,
    members: &[&Member],
    models: &[Box<dyn Model>],
    jobs: usize,
    stop: &StopFlag,
    on_member_done: impl Fn(&MemberResult) + Sync,
) -> Vec<MemberResult> {
    let lanes_apply = models.iter().any(|m| m.id() == ModelId::Map);
    let units = units(members, lanes_apply);
    let run_unit = |unit: &Vec<&Member>| -> Vec<MemberResult> {
        if stop.requested() {
            return Vec::new();
        }
        let precomputed = if lanes_apply && in_lanes(unit[0]) {
            let maps: Vec<DimensionlessMap> =
                unit.iter().map(|m| DimensionlessMap::new(&m.scenario.params())).collect();
            let cycles = unit[0].scenario.cycles.count();
            let Some(states) = lanes::run_group(&maps, cycles, &|| stop.requested()) else {
                return Vec::new();
            };
            states.into_iter().map(Some).collect()
        } else {
            vec![None; unit.len()]
        };
        let run_member = |(member, states): &(&Member, Option<Vec<MapState>>)| -> Option<MemberResult> {
            if stop.requested() {
                return None;
            }
            let loaded = LoadedScenario {
                origin: format!("{} member {}", sweep.origin, member.index),
                scenario: member.scenario.clone(),
            };
            let lane_map = states.clone().map(|states| PrecomputedMap { states });
            let member_models: Vec<&dyn Model> = models
                .iter()
                .map(|m| match (&lane_map, m.id()) {
                    (Some(lane_map), ModelId::Map) => lane_map as &dyn Model,
                    _ => m.as_ref(),
                })
                .collect();
            let result = compare::judge(
                &loaded,
                execute::run_models(&loaded.scenario, &member_models, &mut Unobserved, stop),
            );
            let mut finished = MemberResult { member: (*member).clone(), result };
            on_member_done(&finished);
            // Only the outcomes are kept: memory stays flat in the member count.
            for run in &mut finished.result.runs {
                run.trajectory = None;
            }
            Some(finished)
        };
        let with_states: Vec<(&Member, Option<Vec<MapState>>)> =
            unit.iter().copied().zip(precomputed).collect();
        // The unit's members on the same threads (a rig's members are the slow part).
        with_states.par_iter().map(run_member).collect::<Vec<_>>().into_iter().flatten().collect()
    };
    pool::map_in_order(jobs, &units, run_unit).into_iter().flatten().collect()
}

/// Whether a member's map can run in lanes: the paper's pair (the lanes run its two-block map),
/// exactly (`exact: true`) for a fixed number of cycles. Other members run their own map alone.
fn in_lanes(member: &Member) -> bool {
    member.scenario.is_paper_pair() && member.scenario.exact && !member.scenario.cycles.settles()
}

/// The members as units of work, in member order: groups of up to [`LANES`] consecutive lane
/// members of the same length, every other member alone.
fn units<'a>(members: &[&'a Member], lanes_apply: bool) -> Vec<Vec<&'a Member>> {
    let mut units: Vec<Vec<&Member>> = Vec::new();
    for &member in members {
        let joins = lanes_apply
            && in_lanes(member)
            && units.last().is_some_and(|last| {
                last.len() < LANES && in_lanes(last[0]) && last[0].scenario.cycles == member.scenario.cycles
            });
        match units.last_mut() {
            Some(last) if joins => last.push(member),
            _ => units.push(vec![member]),
        }
    }
    units
}
