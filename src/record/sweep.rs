//! A sweep's recording (`janus sweep --rrd`): every member's trajectories in one Rerun file, at
//! `plots/<quantity>/<model>/<member index>` so that one view per quantity overlays all members,
//! and each member's parameters and verdict as a text document at `members/<index>`. Members are
//! sent as they finish (from any worker thread) and dropped, so memory stays flat.

use super::schema;
use super::writer::{send_series, RecordingError};
use crate::compare::ScenarioResult;
use rerun::blueprint::{Blueprint, BlueprintActivation, Grid, TimeSeriesView};
use rerun::{RecordingStream, RecordingStreamBuilder, TextDocument};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pub struct SweepRecorder {
    stream: RecordingStream,
    path: PathBuf,
    partial: PathBuf,
    /// The first error met while sending a member, reported by `close`.
    send_error: Mutex<Option<String>>,
}

impl SweepRecorder {
    pub fn create(path: &Path, sweep_name: &str) -> Result<SweepRecorder, RecordingError> {
        let partial = path.with_extension("rrd.partial");
        let fail = |e: &dyn std::fmt::Display| RecordingError::Write {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let stream = RecordingStreamBuilder::new(schema::APPLICATION_ID)
            .recording_id(format!("janus-sweep-{sweep_name}"))
            .save(&partial)
            .map_err(|e| fail(&e))?;
        stream.set_log_time_enabled(false);
        let views = schema::SERIES
            .iter()
            .map(|q| TimeSeriesView::new(q.name).with_contents([format!("plots/{}/**", q.name)]).into());
        Blueprint::new(Grid::new(views))
            .send(&stream, BlueprintActivation::default())
            .map_err(|e| fail(&e))?;
        Ok(SweepRecorder { stream, path: path.to_path_buf(), partial, send_error: Mutex::new(None) })
    }

    /// Sends one finished member: its models' trajectories, its parameters and its verdict.
    pub fn member(&self, index: usize, parameters: &[(String, f64)], result: &ScenarioResult) {
        let sent = (|| {
            for run in &result.runs {
                if let Some(t) = &run.trajectory {
                    send_series(&self.stream, t.samples(), |q| format!("plots/{q}/{}/{index}", run.model))?;
                }
            }
            let mut text: String = parameters.iter().map(|(p, v)| format!("{p} = {v}\n")).collect();
            text += &format!("verdict: {:?}\n", result.verdict);
            self.stream.log_static(format!("members/{index}"), &TextDocument::new(text))
        })();
        if let Err(e) = sent {
            self.send_error
                .lock()
                .expect("no panics while holding it")
                .get_or_insert(format!("member {index}: {e}"));
        }
    }

    /// Flushes and closes the file; on failure nothing is left at the path or beside it.
    pub fn close(self) -> Result<(), RecordingError> {
        let fail = |message: String| RecordingError::Write { path: self.path.display().to_string(), message };
        let closed = match self.send_error.lock().expect("no panics while holding it").take() {
            Some(message) => Err(fail(message)),
            None => self.stream.flush_blocking().map_err(|e| fail(e.to_string())),
        };
        let SweepRecorder { stream, path, partial, .. } = self;
        drop(stream); // writes the footer
        let closed = closed.and_then(|()| {
            std::fs::rename(&partial, &path).map_err(|e| RecordingError::Write {
                path: path.display().to_string(),
                message: e.to_string(),
            })
        });
        if closed.is_err() {
            let _ = std::fs::remove_file(&partial);
        }
        closed
    }
}
