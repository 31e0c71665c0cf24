use super::{EXIT_AGREE, EXIT_DISAGREE, EXIT_SIMULATION_FAILED};
use crate::compare::{self, ScenarioResult, Verdict};
use crate::models::ModelId;
use crate::observe::Progress;
use crate::report::{self, json::Json, table::Table, Export};
use crate::scenario::{self, LoadedScenario, Scenario, TABLE1_ORIGIN};
use std::io::Write;
use std::path::{Path, PathBuf};

/// `janus validate`: everything is checked before anything runs, so bad input writes nothing.
pub(super) fn run(paths: &[PathBuf], models: &[ModelId], report_path: Option<&Path>) -> Result<u8, String> {
    let models: Vec<_> = model_selection(models)?.into_iter().map(ModelId::model).collect();
    let scenarios = load_all(paths)?;
    if let Some(path) = report_path {
        check_writable_dir(path)?;
    }

    let mut results: Vec<ScenarioResult> = Vec::with_capacity(scenarios.len());
    let stdout = std::io::stdout();
    for scenario in &scenarios {
        let mut progress = Progress::new();
        let result = compare::compare(scenario, &models, &mut progress);
        let mut out = stdout.lock();
        Table.export(std::slice::from_ref(&result), &mut out).map_err(|e| format!("cannot print: {e}"))?;
        out.flush().map_err(|e| format!("cannot print: {e}"))?;
        results.push(result);
    }
    if let Some(path) = report_path {
        report::write_file(path, &Json, &results)
            .map_err(|e| format!("{}: cannot write the report: {e}", path.display()))?;
    }
    let failed: Vec<&str> = results
        .iter()
        .filter(|r| r.verdict == Verdict::SimulationFailed)
        .map(|r| r.scenario.scenario.name.as_str())
        .collect();
    if !failed.is_empty() {
        println!(
            "{} of {} scenario(s) failed to simulate: {}",
            failed.len(),
            results.len(),
            failed.join(", ")
        );
        return Ok(EXIT_SIMULATION_FAILED);
    }
    let disagreeing: Vec<&str> = results
        .iter()
        .filter(|r| r.verdict == Verdict::Disagree)
        .map(|r| r.scenario.scenario.name.as_str())
        .collect();
    if disagreeing.is_empty() {
        println!("all {} scenario(s) agree", results.len());
        Ok(EXIT_AGREE)
    } else {
        println!(
            "{} of {} scenario(s) disagree: {}",
            disagreeing.len(),
            results.len(),
            disagreeing.join(", ")
        );
        Ok(EXIT_DISAGREE)
    }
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
