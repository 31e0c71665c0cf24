//! A sweep's outputs: the JSON report, the CSV and the summary table.
//!
//! The JSON report holds one member per line, in member order, so that shard reports merge into
//! exactly the bytes of the unsharded report by moving whole lines (`merge.rs`):
//!
//! ```text
//! {
//!   "sweep": "regime_map",
//!   "fingerprint": "9f1c0a5e2b7d4c31",
//!   "member_count": 243,
//!   "models": ["map", "closed-form"],
//!   "members": [
//!     {"index":0,"parameters":{"b.friction":0.15,...},"verdict":"agree","models":{...},"checks":[...]},
//!     ...
//!   ]
//! }
//! ```
//!
//! A shard's report adds `"shard": "K/N"` and lists only its members.

use super::run::{MemberResult, Shard};
use crate::compare::{Unsettled, Verdict};
use crate::outcome::{Check, ModelFailure, ModelId, Outcome};
use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize, Serializer};
use std::collections::BTreeMap;
use std::io::{self, Write};

/// What identifies a sweep run, shared by every shard of it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Header {
    pub sweep: String,
    /// FNV-1a of the sweep definition and the models run: shards of one run agree on it.
    pub fingerprint: String,
    pub member_count: usize,
    pub models: Vec<String>,
}

/// One member as it appears on its line of the report.
#[derive(Debug, Serialize)]
pub struct MemberLine<'a> {
    pub index: usize,
    #[serde(serialize_with = "in_order")]
    pub parameters: &'a [(String, f64)],
    pub verdict: Verdict,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unsettled: Option<Unsettled>,
    pub models: BTreeMap<&'static str, &'a Outcome>,
    pub checks: &'a [Check],
    #[serde(skip_serializing_if = "<[String]>::is_empty")]
    pub notes: &'a [String],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<&'a ModelFailure>,
}

/// The parameters as a JSON object in column order (not sorted).
fn in_order<S: Serializer>(parameters: &&[(String, f64)], s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(parameters.len()))?;
    for (path, value) in parameters.iter() {
        map.serialize_entry(path, value)?;
    }
    map.end()
}

/// The JSON text of one member, on one line.
pub fn member_line(m: &MemberResult) -> String {
    let r = &m.result;
    serde_json::to_string(&MemberLine {
        index: m.member.index,
        parameters: &m.member.parameters,
        verdict: r.verdict,
        unsettled: r.unsettled,
        models: r.runs.iter().map(|run| (run.model.name(), &run.outcome)).collect(),
        checks: &r.checks,
        notes: &r.notes,
        failure: r.failure.as_ref(),
    })
    .expect("a member serialises")
}

/// Writes a report from member lines already in member order.
pub fn write_json(header: &Header, shard: Shard, lines: &[String], out: &mut dyn Write) -> io::Result<()> {
    writeln!(out, "{{")?;
    writeln!(out, "  \"sweep\": {},", serde_json::to_string(&header.sweep)?)?;
    writeln!(out, "  \"fingerprint\": {},", serde_json::to_string(&header.fingerprint)?)?;
    writeln!(out, "  \"member_count\": {},", header.member_count)?;
    if shard != Shard::WHOLE {
        writeln!(out, "  \"shard\": \"{}/{}\",", shard.number, shard.count)?;
    }
    writeln!(out, "  \"models\": {},", serde_json::to_string(&header.models)?)?;
    writeln!(out, "  \"members\": [")?;
    for (i, line) in lines.iter().enumerate() {
        writeln!(out, "    {line}{}", if i + 1 < lines.len() { "," } else { "" })?;
    }
    writeln!(out, "  ]")?;
    writeln!(out, "}}")
}

/// The outcome columns of the CSV, per model.
const CSV_OUTCOME_COLUMNS: [&str; 5] =
    ["regime", "final_load_fraction_a", "final_height_difference", "time_constant_cycles", "runaway_cycles"];

/// One member read back from its report line: what the CSV and the summary need. The sweep
/// command and `merge` both derive their CSV and summary from the lines, so the two agree.
#[derive(Debug, Clone, Deserialize)]
pub struct MemberRecord {
    pub index: usize,
    pub parameters: serde_json::Map<String, serde_json::Value>,
    pub verdict: Verdict,
    #[serde(default)]
    pub unsettled: Option<Unsettled>,
    pub models: BTreeMap<String, Outcome>,
    pub checks: Vec<Check>,
}

impl MemberRecord {
    pub fn parse(line: &str) -> serde_json::Result<MemberRecord> {
        serde_json::from_str(line)
    }
}

/// One row per member: `index`, the parameter paths, `verdict`, then for each model
/// `<model>.regime`, `.final_load_fraction_a`, `.final_height_difference`,
/// `.time_constant_cycles`, `.runaway_cycles` (empty where a model has no value), and last
/// `cycles_needed`: for an unsettled member, the cycles the map would need (estimated).
/// A sweep with N-block members also has, per model after those, `<model>.carrying_blocks` and
/// `<model>.<block>.final_load_fraction` for every block name any member has (in the order they
/// first appear; empty for a member without that block).
pub fn write_csv(
    paths: &[String],
    models: &[String],
    rows: &[MemberRecord],
    out: &mut dyn Write,
) -> io::Result<()> {
    let mut csv = csv::Writer::from_writer(out);
    let mut header = vec!["index".to_string()];
    header.extend(paths.iter().cloned());
    header.push("verdict".into());
    let mut block_names: Vec<&str> = Vec::new();
    for b in rows.iter().flat_map(|r| r.models.values()).flat_map(|o| &o.blocks) {
        if !block_names.contains(&b.name.as_str()) {
            block_names.push(&b.name);
        }
    }
    let per_block = !block_names.is_empty();
    for m in models {
        header.extend(CSV_OUTCOME_COLUMNS.iter().map(|c| format!("{m}.{c}")));
        if per_block {
            header.push(format!("{m}.carrying_blocks"));
            header.extend(block_names.iter().map(|b| format!("{m}.{b}.final_load_fraction")));
        }
    }
    header.push("cycles_needed".into());
    csv.write_record(&header)?;
    let number = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    for row in rows {
        let mut record = vec![row.index.to_string()];
        record.extend(paths.iter().map(|p| row.parameters.get(p).map_or(String::new(), |v| v.to_string())));
        record.push(serde_json::to_value(row.verdict)?.as_str().unwrap_or_default().to_string());
        for m in models {
            match row.models.get(m) {
                Some(o) => record.extend([
                    o.regime.to_string(),
                    number(o.final_load_fraction_a),
                    number(o.final_height_difference),
                    number(o.time_constant_cycles),
                    o.runaway_cycles.map_or(String::new(), |c| c.to_string()),
                ]),
                None => record.extend(std::iter::repeat_n(String::new(), CSV_OUTCOME_COLUMNS.len())),
            }
            if per_block {
                let outcome = row.models.get(m);
                record.push(outcome.and_then(|o| o.carrying_blocks).map_or(String::new(), |n| n.to_string()));
                record.extend(block_names.iter().map(|&name| {
                    let block = outcome.and_then(|o| o.blocks.iter().find(|b| b.name == name));
                    number(block.and_then(|b| b.final_load_fraction))
                }));
            }
        }
        record.push(row.unsettled.and_then(|u| u.cycles_needed).map_or(String::new(), |n| n.to_string()));
        csv.write_record(&record)?;
    }
    csv.flush()
}

/// Members per regime (of the map) and per verdict, the range of the map's time constants and
/// runaway cycles, and the check that came closest to (or furthest past) its tolerance among the
/// members that settled.
pub fn summary(header: &Header, rows: &[MemberRecord]) -> String {
    let mut out = format!("sweep {} ({} of {} members)\n", header.sweep, rows.len(), header.member_count);
    let mut regimes: BTreeMap<String, usize> = BTreeMap::new();
    let mut verdicts: BTreeMap<String, usize> = BTreeMap::new();
    let (mut tau, mut runaway) = (Vec::new(), Vec::new());
    for row in rows {
        if let Some(map) = row.models.get(ModelId::Map.name()) {
            *regimes.entry(map.regime.to_string()).or_default() += 1;
            tau.extend(map.time_constant_cycles);
            runaway.extend(map.runaway_cycles.map(|c| c as f64));
        }
        let verdict = serde_json::to_value(row.verdict).ok().and_then(|v| v.as_str().map(String::from));
        *verdicts.entry(verdict.unwrap_or_default()).or_default() += 1;
    }
    let list = |m: &BTreeMap<String, usize>| {
        m.iter().map(|(k, n)| format!("{k} {n}")).collect::<Vec<_>>().join(", ")
    };
    let range = |v: &mut Vec<f64>| {
        if v.is_empty() {
            return "none".to_string();
        }
        v.sort_by(f64::total_cmp);
        let quantile = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        format!(
            "{:.0} .. {:.0} cycles ({} members; 10 %, 50 %, 90 %: {:.0}, {:.0}, {:.0})",
            v[0],
            v[v.len() - 1],
            v.len(),
            quantile(0.1),
            quantile(0.5),
            quantile(0.9)
        )
    };
    out += &format!("  map regime:     {}\n", if regimes.is_empty() { "-".into() } else { list(&regimes) });
    out += &format!("  verdict:        {}\n", list(&verdicts));
    out += &format!("  time constant:  {}\n", range(&mut tau));
    out += &format!("  runaway:        {}\n", range(&mut runaway));
    // An unsettled member's checks compare against a reference that had not finished: they say
    // nothing about how close the models came.
    let worst = rows
        .iter()
        .filter(|r| r.verdict != Verdict::Unsettled)
        .flat_map(|r| r.checks.iter().map(move |c| (r.index, c)))
        .filter_map(|(i, c)| Some((c.tolerance_used().filter(|u| !u.is_nan())?, i, c)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((used, index, c)) = worst {
        out += &format!(
            "  worst check:    member {index}: {} expected {} actual {} tolerance {} ({}, {})\n",
            c.name,
            c.expected,
            c.actual,
            c.tolerance,
            if used.is_finite() { format!("{:.0} % of it used", 100.0 * used) } else { "not equal".into() },
            if c.pass { "pass" } else { "FAIL" }
        );
    }
    out
}

/// FNV-1a 64 of `text`, as 16 hex digits: a stable fingerprint (not a security hash).
pub fn fingerprint(text: &str) -> String {
    let hash =
        text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3));
    format!("{hash:016x}")
}
