//! Running a sweep's members: in parallel on `jobs` threads, each member through the same
//! executor and comparison as `janus validate`. Only each member's outcome and checks are kept
//! (trajectories are dropped as a member finishes), so memory grows with the member count by one
//! small record each.

use super::definition::{Member, Sweep};
use crate::compare::{self, ScenarioResult};
use crate::execute::{self, Model, StopFlag};
use crate::observe::Unobserved;
use crate::scenario::LoadedScenario;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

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
pub fn run(
    sweep: &Sweep,
    members: &[&Member],
    models: &[Box<dyn Model>],
    jobs: usize,
    stop: &StopFlag,
    on_member_done: impl Fn(&MemberResult) + Sync,
) -> Vec<MemberResult> {
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<Option<MemberResult>>> = Mutex::new(vec![None; members.len()]);
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1).min(members.len().max(1)) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= members.len() || stop.requested() {
                    break;
                }
                let member = members[i];
                let loaded = LoadedScenario {
                    origin: format!("{} member {}", sweep.origin, member.index),
                    scenario: member.scenario.clone(),
                };
                let result = compare::judge(
                    &loaded,
                    execute::run_models(&loaded.scenario, models, &mut Unobserved, stop),
                );
                let mut finished = MemberResult { member: member.clone(), result };
                on_member_done(&finished);
                // Only the outcomes are kept: memory stays flat in the member count.
                for run in &mut finished.result.runs {
                    run.trajectory = None;
                }
                done.lock().expect("no worker panics while holding the lock")[i] = Some(finished);
            });
        }
    });
    done.into_inner().expect("the workers have ended").into_iter().flatten().collect()
}
