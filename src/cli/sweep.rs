use super::error::CliError;
use super::output::Stdout;
use super::{exit_status, models, writable_dir};
use crate::compare::Verdict;
use crate::execute::StopFlag;
use crate::outcome::ModelId;
use crate::record::SweepRecorder;
use crate::report::write_atomically;
use crate::study::definition::Member;
use crate::study::journal::{self, Journal, Previous};
use crate::study::merge::{self, ShardReport};
use crate::study::report::{self, Header, MemberRecord};
use crate::study::{self, run, Shard};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};

/// How `janus sweep` runs its members.
pub(super) struct Running {
    /// Members at once [default: the cores].
    pub jobs: Option<usize>,
    pub shard: Shard,
    /// `--settle MAX`: every member with `cycles: Settle(max: MAX)`.
    pub settle: Option<u64>,
}

/// What `janus sweep` and `janus merge` write.
pub(super) struct Outputs<'a> {
    pub report: Option<&'a Path>,
    pub csv: Option<&'a Path>,
    /// The report is that of an earlier, cut-off run of the same sweep: keep its finished members.
    pub resume: bool,
}

/// `janus sweep`: every member is built and validated before anything runs. With a report, each
/// finished member is journalled as it finishes (`study::journal`); `resume` names the report of an
/// earlier, cut-off run of the same sweep, whose finished members are kept and not run again.
pub(super) fn run_sweep(
    path: &Path,
    model_ids: &[ModelId],
    running: Running,
    outputs: Outputs,
    rrd: Option<&Path>,
    stop: &StopFlag,
) -> Result<u8, CliError> {
    let Running { jobs, shard, settle } = running;
    let models = models::selection(model_ids)?;
    let mut sweep = study::load(path)?;
    if let Some(max) = settle {
        sweep.settle(max)?;
    }
    for p in outputs.report.into_iter().chain(outputs.csv).chain(rrd) {
        writable_dir(p)?;
    }
    let model_names: Vec<String> = models.iter().map(|m| m.id().name().to_string()).collect();
    let definition = ron::ser::to_string(&sweep.file).expect("a sweep serialises");
    // --settle changes every member's run, so it is part of what identifies the run.
    let definition = match settle {
        Some(max) => format!("{definition}\n--settle {max}"),
        None => definition,
    };
    let header = Header {
        sweep: sweep.file.name.clone(),
        fingerprint: report::fingerprint(&format!("{definition}\n{}", model_names.join(","))),
        member_count: sweep.members.len(),
        models: model_names,
    };
    let previous = match (outputs.report, outputs.resume) {
        (Some(report), true) => journal::read_previous(report, &header, shard)?,
        (Some(report), false) => {
            journal::refuse_unfinished(report)?;
            Previous::default()
        }
        (None, _) => Previous::default(),
    };
    let journal = outputs
        .report
        .map(|report| {
            Journal::start(report, &header, shard, &previous).map_err(|e| {
                CliError::Usage(format!(
                    "{}: cannot write the journal: {e} (free space or fix permissions); nothing was run.",
                    journal::path_of(report).display()
                ))
            })
        })
        .transpose()?;
    let recorder = rrd
        .map(|p| SweepRecorder::create(p, &sweep.file.name, sweep.members.iter().map(|m| &m.scenario)))
        .transpose()
        .map_err(|e| CliError::Usage(format!("{e}\nnothing was run.")))?;
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let taken: Vec<&Member> = sweep.members.iter().filter(|m| shard.takes(m.index)).collect();
    let to_run: Vec<&Member> =
        taken.iter().copied().filter(|m| !previous.lines.contains_key(&m.index)).collect();
    let bar = ProgressBar::with_draw_target(Some(taken.len() as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} members ({elapsed}, ETA {eta})")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar.set_prefix(sweep.file.name.clone());
    bar.set_position((taken.len() - to_run.len()) as u64);
    bar.reset_eta();
    let journal_failed = std::sync::atomic::AtomicBool::new(false);
    // Each member's report line, made once as it finishes: journalled, then reported.
    let lines = std::sync::Mutex::new(previous.lines);
    run::run(&sweep, &to_run, &models, jobs, stop, |member| {
        if let Some(recorder) = &recorder {
            recorder.member(member.member.index, &member.member.parameters, &member.result);
        }
        let line = report::member_line(member);
        if let Some(journal) = &journal {
            let finished = member.result.verdict != Verdict::Interrupted;
            if finished && journal.record(&line).is_err() {
                journal_failed.store(true, std::sync::atomic::Ordering::Relaxed);
            }
        }
        lines.lock().expect("no member panics holding the lines").insert(member.member.index, line);
        bar.inc(1);
    });
    bar.finish_and_clear();
    let recorded = match recorder.map(SweepRecorder::close) {
        Some(Err(e)) => {
            eprintln!("janus: {e}");
            false
        }
        _ => true,
    };

    let lines = lines.into_inner().expect("the members have finished");
    let shard_report =
        ShardReport { origin: path.display().to_string(), header, members: lines.into_iter().collect() };
    // The CSV and the summary are read back from the lines, as `merge` reads them.
    let records: Vec<MemberRecord> = shard_report
        .members
        .iter()
        .map(|(_, l)| MemberRecord::parse(l).expect("a member line parses back"))
        .collect();
    let verdicts = records.iter().map(|r| r.verdict).collect::<Vec<_>>();
    let finished = verdicts.iter().filter(|&&v| v != Verdict::Interrupted).count();
    let interrupted = stop.requested() || finished < taken.len();
    let written = write_outputs(&shard_report, &records, shard, &sweep.parameter_paths, &outputs);
    let journalled = match journal {
        Some(journal) if written && !interrupted => journal.remove().is_ok(),
        Some(journal) => {
            if journal_failed.into_inner() {
                eprintln!(
                    "janus: the journal could not record every member: a resumed run may run some again"
                );
            }
            journal.keep().is_ok()
        }
        None => true,
    };
    Ok(exit_status(!(written && recorded && journalled), interrupted, &verdicts))
}

/// `janus merge`: every shard report is read and checked before anything is written.
pub(super) fn run_merge(paths: &[PathBuf], outputs: Outputs) -> Result<u8, CliError> {
    for p in outputs.report.into_iter().chain(outputs.csv) {
        writable_dir(p)?;
    }
    let mut reports = Vec::with_capacity(paths.len());
    for path in paths {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|source| merge::MergeError::Read { origin: origin.clone(), source })?;
        reports.push(merge::read(&origin, &text)?);
    }
    let (header, lines) = merge::merge(&reports)?;
    let records: Vec<MemberRecord> =
        lines.iter().map(|l| MemberRecord::parse(l).expect("merge::read parsed every line")).collect();
    let paths_of_first: Vec<String> =
        records.first().map_or(Vec::new(), |r| r.parameters.keys().cloned().collect());
    let merged = ShardReport {
        origin: "merged".into(),
        header,
        members: records.iter().map(|r| r.index).zip(lines).collect(),
    };
    let verdicts: Vec<_> = records.iter().map(|r| r.verdict).collect();
    let written = write_outputs(&merged, &records, Shard::WHOLE, &paths_of_first, &outputs);
    Ok(exit_status(!written, false, &verdicts))
}

/// Writes the report and the CSV and prints the summary; `records` are the report's member lines
/// parsed. False if a file could not be written (the error is printed, no partial file is left).
fn write_outputs(
    report: &ShardReport,
    records: &[MemberRecord],
    shard: Shard,
    parameter_paths: &[String],
    outputs: &Outputs,
) -> bool {
    let lines: Vec<String> = report.members.iter().map(|(_, l)| l.clone()).collect();
    let mut ok = true;
    let mut fail = |path: &Path, what: &str, e: std::io::Error| {
        eprintln!(
            "janus: {}: cannot write the {what}: {e} (no file was left there; free space or fix permissions, then run again)",
            path.display()
        );
        ok = false;
    };
    if let Some(path) = outputs.report {
        if let Err(e) = write_atomically(path, |out| report::write_json(&report.header, shard, &lines, out)) {
            fail(path, "report", e);
        }
    }
    if let Some(path) = outputs.csv {
        let models = &report.header.models;
        if let Err(e) = write_atomically(path, |out| report::write_csv(parameter_paths, models, records, out))
        {
            fail(path, "CSV", e);
        }
    }
    Stdout::default().print(&report::summary(&report.header, records));
    ok
}
