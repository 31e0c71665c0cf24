use super::{conclude, print_result};
use crate::compare::{self, ScenarioResult};
use crate::models::ModelId;
use crate::observe::{install_interrupt_handler, interrupted, Observe, Observers, Progress};
use crate::record::{recording_path, Recorder};
use crate::scenario::{self, LoadedScenario, Scenario, TABLE1_ORIGIN};
use std::path::{Path, PathBuf};

/// `janus validate`: everything is checked before anything runs, so bad input writes nothing.
pub(super) fn run(
    paths: &[PathBuf],
    models: &[ModelId],
    report_path: Option<&Path>,
    rrd_path: Option<&Path>,
) -> Result<u8, String> {
    let models: Vec<_> = model_selection(models)?.into_iter().map(ModelId::model).collect();
    let scenarios = load_all(paths)?;
    for path in report_path.into_iter().chain(rrd_path) {
        check_writable_dir(path)?;
    }
    install_interrupt_handler();

    let mut results: Vec<ScenarioResult> = Vec::with_capacity(scenarios.len());
    for scenario in &scenarios {
        let mut progress = Progress::new();
        let mut recorder = match rrd_path {
            Some(base) => {
                let path = recording_path(base, &scenario.scenario.name, scenarios.len() > 1);
                Some(Recorder::create(&path, scenario).map_err(|e| e.to_string())?)
            }
            None => None,
        };
        let mut observers: Vec<&mut dyn Observe> = vec![&mut progress];
        if let Some(recorder) = recorder.as_mut() {
            observers.push(recorder);
        }
        let result = compare::compare(scenario, &models, &mut Observers(observers));
        let table = print_result(&result)?;
        if let Some(recorder) = recorder {
            recorder.finish(&result, &table).map_err(|e| e.to_string())?;
        }
        print_timing(&result);
        results.push(result);
        if interrupted() {
            break;
        }
    }
    conclude(&results, report_path)
}

fn model_selection(models: &[ModelId]) -> Result<Vec<ModelId>, String> {
    let mut models = models.to_vec();
    models.sort();
    models.dedup();
    if !models.contains(&ModelId::Map) {
        return Err(
            "--models must include map: it is the reference the other models are checked against".into()
        );
    }
    if models.len() < 2 {
        return Err("--models names only the map: name at least one model to check against it (e.g. --models map,closed-form)".into());
    }
    Ok(models)
}

/// Loads every scenario, reporting all bad files at once.
fn load_all(paths: &[PathBuf]) -> Result<Vec<LoadedScenario>, String> {
    if paths.is_empty() {
        return Ok(vec![LoadedScenario { origin: TABLE1_ORIGIN.into(), scenario: Scenario::table1() }]);
    }
    let (loaded, errors): (Vec<_>, Vec<_>) = paths.iter().map(|p| scenario::load(p)).partition(Result::is_ok);
    if !errors.is_empty() {
        let messages: Vec<String> = errors.into_iter().map(|e| e.unwrap_err().to_string()).collect();
        return Err(format!("{}\nnothing was run.", messages.join("\njanus: ")));
    }
    let loaded: Vec<LoadedScenario> = loaded.into_iter().map(Result::unwrap).collect();
    let mut names: Vec<&str> = loaded.iter().map(|l| l.scenario.name.as_str()).collect();
    names.sort();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("two scenario files use the name {:?}; names must be unique in one run", w[0]));
    }
    Ok(loaded)
}

fn check_writable_dir(path: &Path) -> Result<(), String> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if dir.is_dir() {
        Ok(())
    } else {
        Err(format!(
            "{}: cannot write the report: directory {} does not exist",
            path.display(),
            dir.display()
        ))
    }
}

/// Wall time per model, and strokes per second where a rig was simulated.
fn print_timing(result: &ScenarioResult) {
    let parts: Vec<String> = result
        .wall_times_s
        .iter()
        .map(|&(model, seconds)| {
            let statistics = result.runs.iter().find(|r| r.model == model).and_then(|r| r.outcome.statistics);
            match statistics {
                Some(st) => format!(
                    "{} {seconds:.1} s ({:.1} strokes/s)",
                    model.name(),
                    st.strokes_simulated as f64 / seconds
                ),
                None => format!("{} {seconds:.2} s", model.name()),
            }
        })
        .collect();
    println!("  wall time: {}\n", parts.join(", "));
}
