use super::error::CliError;
use super::output::Stdout;
use super::{exit_status, models, writable_dir};
use crate::execute::StopFlag;
use crate::outcome::ModelId;
use crate::record::SweepRecorder;
use crate::report::write_atomically;
use crate::study::merge::{self, ShardReport};
use crate::study::report::{self, Header, MemberRecord};
use crate::study::{self, run, Shard};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};

/// What `janus sweep` and `janus merge` write.
pub(super) struct Outputs<'a> {
    pub report: Option<&'a Path>,
    pub csv: Option<&'a Path>,
}

/// `janus sweep`: every member is built and validated before anything runs.
pub(super) fn run_sweep(
    path: &Path,
    model_ids: &[ModelId],
    jobs: Option<usize>,
    shard: Shard,
    outputs: Outputs,
    rrd: Option<&Path>,
    stop: &StopFlag,
) -> Result<u8, CliError> {
    let models = models::selection(model_ids)?;
    let sweep = study::load(path)?;
    for p in outputs.report.into_iter().chain(outputs.csv).chain(rrd) {
        writable_dir(p)?;
    }
    let recorder = rrd
        .map(|p| SweepRecorder::create(p, &sweep.file.name))
        .transpose()
        .map_err(|e| CliError::Usage(format!("{e}\nnothing was run.")))?;
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let taken = sweep.members.iter().filter(|m| shard.takes(m.index)).count();
    let bar = ProgressBar::with_draw_target(Some(taken as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} members ({elapsed}, ETA {eta})")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar.set_prefix(sweep.file.name.clone());
    let results = run::run(&sweep, shard, &models, jobs, stop, |member| {
        if let Some(recorder) = &recorder {
            recorder.member(member.member.index, &member.member.parameters, &member.result);
        }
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

    let model_names: Vec<String> = models.iter().map(|m| m.id().name().to_string()).collect();
    let definition = ron::ser::to_string(&sweep.file).expect("a sweep serialises");
    let header = Header {
        sweep: sweep.file.name.clone(),
        fingerprint: report::fingerprint(&format!("{definition}\n{}", model_names.join(","))),
        member_count: sweep.members.len(),
        models: model_names,
    };
    let lines: Vec<String> = results.iter().map(report::member_line).collect();
    let interrupted = stop.requested() || results.len() < taken;
    let shard_report = ShardReport {
        origin: path.display().to_string(),
        header,
        members: results.iter().map(|r| r.member.index).zip(lines).collect(),
    };
    let verdicts = results.iter().map(|r| r.result.verdict).collect::<Vec<_>>();
    // The CSV and the summary are read back from the lines, as `merge` reads them.
    let records: Vec<MemberRecord> = shard_report
        .members
        .iter()
        .map(|(_, l)| MemberRecord::parse(l).expect("a member line parses back"))
        .collect();
    let written = write_outputs(&shard_report, &records, shard, &sweep.parameter_paths, &outputs);
    Ok(exit_status(!(written && recorded), interrupted, &verdicts))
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
