//! A sweep's recording (`janus sweep --rrd`): every member's trajectories in one Rerun file, at
//! `plots/<series>/<model>/<member index>` (`schema::series`: the pair's, or per block) so that
//! one view per quantity overlays all members,
//! and each member's parameters and verdict as a text document at `members/<index>`. Members are
//! sent as they finish (from any worker thread) and dropped, so memory stays flat.

use super::schema;
use super::writer::{
    first_look_time_panel, plot_views, send_layout, send_series, view_path, PartialFile, RecordingError,
};
use crate::compare::ScenarioResult;
use crate::scenario::Scenario;
use re_sdk::blueprint::{Blueprint, Grid};
use re_sdk::{RecordingStream, RecordingStreamBuilder};
use re_sdk_types::archetypes::TextDocument;
use std::path::Path;
use std::sync::Mutex;

pub struct SweepRecorder {
    stream: RecordingStream,
    file: PartialFile,
    /// The first error met while sending a member, reported by `close`.
    send_error: Mutex<Option<String>>,
}

impl SweepRecorder {
    /// A recording of the sweep whose members are `members`: one view per quantity any of them
    /// plots.
    pub fn create<'a>(
        path: &Path,
        sweep_name: &str,
        members: impl IntoIterator<Item = &'a Scenario>,
    ) -> Result<SweepRecorder, RecordingError> {
        let builder = RecordingStreamBuilder::new(schema::APPLICATION_ID)
            .recording_id(format!("janus-sweep-{sweep_name}"));
        let (stream, file) = PartialFile::save(builder, path)?;
        stream.set_log_time_enabled(false);
        let series: Vec<schema::Series> =
            members.into_iter().flat_map(|m| schema::series(m.block_names().as_deref())).collect();
        // A view per quantity, each member's line in the viewer's own colour for it (members,
        // not models, are what a sweep's plots tell apart: a sweep runs the map), and no legend:
        // it listed every member and covered the plot. Hovering a line names its member.
        let views = plot_views(&series);
        let legends_off: Vec<_> = views.iter().filter_map(view_path).collect();
        let layout = Blueprint::new(Grid::new(views)).with_time_panel(first_look_time_panel());
        if let Err(e) = send_layout(&stream, &layout, &legends_off) {
            let error = file.error(&e);
            return Err(file.abandon(stream, error));
        }
        Ok(SweepRecorder { stream, file, send_error: Mutex::new(None) })
    }

    /// Sends one finished member: its models' trajectories, its parameters and its verdict.
    pub fn member(&self, index: usize, parameters: &[(String, f64)], result: &ScenarioResult) {
        let sent = (|| {
            for run in &result.runs {
                if let Some(t) = &run.trajectory {
                    let series = schema::series(t.block_names.as_deref());
                    send_series(&self.stream, &series, t.samples(), |q| {
                        format!("plots/{q}/{}/{index}", run.model)
                    })?;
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
        let SweepRecorder { stream, file, send_error } = self;
        match send_error.into_inner().expect("no panics while holding it") {
            Some(message) => {
                let error = file.error(&message);
                Err(file.abandon(stream, error))
            }
            None => file.finish(stream),
        }
    }
}
