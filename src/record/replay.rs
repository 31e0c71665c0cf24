//! Reading a recording back (`janus replay`): every model's samples are rebuilt from the plots,
//! their outcomes re-derived exactly as `validate` derived them, the closed forms computed again
//! from the recorded scenario, and the checks re-run. What only the engine could measure again
//! (the rig's self-checks) is taken from the recording and marked `recorded`.

use super::schema::{self, Recorded, Series};
use crate::analytic::array::BlockArray;
use crate::analytic::closed_form::ClosedForm;
use crate::analytic::dimensionless::DimensionlessMap;
use crate::compare::{self, ScenarioResult};
use crate::execute::{execute, Model, Runs, StopFlag};
use crate::observe::Unobserved;
use crate::outcome::{Check, ModelId};
use crate::scenario::{LoadedScenario, Scenario};
use crate::trajectory::{self, ModelRun, Trajectory};
use re_log_encoding::DecoderApp;
use re_sdk::log::{Chunk, LogMsg};
use re_sdk::StoreKind;
use re_sdk_types::archetypes::{Scalars, TextDocument};
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    #[error("{path}: cannot read: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("{path}: not a readable Rerun recording ({message}); is it a complete .rrd file? Re-run `janus validate --rrd` to make a new one")]
    Damaged { path: String, message: String },
    #[error("{path}: not a janus recording: {message}")]
    NotJanus { path: String, message: String },
}

/// The text documents and scalar series of a recording, by entity path.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Contents {
    pub texts: BTreeMap<String, String>,
    /// (cycle, value) pairs in file order.
    pub series: BTreeMap<String, Vec<(i64, f64)>>,
    /// The same series on the `log_cycle` timeline: (log cycle, value) pairs in file order.
    pub log_series: BTreeMap<String, Vec<(i64, f64)>>,
}

/// Decodes a recording with Rerun's own decoder.
pub fn read_contents(path: &Path) -> Result<Contents, ReplayError> {
    let shown = path.display().to_string();
    let damaged = |message: String| ReplayError::Damaged { path: shown.clone(), message };
    let file =
        std::fs::File::open(path).map_err(|source| ReplayError::Read { path: shown.clone(), source })?;
    let messages =
        DecoderApp::decode_eager(std::io::BufReader::new(file)).map_err(|e| damaged(e.to_string()))?;
    let mut contents = Contents::default();
    let mut decoded = 0;
    for message in messages {
        let message = message.map_err(|e| damaged(e.to_string()))?;
        decoded += 1;
        // Only the recording's own data: the viewer layout (a blueprint store) is not read.
        let LogMsg::ArrowMsg(store, arrow) = message else { continue };
        if store.kind() != StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| damaged(e.to_string()))?;
        collect(&chunk, &mut contents);
    }
    if decoded == 0 {
        return Err(damaged("no Rerun data in it".into()));
    }
    Ok(contents)
}

/// Re-derives the validation result recorded in `path`.
pub fn replay(path: &Path) -> Result<ScenarioResult, ReplayError> {
    let shown = path.display().to_string();
    let damaged = |message: String| ReplayError::Damaged { path: shown.clone(), message };
    let not_janus = |message: &str| ReplayError::NotJanus { path: shown.clone(), message: message.into() };
    let Contents { texts, series, .. } = read_contents(path)?;

    let recorded: Recorded = texts
        .get(schema::RECORDED)
        .ok_or_else(|| not_janus("it has no janus/recorded document (a recording cut short?)"))
        .and_then(|t| ron::from_str(t).map_err(|e| not_janus(&format!("janus/recorded: {e}"))))?;
    if recorded.format != schema::FORMAT {
        return Err(not_janus(&format!(
            "format {:?}, this janus reads {:?}",
            recorded.format,
            schema::FORMAT
        )));
    }
    let ron = texts.get(schema::SCENARIO).ok_or_else(|| not_janus("it has no janus/scenario document"))?;
    let scenario = Scenario::from_ron(ron, &format!("{shown}:{}", schema::SCENARIO))
        .map_err(|e| not_janus(&e.to_string()))?;

    // The stability of a steady-wear end state is re-derived from the map, as the executor does.
    let map = scenario.is_paper_pair().then(|| DimensionlessMap::new(&scenario.params()));
    let array = BlockArray::from_scenario(&scenario);
    let block_names = scenario.block_names();
    let plotted = schema::series(block_names.as_deref());
    let mut runs = Vec::new();
    let mut notes = Vec::new();
    for m in &recorded.models {
        let mut trajectory = None;
        let outcome = match (m.relative_rate_resolution, &m.outcome) {
            (Some(resolution), _) => {
                let mut t =
                    trajectory_of(m.model, resolution, &plotted, array.len(), &series).map_err(damaged)?;
                t.height_difference_resolution = m.height_difference_resolution.unwrap_or(0.0);
                t.block_names = block_names.clone();
                let t = trajectory.insert(t);
                let mut outcome = trajectory::outcome(t);
                outcome.statistics = m.statistics;
                outcome.engine_version.clone_from(&m.engine_version);
                outcome.termination = m.termination;
                let growth = crate::analytic::fixed_point_growth_rate(map.as_ref(), &array, &outcome);
                outcome.set_fixed_point_growth_rate(growth);
                outcome
            }
            (None, Some(recorded_outcome)) if m.model == ModelId::ClosedForm => {
                let again = execute(&ClosedForm, &scenario, &mut Unobserved, &StopFlag::new())
                    .map_err(|e| not_janus(&format!("the closed forms of its scenario fail: {e}")))?;
                if again.outcome != *recorded_outcome {
                    notes.push(
                        "the closed forms computed again differ from the recorded ones (recorded by \
                         another janus version?): the checks use the ones computed now"
                            .to_string(),
                    );
                }
                again.outcome
            }
            (None, _) => {
                return Err(not_janus(&format!(
                    "model {} has no plots to re-derive its outcome from",
                    m.model.name()
                )))
            }
        };
        runs.push(ModelRun {
            model: m.model,
            outcome,
            trajectory,
            self_checks: m.self_checks.iter().map(|c| Check { recorded: true, ..c.clone() }).collect(),
            wall_time_s: None,
        });
    }
    // A closed form that does not apply was not run and left nothing in the recording; why it
    // does not apply follows from the scenario, as in `validate`.
    let recorded_closed_form = recorded.models.iter().any(|m| m.model == ModelId::ClosedForm);
    let not_applicable: Vec<(ModelId, String)> = (!recorded_closed_form)
        .then(|| ClosedForm.not_applicable(&scenario))
        .flatten()
        .map(|reason| (ModelId::ClosedForm, reason))
        .into_iter()
        .collect();
    let loaded = LoadedScenario { origin: recorded.origin.clone(), scenario };
    let mut result = compare::judge(
        &loaded,
        Runs { runs, failure: recorded.failure, stopped: recorded.stopped, not_applicable },
    );
    result.notes.extend(notes);
    Ok(result)
}

fn collect(chunk: &Chunk, contents: &mut Contents) {
    let path = chunk.entity_path().to_string();
    let path = path.trim_start_matches('/').to_string();
    let text = TextDocument::descriptor_text().component;
    for rows in chunk.iter_slices::<String>(text) {
        if let Some(t) = rows.first() {
            contents.texts.insert(path.clone(), t.to_string());
        }
    }
    let scalars = Scalars::descriptor_scalars().component;
    for (timeline, series) in [
        (schema::CYCLE_TIMELINE, &mut contents.series),
        (schema::LOG_CYCLE_TIMELINE, &mut contents.log_series),
    ] {
        if let Some(times) = chunk.timelines().get(&timeline.into()) {
            let values = chunk.iter_slices::<f64>(scalars);
            let points = series.entry(path.clone()).or_default();
            for (&time, row) in times.times_raw().iter().zip(values) {
                if let Some(&v) = row.first() {
                    points.push((time, v));
                }
            }
        }
    }
}

/// Rebuilds a model's samples of `blocks` blocks from its `plotted` series (one value per series
/// per cycle).
fn trajectory_of(
    model: ModelId,
    resolution: f64,
    plotted: &[Series],
    blocks: usize,
    series: &BTreeMap<String, Vec<(i64, f64)>>,
) -> Result<Trajectory, String> {
    let mut columns: Vec<BTreeMap<i64, f64>> = Vec::new();
    for q in plotted {
        let path = schema::series_path(&q.name, model);
        let points = series.get(&path).ok_or_else(|| format!("the series {path} is missing"))?;
        columns.push(points.iter().copied().collect());
    }
    let mut trajectory = Trajectory::new(resolution);
    for &cycle in columns[0].keys() {
        let mut values = vec![0.0; columns.len()];
        for (v, column) in values.iter_mut().zip(&columns) {
            *v = *column
                .get(&cycle)
                .ok_or_else(|| format!("{} has no value at cycle {cycle}", model.name()))?;
        }
        trajectory.insert(schema::sample_from(plotted, blocks, cycle as u64, &values));
    }
    if trajectory.first().is_none() {
        return Err(format!("{} has no samples", model.name()));
    }
    Ok(trajectory)
}
