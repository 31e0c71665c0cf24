//! `janus merge`: shard reports of one sweep run combined into exactly the report of the
//! unsharded run. Member lines are moved verbatim (never re-serialised), so the bytes match.

use super::report::{Header, MemberRecord};
use super::run::Shard;
use crate::compare::Verdict;
use serde::Deserialize;
use std::collections::BTreeMap;

/// One shard report as read.
#[derive(Debug, Clone)]
pub struct ShardReport {
    pub origin: String,
    pub header: Header,
    /// (index, the member's JSON line).
    pub members: Vec<(usize, String)>,
}

#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error("{origin}: cannot read: {source} (check the path)")]
    Read { origin: String, source: std::io::Error },
    #[error(
        "{origin}: not a janus sweep report ({message}); merge takes the --report files of `janus sweep`"
    )]
    NotAReport { origin: String, message: String },
    #[error("{first} and {other} are reports of different sweep runs ({what} differ: {a} vs {b}); merge only the shards of one run")]
    Different { first: String, other: String, what: &'static str, a: String, b: String },
    #[error("member {index} appears in both {first} and {second}; each member must come from one shard")]
    Duplicate { index: usize, first: String, second: String },
    #[error("{} of {total} members are missing or were interrupted: {}; resume their shards (`janus sweep SWEEP.ron --shard K/N --resume SHARD.json`, or run examples/slurm/submit.sh again) and merge again", .missing.len(), name_members(.missing))]
    Missing { missing: Vec<usize>, total: usize },
}

/// The members named in a message: all of a few, the first and a count of many.
fn name_members(indices: &[usize]) -> String {
    const SHOWN: usize = 20;
    let shown: Vec<String> = indices.iter().take(SHOWN).map(usize::to_string).collect();
    match indices.len().saturating_sub(SHOWN) {
        0 => format!("members {}", shown.join(", ")),
        more => format!("members {} and {more} more", shown.join(", ")),
    }
}

/// The shard a report was written for (`"shard": "K/N"`; the whole sweep if absent or unreadable).
pub fn shard_of(text: &str) -> Shard {
    #[derive(Deserialize)]
    struct Only {
        shard: Option<String>,
    }
    serde_json::from_str::<Only>(text).ok().and_then(|o| o.shard?.parse().ok()).unwrap_or(Shard::WHOLE)
}

#[derive(Deserialize)]
struct Whole {
    #[serde(flatten)]
    header: Header,
    members: Vec<serde::de::IgnoredAny>,
}

/// Reads a report written by `report::write_json`.
pub fn read(origin: &str, text: &str) -> Result<ShardReport, MergeError> {
    let not = |message: String| MergeError::NotAReport { origin: origin.into(), message };
    let whole: Whole = serde_json::from_str(text).map_err(|e| not(e.to_string()))?;
    let start = text.find("\n  \"members\": [\n").ok_or_else(|| not("no members list".into()))?;
    let body = &text[start..].splitn(3, '\n').nth(2).unwrap_or("");
    let mut members = Vec::new();
    for line in body.lines().take_while(|l| l.starts_with("    ")) {
        let line = line.trim_start().trim_end_matches(',');
        let index = MemberRecord::parse(line).map_err(|e| not(format!("member line: {e}")))?.index;
        members.push((index, line.to_string()));
    }
    if members.len() != whole.members.len() {
        return Err(not("its members are not one per line".into()));
    }
    Ok(ShardReport { origin: origin.into(), header: whole.header, members })
}

/// The header and every member line in member order, refusing mixed runs, duplicates and gaps.
pub fn merge(reports: &[ShardReport]) -> Result<(Header, Vec<String>), MergeError> {
    let first = reports.first().expect("merge takes at least one report");
    let mut by_index: BTreeMap<usize, (&str, &String)> = BTreeMap::new();
    for report in reports {
        let (a, b) = (&first.header, &report.header);
        let differ = |what, x: String, y: String| MergeError::Different {
            first: first.origin.clone(),
            other: report.origin.clone(),
            what,
            a: x,
            b: y,
        };
        if a.sweep != b.sweep {
            return Err(differ("sweep names", a.sweep.clone(), b.sweep.clone()));
        }
        if a.fingerprint != b.fingerprint || a.models != b.models {
            return Err(differ("definitions or models", a.fingerprint.clone(), b.fingerprint.clone()));
        }
        if a.member_count != b.member_count {
            return Err(differ("member counts", a.member_count.to_string(), b.member_count.to_string()));
        }
        for (index, line) in &report.members {
            if *index >= a.member_count {
                return Err(MergeError::NotAReport {
                    origin: report.origin.clone(),
                    message: format!("member {index} is beyond its member count {}", a.member_count),
                });
            }
            if let Some((earlier, _)) = by_index.insert(*index, (&report.origin, line)) {
                return Err(MergeError::Duplicate {
                    index: *index,
                    first: earlier.into(),
                    second: report.origin.clone(),
                });
            }
        }
    }
    let total = first.header.member_count;
    let finished = |line: &str| MemberRecord::parse(line).is_ok_and(|r| r.verdict != Verdict::Interrupted);
    let missing: Vec<usize> =
        (0..total).filter(|i| by_index.get(i).is_none_or(|(_, line)| !finished(line))).collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing { missing, total });
    }
    Ok((first.header.clone(), by_index.into_values().map(|(_, line)| line.clone()).collect()))
}
