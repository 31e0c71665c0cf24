use super::schema::{self, Recorded, RecordedModel, Series};
use crate::compare::ScenarioResult;
use crate::observe::{Observe, RigFrame};
use crate::outcome::ModelId;
use crate::scenario::{LoadedScenario, Scenario};
use crate::trajectory::{ModelRun, Sample};
use re_sdk::blueprint::components::PanelState;
use re_sdk::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel,
    Spatial2DView, Spatial3DView, Tabs, TextDocumentView, TimePanel, TimeSeriesView, Vertical,
};
use re_sdk::log::{LogMsg, TimeColumn};
use re_sdk::{EntityPath, RecordingStream, RecordingStreamBuilder, RecordingStreamResult};
use re_sdk_types::archetypes::{Boxes3D, LineStrips3D, Points2D, Scalars, SeriesLines, TextDocument};
use re_sdk_types::blueprint::archetypes::PlotLegend;
use re_sdk_types::components::{Color, Visible};
use re_sdk_types::datatypes::Bool;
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

/// A model's line width in the plots: the map's widest, so that the engines' lines drawn over it
/// leave it visible where they agree.
fn line_width(model: ModelId) -> f32 {
    match model {
        ModelId::Map => 5.0,
        _ => 2.0,
    }
}

/// A model's plotted lines: its colour ([`ModelId::rgb`]) and width ([`line_width`]).
fn series_style(model: ModelId) -> SeriesLines {
    SeriesLines::new().with_colors([color(model.rgb())]).with_widths([line_width(model)])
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
    /// Starts the recording of `scenario` as run by `models` (its layout and colour key name them).
    pub fn create(
        sink: &Sink,
        scenario: &LoadedScenario,
        models: &[ModelId],
    ) -> Result<Recorder, RecordingError> {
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
            let (layout, time_series) = layout_views(&series, models);
            send_layout(&stream, &layout, &time_series)?;
            send_model_key(&stream, models)?;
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

    /// The model's series, each in the model's colour ([`ModelId::rgb`], the same in every view
    /// and on the conformance page) and width: the map's wide under the engines', which lie on it
    /// where they agree.
    fn send_plots(&self, model: ModelId, samples: &[Sample]) -> RecordingStreamResult<()> {
        send_series(&self.stream, &self.series, samples, |quantity| schema::series_path(quantity, model))?;
        for s in &self.series {
            self.stream.log_static(schema::series_path(&s.name, model), &series_style(model))?;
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

/// The viewer layout, legible with any number of models (issue 32). On the left the rig in 3D,
/// one tab per engine that draws one (the rigs stand 100 mm apart, so side by side eight would
/// each be a speck), the verdict, and the models' colour key. On the right one time-series view
/// per plotted series, every model's line in that model's colour in every view (the map's wide,
/// under the engines'), no legend over the data: for N blocks one tab per quantity, each a grid
/// of per-block views. Returns the layout and the time-series views, whose legends
/// [`send_layout`] hides.
fn layout_views(series: &[Series], models: &[ModelId]) -> (Blueprint, Vec<EntityPath>) {
    let rigs: Vec<ContainerLike> = models
        .iter()
        .filter(|m| !matches!(m, ModelId::Map | ModelId::ClosedForm))
        .map(|m| Spatial3DView::new(format!("rig: {m}")).with_origin(format!("{}/{m}", schema::RIG)).into())
        .collect();
    let rig: ContainerLike = match rigs.len() {
        0 => Spatial3DView::new("rig").with_origin(schema::RIG).into(),
        _ => Tabs::new(rigs).into(),
    };
    let left = Vertical::new([
        rig,
        TextDocumentView::new("verdict").with_origin(schema::VERDICT_TABLE).into(),
        Spatial2DView::new("models").with_origin(schema::MODEL_KEY).into(),
    ])
    .with_row_shares([1.0, 1.0, 0.35]);
    let mut time_series = Vec::new();
    let mut view = |s: &Series| -> ContainerLike {
        let view: ContainerLike = TimeSeriesView::new(s.name.replace('/', " "))
            .with_contents([format!("plots/{}/**", s.name)])
            .into();
        time_series.extend(view_path(&view));
        view
    };
    let per_block = series.iter().any(|s| s.name.contains('/'));
    let plots: ContainerLike = if per_block {
        let quantities = schema::views(series);
        Tabs::new(quantities.iter().map(|q| {
            let of_q: Vec<ContainerLike> = series.iter().filter(|s| s.view() == q).map(&mut view).collect();
            match <[ContainerLike; 1]>::try_from(of_q) {
                Ok([one]) => one,
                Err(many) => Grid::new(many).with_name(q.clone()).into(),
            }
        }))
        .into()
    } else {
        Grid::new(series.iter().map(&mut view).collect::<Vec<_>>()).into()
    };
    // The left column a little wider than the plots' grid: the verdict's rows are ~110 characters.
    // The side panels collapsed (each a click away): the views get the window.
    let layout = Blueprint::new(Horizontal::new([left.into(), plots]).with_column_shares([1.1, 1.0]))
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
        .with_time_panel(first_look_time_panel());
    (layout, time_series)
}

/// The blueprint path of a view (`view/<id>`, where its properties go); `None` for a container.
pub(super) fn view_path(view: &ContainerLike) -> Option<EntityPath> {
    match view {
        ContainerLike::View(v) => Some(v.blueprint_path()),
        _ => None,
    }
}

/// Sends `layout` to `stream` as one blueprint, with the legend of each view in `legends_off`
/// hidden. The SDK (re_sdk 0.36.3) sets no time-series view property (`View::add_property` is
/// crate-private), so the layout is written to a scratch stream in memory, and a `PlotLegend`
/// per view is logged into the same blueprint store, at the path the viewer reads a view's
/// property from (`view/<id>/PlotLegend`); both go out as one blueprint, activated once whole.
pub(super) fn send_layout(
    stream: &RecordingStream,
    layout: &Blueprint,
    legends_off: &[EntityPath],
) -> RecordingStreamResult<()> {
    let (scratch, storage) = RecordingStreamBuilder::new(schema::APPLICATION_ID).memory()?;
    layout.send(&scratch, BlueprintActivation::default())?;
    let mut messages = storage.take();
    let Some(activation) = messages.iter().find_map(|m| match m {
        LogMsg::BlueprintActivationCommand(c) => Some(c.clone()),
        _ => None,
    }) else {
        return Ok(());
    };
    messages.retain(|m| {
        !matches!(m, LogMsg::BlueprintActivationCommand(_)) && *m.store_id() == activation.blueprint_id
    });
    let (properties, property_storage) = RecordingStreamBuilder::new(schema::APPLICATION_ID)
        .recording_id(activation.blueprint_id.recording_id().clone())
        .blueprint()
        .memory()?;
    properties.set_time_sequence("blueprint", 0);
    let hidden = PlotLegend::new().with_visible(Visible(Bool(false)));
    for view in legends_off {
        properties.log(format!("{view}/PlotLegend"), &hidden)?;
    }
    messages.extend(property_storage.take().into_iter().filter(|m| matches!(m, LogMsg::ArrowMsg(..))));
    stream.send_blueprint(messages, activation);
    Ok(())
}

/// Models per row of the colour key.
const KEY_COLUMNS: usize = 4;

/// The models' colour key ([`schema::MODEL_KEY`]): a dot per model in its colour, labelled with
/// its name, [`KEY_COLUMNS`] to a row (a column wide enough for the longest shipped name).
fn send_model_key(stream: &RecordingStream, models: &[ModelId]) -> RecordingStreamResult<()> {
    let positions =
        (0..models.len()).map(|k| ((k % KEY_COLUMNS) as f32 * 160.0, (k / KEY_COLUMNS) as f32 * 40.0));
    let key = Points2D::new(positions)
        .with_colors(models.iter().map(|m| color(m.rgb())))
        .with_labels(models.iter().map(|m| m.name()))
        .with_radii([8.0])
        .with_show_labels(true);
    stream.log_static(schema::MODEL_KEY, &key)
}

/// The time panel a recording opens with: the log-cycle timeline, on which every time-series view
/// shows the whole run (see [`schema::LOG_CYCLE_TICKS_PER_DECADE`]; on `cycle` the stock viewer
/// shows only the 2000 cycles around the time cursor), with the cursor following the data to its
/// end, so the rig is drawn as the run left it; collapsed to its controls, to leave the views room.
pub(super) fn first_look_time_panel() -> TimePanel {
    TimePanel::new()
        .with_state(PanelState::Collapsed)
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
