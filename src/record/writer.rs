use super::schema::{self, Recorded, RecordedModel, Series};
use crate::compare::ScenarioResult;
use crate::observe::{Observe, RigFrame};
use crate::outcome::ModelId;
use crate::scenario::{LoadedScenario, Scenario};
use crate::trajectory::{ModelRun, Sample};
use re_sdk::blueprint::{
    Blueprint, BlueprintActivation, Grid, Horizontal, Spatial3DView, TextDocumentView, TimePanel,
    TimeSeriesView, Vertical,
};
use re_sdk::log::TimeColumn;
use re_sdk::{RecordingStream, RecordingStreamBuilder, RecordingStreamResult};
use re_sdk_types::archetypes::{Boxes3D, LineStrips3D, Scalars, SeriesLines, TextDocument};
use re_sdk_types::components::Color;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    #[error("{path}: cannot write the recording: {message} (nothing was left at that path; check the disk and the directory's permissions, then run again)")]
    Write { path: String, message: String },
    #[error("cannot reach or start a Rerun viewer: {message} (--view spawns `rerun` from PATH, or streams to one already listening on port 9876: install it with `pip install rerun-sdk==0.36.3` or `cargo install rerun-cli --version 0.36.3`, or record to a file with --rrd)")]
    Viewer { message: String },
}

/// A recording file written under `<path>.partial` and renamed to `path` once whole; on failure
/// nothing is left at either name.
pub(super) struct PartialFile {
    path: PathBuf,
    partial: PathBuf,
}

impl PartialFile {
    /// The stream writing to `path`'s partial file.
    pub(super) fn save(
        builder: RecordingStreamBuilder,
        path: &Path,
    ) -> Result<(RecordingStream, PartialFile), RecordingError> {
        let file = PartialFile { path: path.to_path_buf(), partial: path.with_extension("rrd.partial") };
        let stream = builder.save(&file.partial).map_err(|e| file.error(&e))?;
        Ok((stream, file))
    }

    pub(super) fn error(&self, e: &dyn std::fmt::Display) -> RecordingError {
        RecordingError::Write { path: self.path.display().to_string(), message: e.to_string() }
    }

    /// Flushes and closes `stream` (which writes the footer) and renames the file into place;
    /// on any failure the file is removed.
    pub(super) fn finish(self, stream: RecordingStream) -> Result<(), RecordingError> {
        if let Err(e) = stream.flush_blocking() {
            let error = self.error(&e);
            return Err(self.abandon(stream, error));
        }
        drop(stream);
        std::fs::rename(&self.partial, &self.path).map_err(|e| {
            let _ = std::fs::remove_file(&self.partial);
            self.error(&e)
        })
    }

    /// Closes `stream` and removes the file, returning `error` (why it was abandoned).
    pub(super) fn abandon(self, stream: RecordingStream, error: RecordingError) -> RecordingError {
        drop(stream);
        let _ = std::fs::remove_file(&self.partial);
        error
    }
}

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Sink {
    /// A `.rrd` file, written under `<path>.partial` and renamed when complete.
    File(PathBuf),
    /// A Rerun viewer, live: a running one on the default port, else one spawned from PATH.
    Viewer,
}

/// Where the recording of `scenario_name` goes: `base` itself when one scenario is recorded,
/// otherwise `<stem>-<scenario name>.rrd` beside it (`out.rrd` -> `out-table1.rrd`).
pub fn recording_path(base: &Path, scenario_name: &str, several: bool) -> PathBuf {
    if !several {
        return base.to_path_buf();
    }
    let stem = base.file_stem().map_or("janus".into(), |s| s.to_string_lossy().into_owned());
    base.with_file_name(format!("{stem}-{scenario_name}.rrd"))
}

/// Block a blue, block b orange, the rest grey.
const RGB_A: [u8; 3] = [66, 133, 244];
const RGB_B: [u8; 3] = [244, 160, 0];
/// Blocks after the pair's two colours.
const RGB_MORE: [[u8; 3]; 6] =
    [[52, 168, 83], [234, 67, 53], [171, 71, 188], [0, 172, 193], [255, 112, 67], [124, 179, 66]];

/// Block `i`'s colour: the pair's a and b, then a palette.
fn block_rgb(i: usize) -> [u8; 3] {
    match i {
        0 => RGB_A,
        1 => RGB_B,
        _ => RGB_MORE[(i - 2) % RGB_MORE.len()],
    }
}
const RGB_RIG: [u8; 3] = [150, 150, 150];

/// A model's line width in an N-block recording's plots: the map widest, so that the engine's
/// lines drawn over it leave it visible where they agree.
fn line_width(model: ModelId) -> f32 {
    match model {
        ModelId::Map => 4.0,
        ModelId::ClosedForm => 3.0,
        ModelId::Rapier => 2.0,
        ModelId::RapierF32 => 1.0,
        #[cfg(feature = "avian")]
        ModelId::Avian => 1.5,
        #[cfg(feature = "mujoco")]
        ModelId::Mujoco => 2.0,
        ModelId::External(_) => 1.5,
    }
}

fn color([r, g, b]: [u8; 3]) -> Color {
    Color::from_rgb(r, g, b)
}

/// Records one scenario's runs as they finish (an observer), then its verdict ([`Recorder::close`]).
/// The file is written under `<path>.partial` and renamed when complete; on any write error the
/// partial file is removed and the error returned, never dropped.
pub struct Recorder {
    stream: RecordingStream,
    /// The file; `None` when streaming to a viewer.
    file: Option<PartialFile>,
    frames: Vec<(u64, RigFrame)>,
    /// The scenario's plotted series (`schema::series`).
    series: Vec<Series>,
    /// Rig models drawn so far (each one's drawing is offset from the last).
    rigs_drawn: u32,
    watch_marks: Vec<u64>,
    recorded: Recorded,
    /// The first error met while sending a model's plots, reported by `close`.
    send_error: Option<String>,
}

impl Recorder {
    pub fn create(sink: &Sink, scenario: &LoadedScenario) -> Result<Recorder, RecordingError> {
        let builder = RecordingStreamBuilder::new(schema::APPLICATION_ID)
            .recording_id(format!("janus-{}", scenario.scenario.name));
        let (stream, file) = match sink {
            Sink::File(path) => {
                PartialFile::save(builder, path).map(|(stream, file)| (stream, Some(file)))?
            }
            Sink::Viewer => {
                (builder.spawn().map_err(|e| RecordingError::Viewer { message: e.to_string() })?, None)
            }
        };
        let series = schema::series(scenario.scenario.block_names().as_deref());
        let started = (|| {
            stream.set_log_time_enabled(false);
            layout_views(&series).send(&stream, BlueprintActivation::default())?;
            let text = scenario_ron(&scenario.scenario);
            stream.log_static(schema::SCENARIO, &TextDocument::new(text))
        })();
        if let Err(e) = started {
            return Err(match file {
                Some(file) => {
                    let error = file.error(&e);
                    file.abandon(stream, error)
                }
                None => RecordingError::Viewer { message: e.to_string() },
            });
        }
        Ok(Recorder {
            stream,
            file,
            frames: Vec::new(),
            series,
            rigs_drawn: 0,
            watch_marks: Vec::new(),
            recorded: Recorded::new(&scenario.origin),
            send_error: None,
        })
    }

    /// Logs the verdict, the checks and what replay needs, and closes the file. On failure
    /// nothing is left at the path or beside it.
    pub fn close(mut self, result: &ScenarioResult, table: &str) -> Result<(), RecordingError> {
        let written = self.write_verdict(result, table);
        let Recorder { stream, file, .. } = self;
        match (file, written) {
            (Some(file), Ok(())) => file.finish(stream),
            (Some(file), Err(message)) => {
                let error = file.error(&message);
                Err(file.abandon(stream, error))
            }
            (None, Ok(())) => {
                stream.flush_blocking().map_err(|e| RecordingError::Viewer { message: e.to_string() })
            }
            (None, Err(message)) => Err(RecordingError::Viewer { message }),
        }
    }

    fn write_verdict(&mut self, result: &ScenarioResult, table: &str) -> Result<(), String> {
        if let Some(message) = self.send_error.take() {
            return Err(message);
        }
        self.recorded.failure = result.failure.clone();
        self.recorded.stopped = result.verdict == crate::compare::Verdict::Interrupted;
        let recorded = ron::ser::to_string_pretty(&self.recorded, ron::ser::PrettyConfig::default())
            .map_err(|e| e.to_string())?;
        let log = |path: String, text: String| {
            self.stream.log_static(path, &TextDocument::new(text)).map_err(|e| e.to_string())
        };
        log(schema::RECORDED.to_string(), recorded)?;
        // As Markdown (see `verdict_markdown`): as plain text the viewer wrapped each row mid-way.
        let verdict = TextDocument::from_markdown(verdict_markdown(table));
        self.stream.log_static(schema::VERDICT_TABLE, &verdict).map_err(|e| e.to_string())?;
        for c in &result.checks {
            let text = format!(
                "{}\nexpected {}\nactual {}\ntolerance {}",
                if c.pass { "pass" } else { "FAIL" },
                c.expected,
                c.actual,
                c.tolerance
            );
            log(format!("{}/{}", schema::CHECKS, c.name), text)?;
        }
        Ok(())
    }

    /// The model's series; an N-block run's in its blocks' colours (as the rig draws them), each
    /// model's lines in its own width, so one view tells blocks by colour and models by width.
    fn send_plots(&self, model: ModelId, samples: &[Sample]) -> RecordingStreamResult<()> {
        send_series(&self.stream, &self.series, samples, |quantity| schema::series_path(quantity, model))?;
        if !self.series.iter().any(|s| s.name.contains('/')) {
            return Ok(());
        }
        for s in &self.series {
            let Some(block) = s.field.block() else { continue };
            let style =
                SeriesLines::new().with_colors([color(block_rgb(block))]).with_widths([line_width(model)]);
            self.stream.log_static(schema::series_path(&s.name, model), &style)?;
        }
        Ok(())
    }

    /// The rig frames of `model` under `rig/<model>/`; each rig model after the first is drawn
    /// 100 mm further along z, so that both precisions' rigs stand side by side.
    ///
    /// Along x, each block is drawn from its lateral spring's anchor and the slider from where
    /// its stroke began. The rig re-anchors the springs every stroke and the slider moves on by a
    /// stroke each time, so their absolute x drift apart by metres over a run. Drawn there, the
    /// viewer would frame the whole drift and show the rig as a speck.
    fn send_rig(&mut self, model: ModelId) -> RecordingStreamResult<()> {
        if self.frames.is_empty() {
            return Ok(());
        }
        let z_offset_mm = 100.0 * self.rigs_drawn as f64;
        self.rigs_drawn += 1;
        let root = format!("{}/{model}", schema::RIG);
        let rows = self.frames.len();
        let index = || {
            [
                TimeColumn::new_sequence(schema::CYCLE_TIMELINE, self.frames.iter().map(|(c, _)| *c as i64)),
                TimeColumn::new_sequence(
                    schema::LOG_CYCLE_TIMELINE,
                    self.frames.iter().map(|(c, _)| schema::log_cycle(*c)),
                ),
                TimeColumn::new_sequence(
                    schema::STEP_TIMELINE,
                    self.frames.iter().map(|(_, f)| f.step as i64),
                ),
            ]
        };
        let mm = |v: [f64; 3]| [v[0] as f32, v[1] as f32, (v[2] + z_offset_mm) as f32];
        // A watched stroke's frames are consecutive and share its cycle.
        let stroke_starts: Vec<f64> = self
            .frames
            .iter()
            .scan(None, |start: &mut Option<(u64, f64)>, (cycle, f)| {
                if start.is_none_or(|(c, _)| c != *cycle) {
                    *start = Some((*cycle, f.slider_x_mm));
                }
                *start
            })
            .map(|(_, x)| x)
            .collect();
        let (mut centers, mut halves, mut strips) = (Vec::new(), Vec::new(), Vec::new());
        let mut platens = Vec::new();
        let blocks = self.frames[0].1.blocks.len();
        let chained = self.frames[0].1.chained;
        for (_, f) in &self.frames {
            let mut blocks_x_sum = 0.0;
            let mut mids = Vec::with_capacity(blocks);
            for b in &f.blocks {
                let [x, y, z] = b.top_mm;
                let x = x - b.anchor_x_mm;
                blocks_x_sum += x;
                centers.push(mm([x, y - 0.5 * b.height_mm, z]));
                halves.push([b.half_side_mm, 0.5 * b.height_mm, b.half_side_mm].map(|v| v as f32));
                // Normal spring: block top to where it meets the (tilted) platen; lateral spring:
                // anchor to block side.
                let platen_y = f.platen_y_mm - z * f.platen_tilt_rad.sin();
                strips.push(vec![mm([x, y, z]), mm([x, platen_y, z])]);
                let mid = y - 0.5 * b.height_mm;
                strips.push(vec![mm([-40.0, mid, z]), mm([x - b.half_side_mm, mid, z])]);
                mids.push(mm([x, mid, z]));
            }
            // Chain springs between neighbours, at mid height.
            if chained {
                strips.extend(mids.windows(2).map(|w| w.to_vec()));
            }
            let mean_x = blocks_x_sum / blocks as f64;
            platens.push(mm([mean_x, f.platen_y_mm + 2.0, 0.0]));
        }
        let sliders: Vec<[f32; 3]> = self
            .frames
            .iter()
            .zip(&stroke_starts)
            .map(|((_, f), start)| mm([f.slider_x_mm - start, -2.5, 0.0]))
            .collect();
        let block_colors: Vec<Color> = (0..blocks).map(|i| color(block_rgb(i))).collect();
        let mut row_strip_colors: Vec<Color> = block_colors.iter().flat_map(|&c| [c, c]).collect();
        let chain_springs = if chained { blocks - 1 } else { 0 };
        row_strip_colors.extend(std::iter::repeat_n(color(RGB_RIG), chain_springs));
        let strips_per_row = row_strip_colors.len();
        let colors: Vec<Color> = (0..rows).flat_map(|_| block_colors.iter().copied()).collect();
        let strip_colors: Vec<Color> = (0..rows).flat_map(|_| row_strip_colors.iter().copied()).collect();
        self.stream.send_columns(
            format!("{root}/blocks"),
            index(),
            Boxes3D::from_centers_and_half_sizes(centers, halves)
                .with_colors(colors)
                .columns(std::iter::repeat_n(blocks, rows))?,
        )?;
        self.stream.send_columns(
            format!("{root}/springs"),
            index(),
            LineStrips3D::new(strips)
                .with_colors(strip_colors)
                .columns(std::iter::repeat_n(strips_per_row, rows))?,
        )?;
        // The platen and a stretch of the slider: one grey box each.
        let grey_boxes = |name: &str, half_size: [f32; 3], centers: Vec<[f32; 3]>| {
            self.stream.send_columns(
                format!("{root}/{name}"),
                index(),
                Boxes3D::from_centers_and_half_sizes(centers, vec![half_size; rows])
                    .with_colors(vec![color(RGB_RIG); rows])
                    .columns_of_unit_batches()?,
            )
        };
        // The platen reaches 5 mm past the outermost block (30 mm for the pair).
        let first = &self.frames[0].1;
        let reach = first.blocks.iter().map(|b| b.top_mm[2].abs() + b.half_side_mm).fold(0.0, f64::max) + 5.0;
        grey_boxes("platen", [20.0, 2.0, reach as f32], platens)?;
        grey_boxes("slider", [60.0, 2.5, 40.0], sliders)
    }
}

impl Observe for Recorder {
    fn init(&mut self, _model: ModelId, scenario: &Scenario) {
        self.frames.clear();
        // Watch the first stroke, the first ones past 10 % and 50 % of the run, and the last.
        let cycles = scenario.cycles.count();
        self.watch_marks = vec![0, cycles / 10, cycles / 2, cycles];
    }

    fn watch_stroke(&mut self, _model: ModelId, cycle: u64, _total_cycles: u64) -> bool {
        let due = self.watch_marks.first().is_some_and(|&mark| cycle >= mark);
        if due {
            self.watch_marks.retain(|&mark| mark > cycle);
        }
        due
    }

    /// Live (to a viewer), each sample is sent as it arrives; `finish` then sends the whole
    /// trajectory as for a file.
    fn sample(&mut self, model: ModelId, sample: &Sample) {
        if self.file.is_some() || self.send_error.is_some() {
            return;
        }
        self.stream.set_time_sequence(schema::CYCLE_TIMELINE, sample.cycle as i64);
        self.stream.set_time_sequence(schema::LOG_CYCLE_TIMELINE, schema::log_cycle(sample.cycle));
        for q in &self.series {
            if let Err(e) =
                self.stream.log(schema::series_path(&q.name, model), &Scalars::single(q.field.get(sample)))
            {
                self.send_error = Some(format!("{model} plots: {e}"));
                return;
            }
        }
    }

    fn rig_frame(&mut self, _model: ModelId, cycle: u64, frame: &RigFrame) {
        self.frames.push((cycle, frame.clone()));
    }

    fn finish(&mut self, run: &ModelRun) {
        let sent = match &run.trajectory {
            Some(t) => self.send_plots(run.model, t.samples()).and_then(|()| self.send_rig(run.model)),
            None => Ok(()),
        };
        if let (Err(e), None) = (sent, &self.send_error) {
            self.send_error = Some(format!("{} plots: {e}", run.model));
        }
        self.recorded.models.push(RecordedModel::of(run));
        self.frames.clear();
    }
}

/// The verdict table as the stock viewer shows it whole: a one-column Markdown table whose header
/// is the table's first line and each row one further line as inline code. Table cells do not
/// wrap (a code block does), inline code is monospace and keeps its spaces, so the columns line
/// up; a wide table scrolls sideways. Blank lines are left out; `|` is escaped.
pub fn verdict_markdown(table: &str) -> String {
    let mut lines = table.lines().filter(|l| !l.trim().is_empty()).map(|l| l.replace('|', "\\|"));
    let mut out = format!("| {} |\n|:--|\n", lines.next().unwrap_or_default());
    for line in lines {
        out += &format!("| `{line}` |\n");
    }
    out
}

/// The viewer layout: the rig in 3D and the verdict on the left; one time-series view per
/// quantity on the right, each showing every model's (and every block's) series of it overlaid.
fn layout_views(series: &[Series]) -> Blueprint {
    let plots = plot_views(series);
    let left = Vertical::new([
        Spatial3DView::new("rig").with_origin(schema::RIG).into(),
        TextDocumentView::new("verdict").with_origin(schema::VERDICT_TABLE).into(),
    ]);
    // The left column a little wider than the plots' grid: the verdict's rows are ~110 characters.
    Blueprint::new(Horizontal::new([left.into(), Grid::new(plots).into()]).with_column_shares([1.1, 1.0]))
        .with_time_panel(first_look_time_panel())
}

/// The time panel a recording opens with: the log-cycle timeline, on which every time-series view
/// shows the whole run (see [`schema::LOG_CYCLE_TICKS_PER_DECADE`]; on `cycle` the stock viewer
/// shows only the 2000 cycles around the time cursor), with the cursor following the data to its
/// end, so the rig is drawn as the run left it.
pub(super) fn first_look_time_panel() -> TimePanel {
    TimePanel::new()
        .with_timeline(schema::LOG_CYCLE_TIMELINE)
        .with_play_state(re_sdk::blueprint::components::PlayState::Following)
}

/// One time-series view per view of `series` ([`Series::view`]), showing everything under it.
pub(super) fn plot_views<'a>(
    series: impl IntoIterator<Item = &'a Series>,
) -> Vec<re_sdk::blueprint::ContainerLike> {
    schema::views(series)
        .into_iter()
        .map(|view| TimeSeriesView::new(view.clone()).with_contents([format!("plots/{view}/**")]).into())
        .collect()
}

/// Every one of `series` over `samples`, as one column each at `path(series name)`, on the
/// cycle and log-cycle timelines.
pub(super) fn send_series(
    stream: &RecordingStream,
    series: &[Series],
    samples: &[Sample],
    path: impl Fn(&str) -> String,
) -> RecordingStreamResult<()> {
    let cycles: Vec<i64> = samples.iter().map(|s| s.cycle as i64).collect();
    let log_cycles: Vec<i64> = samples.iter().map(|s| schema::log_cycle(s.cycle)).collect();
    for q in series {
        let values: Vec<f64> = samples.iter().map(|s| q.field.get(s)).collect();
        stream.send_columns(
            path(&q.name),
            [
                TimeColumn::new_sequence(schema::CYCLE_TIMELINE, cycles.clone()),
                TimeColumn::new_sequence(schema::LOG_CYCLE_TIMELINE, log_cycles.clone()),
            ],
            Scalars::new(values).columns_of_unit_batches()?,
        )?;
    }
    Ok(())
}

/// The scenario as RON that `Scenario::from_ron` reads back to the same value.
pub(super) fn scenario_ron(s: &Scenario) -> String {
    crate::scenario::ron_options()
        .to_string_pretty(s, ron::ser::PrettyConfig::default().struct_names(true))
        .expect("a scenario serialises")
}
