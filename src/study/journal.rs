//! The sweep journal: every finished member's report line, appended as the member finishes, so
//! that a run cut short (SIGTERM, SIGKILL, a power cut, Slurm's time limit) loses only the members
//! in flight, and `janus sweep --resume` runs only what is missing.
//!
//! `REPORT.json.journal` beside the report: one header line (the run's [`Header`] and shard), then
//! one member line per finished member, in the order they finished. Each line is handed to the
//! operating system as soon as it is written (a killed process loses nothing written) and the file
//! is synced to disk at most [`SYNC_INTERVAL`] apart (a power cut loses at most that much). The
//! journal is removed once the report holds every member of the run; an interrupted run keeps both.

use super::merge::{self, MergeError};
use super::report::{Header, MemberRecord};
use super::run::Shard;
use crate::compare::Verdict;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The longest a finished member waits in the page cache before the journal is synced to disk.
pub const SYNC_INTERVAL: Duration = Duration::from_secs(1);

/// Where the journal of the report at `report` lives.
pub fn path_of(report: &Path) -> PathBuf {
    let mut name = report.as_os_str().to_owned();
    name.push(".journal");
    PathBuf::from(name)
}

/// The journal's first line: which run the member lines belong to.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
struct JournalHeader {
    #[serde(flatten)]
    header: Header,
    shard: String,
}

/// Why an earlier run cannot be resumed. Each means exit status 2: nothing was run or written.
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    #[error("{report}: nothing to resume: neither the report nor its journal {journal} exists (run without --resume to start the sweep)")]
    Nothing { report: String, journal: String },
    #[error("{origin}: cannot read: {source}")]
    Read { origin: String, source: io::Error },
    #[error("{origin}:{line}: not a janus sweep journal ({message}); remove it to start the sweep over")]
    NotAJournal { origin: String, line: usize, message: String },
    #[error(transparent)]
    Report(#[from] MergeError),
    #[error("{origin} is from another sweep run ({what}: {found}, this run: {expected}); resume only with the sweep file, --models and --shard that wrote it, or write to another report")]
    Foreign { origin: String, what: &'static str, found: String, expected: String },
    #[error("{journal} holds {members} finished member(s) of an earlier run that did not finish: resume it with --resume {report}, or remove the journal to start over")]
    Unfinished { journal: String, report: String, members: usize },
}

/// What an earlier, unfinished run left: its finished members' lines by index.
#[derive(Debug, Default)]
pub struct Previous {
    pub lines: BTreeMap<usize, String>,
}

/// Reads what an earlier run of the same sweep left in `report` and its journal: the members that
/// finished (an interrupted member is run again). Refuses files of another run.
pub fn read_previous(report: &Path, header: &Header, shard: Shard) -> Result<Previous, ResumeError> {
    let journal = path_of(report);
    let (has_report, has_journal) = (report.exists(), journal.exists());
    if !has_report && !has_journal {
        return Err(ResumeError::Nothing {
            report: report.display().to_string(),
            journal: journal.display().to_string(),
        });
    }
    let expected = JournalHeader { header: header.clone(), shard: shard.to_string() };
    let mut previous = Previous::default();
    if has_report {
        let origin = report.display().to_string();
        let text = read(report)?;
        let read = merge::read(&origin, &text)?;
        let found = JournalHeader { header: read.header, shard: merge::shard_of(&text).to_string() };
        same_run(&origin, &found, &expected)?;
        previous.keep(read.members);
    }
    if has_journal {
        let origin = journal.display().to_string();
        let text = read(&journal)?;
        let (found, members) = parse(&origin, &text)?;
        same_run(&origin, &found, &expected)?;
        previous.keep(members);
    }
    Ok(previous)
}

/// Refuses to start a run over a journal an unfinished run left, unless it is resumed.
pub fn refuse_unfinished(report: &Path) -> Result<(), ResumeError> {
    let journal = path_of(report);
    if !journal.exists() {
        return Ok(());
    }
    let origin = journal.display().to_string();
    let members = parse(&origin, &read(&journal)?).map_or(0, |(_, m)| m.len());
    Err(ResumeError::Unfinished { journal: origin, report: report.display().to_string(), members })
}

impl Previous {
    /// Keeps the members that finished (not interrupted); a later source replaces an earlier one.
    fn keep(&mut self, members: Vec<(usize, String)>) {
        for (index, line) in members {
            let finished =
                MemberRecord::parse(&line).is_ok_and(|record| record.verdict != Verdict::Interrupted);
            if finished {
                self.lines.insert(index, line);
            }
        }
    }
}

fn read(path: &Path) -> Result<String, ResumeError> {
    std::fs::read_to_string(path)
        .map_err(|source| ResumeError::Read { origin: path.display().to_string(), source })
}

fn same_run(origin: &str, found: &JournalHeader, expected: &JournalHeader) -> Result<(), ResumeError> {
    let foreign = |what, found: String, expected: String| {
        Err(ResumeError::Foreign { origin: origin.to_string(), what, found, expected })
    };
    let (f, e) = (&found.header, &expected.header);
    if f.sweep != e.sweep {
        return foreign("sweep name", f.sweep.clone(), e.sweep.clone());
    }
    if f.models != e.models {
        return foreign("models", f.models.join(","), e.models.join(","));
    }
    if f.fingerprint != e.fingerprint || f.member_count != e.member_count {
        return foreign("definition fingerprint", f.fingerprint.clone(), e.fingerprint.clone());
    }
    if found.shard != expected.shard {
        return foreign("shard", found.shard.clone(), expected.shard.clone());
    }
    Ok(())
}

/// The header and member lines of a journal. A last line cut off mid-write (a power cut) is
/// dropped: that member runs again.
fn parse(origin: &str, text: &str) -> Result<(JournalHeader, Vec<(usize, String)>), ResumeError> {
    let bad =
        |line: usize, message: String| ResumeError::NotAJournal { origin: origin.into(), line, message };
    let mut lines = text.split_inclusive('\n').enumerate();
    let (_, first) = lines.next().ok_or_else(|| bad(1, "it is empty".into()))?;
    let header: JournalHeader = serde_json::from_str(first.trim_end()).map_err(|e| bad(1, e.to_string()))?;
    let mut members = Vec::new();
    for (i, line) in lines {
        let whole = line.ends_with('\n');
        match MemberRecord::parse(line.trim_end()) {
            Ok(record) => members.push((record.index, line.trim_end().to_string())),
            Err(_) if !whole => break,
            Err(e) => return Err(bad(i + 1, format!("member line: {e}"))),
        }
    }
    Ok((header, members))
}

/// An open journal that finished members are appended to (from any worker thread).
pub struct Journal {
    path: PathBuf,
    file: Mutex<(std::fs::File, Instant)>,
}

impl Journal {
    /// Starts the journal of `report` for this run, holding `kept` (the members an earlier run
    /// finished): written whole beside it and renamed into place, so an earlier journal is replaced
    /// only by one that holds at least as much.
    pub fn start(report: &Path, header: &Header, shard: Shard, kept: &Previous) -> io::Result<Journal> {
        let path = path_of(report);
        let first = JournalHeader { header: header.clone(), shard: shard.to_string() };
        crate::report::write_atomically(&path, |out| {
            writeln!(out, "{}", serde_json::to_string(&first)?)?;
            for line in kept.lines.values() {
                writeln!(out, "{line}")?;
            }
            Ok(())
        })?;
        let file = std::fs::OpenOptions::new().append(true).open(&path)?;
        Ok(Journal { path, file: Mutex::new((file, Instant::now())) })
    }

    /// Appends a finished member's line: handed to the operating system at once, synced to disk
    /// when the last sync is [`SYNC_INTERVAL`] old.
    pub fn record(&self, line: &str) -> io::Result<()> {
        let mut guard = self.file.lock().expect("no thread panics holding the journal");
        let (file, last_sync) = &mut *guard;
        file.write_all(format!("{line}\n").as_bytes())?;
        if last_sync.elapsed() >= SYNC_INTERVAL {
            file.sync_data()?;
            *last_sync = Instant::now();
        }
        Ok(())
    }

    /// Syncs what was appended (the run was cut short: the journal stays for `--resume`).
    pub fn keep(self) -> io::Result<()> {
        self.file.into_inner().expect("no thread panics holding the journal").0.sync_data()
    }

    /// Removes the journal: the report now holds every member.
    pub fn remove(self) -> io::Result<()> {
        drop(self.file);
        std::fs::remove_file(&self.path)
    }
}
