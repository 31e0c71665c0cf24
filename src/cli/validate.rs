use super::error::CliError;
use super::output::Stdout;
use super::{conclude, models, stop_on_signal, table_text, writable_dir};
use crate::compare::{self, tolerance, ScenarioResult};
use crate::execute;
use crate::observe::{Observe, Observers, Progress};
use crate::outcome::ModelId;
use crate::record::{recording_path, Recorder, Sink};
use crate::scenario::{self, LoadedScenario, Scenario, TABLE1_ORIGIN};
use std::path::{Path, PathBuf};

/// `janus validate`: everything is checked before anything runs, so bad input writes nothing.
pub(super) fn run(
    paths: &[PathBuf],
    model_ids: &[ModelId],
    report_path: Option<&Path>,
    rrd_path: Option<&Path>,
    view: bool,
) -> Result<u8, CliError> {
    let models = models::selection(model_ids)?;
    let scenarios = load_all(paths)?;
    for path in report_path.into_iter().chain(rrd_path) {
        writable_dir(path)?;
    }
    let stop = stop_on_signal();
    let mut out = Stdout::default();
    let mut write_errors = Vec::new();
    let mut results: Vec<ScenarioResult> = Vec::with_capacity(scenarios.len());
    for scenario in &scenarios {
        let mut progress = Progress::new();
        let sink = match rrd_path {
            Some(base) => {
                Some(Sink::File(recording_path(base, &scenario.scenario.name, scenarios.len() > 1)))
            }
            None => view.then_some(Sink::Viewer),
        };
        let model_ids: Vec<ModelId> = models.iter().map(|m| m.id()).collect();
        let recorder = sink.map(|sink| Recorder::create(&sink, scenario, &model_ids));
        let mut recorder = match recorder {
            // No viewer for the first scenario: nothing has run yet, so stop here (status 2).
            Some(Err(e)) if view && results.is_empty() => return Err(CliError::Usage(e.to_string())),
            Some(Err(e)) => {
                eprintln!("janus: {e}");
                write_errors.push(e.to_string());
                None
            }
            Some(Ok(recorder)) => Some(recorder),
            None => None,
        };
        let mut observers: Vec<&mut dyn Observe> = vec![&mut progress];
        if let Some(recorder) = recorder.as_mut() {
            observers.push(recorder);
        }
        let runs = execute::run_models(&scenario.scenario, &models, &mut Observers(observers), &stop);
        let result = compare::judge(scenario, runs);
        let table = table_text(&result);
        out.print(&table);
        if let Some(recorder) = recorder {
            if let Err(e) = recorder.close(&result, &table) {
                eprintln!("janus: {e}");
                write_errors.push(e.to_string());
            }
        }
        out.print(&timing(&result));
        results.push(result);
        if stop.requested() {
            break;
        }
    }
    let not_run: Vec<&str> = scenarios[results.len()..].iter().map(|s| s.scenario.name.as_str()).collect();
    Ok(conclude(&results, report_path, write_errors, &not_run, &mut out))
}

/// Loads every scenario, reporting all bad files at once.
pub(super) fn load_all(paths: &[PathBuf]) -> Result<Vec<LoadedScenario>, CliError> {
    if paths.is_empty() {
        return Ok(vec![LoadedScenario { origin: TABLE1_ORIGIN.into(), scenario: Scenario::table1() }]);
    }
    let admitted = |loaded: LoadedScenario| {
        let scenario = tolerance::admit(loaded.scenario, &loaded.origin)?;
        Ok(LoadedScenario { scenario, ..loaded })
    };
    let (loaded, errors): (Vec<_>, Vec<_>) =
        paths.iter().map(|p| scenario::load(p).and_then(admitted)).partition(Result::is_ok);
    if !errors.is_empty() {
        return Err(CliError::Scenarios(errors.into_iter().filter_map(Result::err).collect()));
    }
    let loaded: Vec<LoadedScenario> = loaded.into_iter().filter_map(Result::ok).collect();
    let mut names: Vec<&str> = loaded.iter().map(|l| l.scenario.name.as_str()).collect();
    names.sort();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(CliError::Usage(format!(
            "two scenario files use the name {:?}; names must be unique in one run (reports and \
             recordings are keyed by them): rename one",
            w[0]
        )));
    }
    Ok(loaded)
}

/// Wall time per model, and strokes per second where a rig was simulated.
fn timing(result: &ScenarioResult) -> String {
    let parts: Vec<String> = result
        .runs
        .iter()
        .filter_map(|run| {
            let seconds = run.wall_time_s?;
            Some(match run.outcome.statistics {
                Some(st) => format!(
                    "{} {seconds:.1} s ({:.1} strokes/s)",
                    run.model,
                    st.strokes_simulated as f64 / seconds
                ),
                None => format!("{} {seconds:.2} s", run.model),
            })
        })
        .collect();
    format!("  wall time: {}\n\n", parts.join(", "))
}

/// `janus sensitivity`: every scenario is loaded before anything runs.
pub(super) fn sensitivity(
    paths: &[PathBuf],
    engines: &[ModelId],
    report_path: Option<&Path>,
) -> Result<u8, CliError> {
    use crate::study::sensitivity;
    // The reference rig by default: the study asks which checks catch a wrong engine, and one
    // rig answers it in about a minute per scenario, where every engine built in took over 15
    // minutes on table1 alone (docs/sensitivity.md).
    let engines = if engines.is_empty() { vec![ModelId::Rapier] } else { models::chosen_engines(engines)? };
    let scenarios = load_all(paths)?;
    if let Some(path) = report_path {
        writable_dir(path)?;
    }
    let map = models::model(ModelId::Map);
    let mut out = Stdout::default();
    let mut studies = Vec::new();
    for (engine, scenario) in engines.iter().flat_map(|&e| scenarios.iter().map(move |s| (e, s))) {
        let bar = indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::stderr())
            .with_style(
                indicatif::ProgressStyle::with_template(
                    "{prefix}: {pos} rig runs started, now {msg} ({elapsed})",
                )
                .expect("the template is valid"),
            )
            .with_prefix(format!("{} on {engine}", scenario.scenario.name));
        bar.enable_steady_tick(std::time::Duration::from_millis(500));
        let progress = |step: &str| {
            bar.inc(1);
            bar.set_message(step.to_string());
        };
        let faulted = |faults| models::with_faults(engine, faults).expect("an engine (checked above)");
        let study = match sensitivity::study(scenario, map.as_ref(), &faulted, &progress) {
            Ok(study) => study,
            Err(e) => {
                eprintln!("janus: {e}");
                return Ok(super::exit::SIMULATION_FAILED);
            }
        };
        bar.finish_and_clear();
        out.print(&sensitivity::table(std::slice::from_ref(&study)));
        studies.push(study);
    }
    if let Some(path) = report_path {
        #[derive(serde::Serialize)]
        struct Report<'a> {
            scenarios: &'a [sensitivity::ScenarioSensitivity],
        }
        let written = crate::report::write_atomically(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &Report { scenarios: &studies })?;
            std::io::Write::write_all(w, b"\n")
        });
        if let Err(e) = written {
            eprintln!("janus: {}: cannot write the report: {e} (no file was left there)", path.display());
            return Ok(super::exit::WRITE_FAILED);
        }
    }
    let all_caught = studies
        .iter()
        .all(|s| s.baseline == crate::compare::Verdict::Agree && s.faults.iter().all(|f| f.answered()));
    out.print(&format!(
        "{}\n",
        if all_caught {
            "every fault that changes the run is caught"
        } else {
            "some fault that changes the run passes the gate (or a scenario disagrees without one)"
        }
    ));
    Ok(if all_caught { super::exit::AGREE } else { super::exit::DISAGREE })
}
