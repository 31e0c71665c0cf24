//! Sweep files: a base scenario and either a grid of parameter values or random samples.
//!
//! ```ron
//! Sweep(
//!     name: "regime_map",
//!     description: "Table 1 rig over mu_b x dmu",
//!     base: Scenario( /* the fields of a scenario file */ ),
//!     grid: [
//!         Axis(parameter: "b.friction", values: Range(from: 0.15, to: 0.95, steps: 81)),
//!         Axis(parameter: "friction_difference", values: List([0.01, 0.05, 0.10])),
//!     ],
//! )
//! ```
//!
//! or `samples: Samples(count: 1000, seed: 1, vary: [Vary(parameter: "a.friction",
//! distribution: Normal(mean: 0.90, sd: 0.0045))])`. The grid is the product of its axes, the
//! first varying slowest; samples are drawn in member order from ChaCha8 seeded with `seed`, so a
//! seed gives the same members on every machine and in every shard.

use super::parameters::{self, PathError};
use crate::compare::tolerance;
use crate::scenario::{ron_error, ron_options, Cycles, Scenario, ScenarioError, Settle};
use rand_chacha::rand_core::SeedableRng;
use rand_distr::Distribution as _;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Sweep", deny_unknown_fields)]
pub struct SweepFile {
    /// Short identifier, `[A-Za-z0-9_.-]`; members are named `<name>-<index>`.
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub base: Scenario,
    #[serde(default)]
    pub grid: Option<Vec<Axis>>,
    #[serde(default)]
    pub samples: Option<Samples>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    pub parameter: String,
    pub values: Values,
}

/// An axis's values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Values {
    /// Linear, both ends included.
    Range {
        from: f64,
        to: f64,
        steps: usize,
    },
    /// Geometric, both ends included (both > 0).
    LogRange {
        from: f64,
        to: f64,
        steps: usize,
    },
    List(Vec<f64>),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Samples {
    pub count: usize,
    pub seed: u64,
    pub vary: Vec<Vary>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    pub parameter: String,
    pub distribution: Distribution,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Distribution {
    Normal {
        mean: f64,
        sd: f64,
    },
    Uniform {
        low: f64,
        high: f64,
    },
    /// ln(x) uniform on [ln low, ln high].
    LogUniform {
        low: f64,
        high: f64,
    },
}

/// One member of a sweep: its index, the values set on the base, and the resulting scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    pub index: usize,
    pub parameters: Vec<(String, f64)>,
    pub scenario: Scenario,
}

/// Why a sweep file cannot run. Each names the file; the rest of the message says where.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{origin}: cannot read the sweep file: {source} (check the path)")]
    Read { origin: String, source: std::io::Error },
    #[error("{origin}:{line}:{column}: {message}\n  (sweep files are RON: Sweep(name, description, base: Scenario(...), grid: [...] or samples: Samples(...)); see scenarios/regime_map.ron)")]
    Syntax { origin: String, line: usize, column: usize, message: String },
    #[error("{origin}:{line}: {message}")]
    Invalid { origin: String, line: usize, message: String },
    #[error("{origin}: member {index} ({parameters}) is not a valid scenario:\n{source}")]
    Member { origin: String, index: usize, parameters: String, source: ScenarioError },
}

/// A parsed sweep file with its members; nothing has run.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub file: SweepFile,
    pub origin: String,
    /// The parameter paths in column order.
    pub parameter_paths: Vec<String>,
    pub members: Vec<Member>,
}

impl Sweep {
    /// Parses a sweep, builds every member and validates each as a scenario.
    pub fn from_ron(text: &str, origin: &str) -> Result<Sweep, SweepError> {
        let file: SweepFile = ron_options().from_str(text).map_err(|e| {
            let (line, column, message) = ron_error(&e);
            SweepError::Syntax { origin: origin.into(), line, column, message }
        })?;
        Sweep::build(file, origin, text)
    }

    /// Builds and validates the members of a sweep defined in code (a figure's variant of a
    /// shipped sweep); errors name line 1 of `origin`.
    pub fn from_definition(file: SweepFile, origin: &str) -> Result<Sweep, SweepError> {
        Sweep::build(file, origin, "")
    }

    /// Every member built and validated; `text` is the file's, for the lines errors name.
    fn build(file: SweepFile, origin: &str, text: &str) -> Result<Sweep, SweepError> {
        let invalid = |needle: &str, message: String| SweepError::Invalid {
            origin: origin.into(),
            line: line_of(text, needle),
            message,
        };
        if file.name.is_empty()
            || !file.name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
        {
            return Err(invalid(
                "name",
                format!("name must be non-empty and use only A-Z a-z 0-9 _ - ., got {:?}", file.name),
            ));
        }
        let assignments = match (&file.grid, &file.samples) {
            (Some(axes), None) => grid(axes).map_err(|(needle, m)| invalid(&needle, m))?,
            (None, Some(samples)) => {
                sampled(samples, file.base.blocks.len()).map_err(|(needle, m)| invalid(&needle, m))?
            }
            _ => return Err(invalid("Sweep", "a sweep needs exactly one of `grid` and `samples`".into())),
        };
        // In member order and in draw order: `blocks[*]` of samples is one column per block.
        let parameter_paths: Vec<String> = match (&file.grid, assignments.first()) {
            (Some(axes), _) => axes.iter().map(|a| a.parameter.clone()).collect(),
            (None, Some(first)) => first.iter().map(|(p, _)| p.clone()).collect(),
            (None, None) => unreachable!("samples have count >= 1"),
        };
        let mut members = Vec::with_capacity(assignments.len());
        for (index, parameters) in assignments.into_iter().enumerate() {
            let scenario = parameters::apply(&file.base, &parameters).map_err(|e| {
                let path = match &e {
                    PathError::Unknown(p, _)
                    | PathError::NotWhole { path: p, .. }
                    | PathError::NotTilting { path: p } => p.clone(),
                };
                invalid(&format!("{path:?}"), format!("member {index}: {e}"))
            })?;
            let scenario = Scenario { name: format!("{}-{index}", file.name), ..scenario };
            let member_origin = format!("{origin} member {index}");
            let checked = scenario.checked(&member_origin).and_then(|s| tolerance::admit(s, &member_origin));
            let scenario = checked.map_err(|source| SweepError::Member {
                origin: origin.into(),
                index,
                parameters: describe(&parameters),
                source,
            })?;
            members.push(Member { index, parameters, scenario });
        }
        Ok(Sweep { file, origin: origin.into(), parameter_paths, members })
    }
}

impl Sweep {
    /// Every member runs with `cycles: Settle(max)` (`janus sweep --settle`), checked as a scenario
    /// field is.
    pub fn settle(&mut self, max: u64) -> Result<(), SweepError> {
        for member in &mut self.members {
            let scenario = Scenario { cycles: Cycles::Settle(Settle { max }), ..member.scenario.clone() };
            member.scenario =
                scenario.checked(&format!("{} with --settle", self.origin)).map_err(|source| {
                    SweepError::Member {
                        origin: self.origin.clone(),
                        index: member.index,
                        parameters: describe(&member.parameters),
                        source,
                    }
                })?;
        }
        Ok(())
    }
}

/// Reads and parses a sweep file.
pub fn load(path: &std::path::Path) -> Result<Sweep, SweepError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|source| SweepError::Read { origin: origin.clone(), source })?;
    Sweep::from_ron(&text, &origin)
}

/// `a.friction = 0.9, b.friction = 0.95`.
pub fn describe(parameters: &[(String, f64)]) -> String {
    parameters.iter().map(|(p, v)| format!("{p} = {v}")).collect::<Vec<_>>().join(", ")
}

/// The 1-based line of the first occurrence of `needle` in `text` (1 if absent).
fn line_of(text: &str, needle: &str) -> usize {
    text.find(needle).map_or(1, |at| text[..at].lines().count().max(1))
}

type Failure = (String, String);

fn axis_values(axis: &Axis) -> Result<Vec<f64>, Failure> {
    let here = |m: String| (format!("{:?}", axis.parameter), format!("axis {}: {m}", axis.parameter));
    let values = match axis.values {
        Values::Range { from, to, steps } | Values::LogRange { from, to, steps } if steps == 0 => {
            return Err(here(format!("steps must be >= 1, got 0 (from {from} to {to})")))
        }
        Values::Range { from, to, steps } => (0..steps)
            .map(|i| if steps == 1 { from } else { from + (to - from) * i as f64 / (steps - 1) as f64 })
            .collect(),
        Values::LogRange { from, to, steps } => {
            if !(from > 0.0 && to > 0.0) {
                return Err(here(format!("LogRange needs from > 0 and to > 0, got {from} and {to}")));
            }
            let ratio = (to / from).ln();
            (0..steps).map(|i| at_step(i, steps, from, to, |t| from * (ratio * t).exp())).collect()
        }
        Values::List(ref list) => list.clone(),
    };
    if values.is_empty() {
        return Err(here("the axis has no values".into()));
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(here(format!("values must be finite numbers, got {v}")));
    }
    Ok(values)
}

/// Value `i` of `steps` from `from` to `to` by `between` (t in [0, 1]), with both ends exact.
fn at_step(i: usize, steps: usize, from: f64, to: f64, between: impl Fn(f64) -> f64) -> f64 {
    match i {
        0 => from,
        _ if i + 1 == steps => to,
        _ => between(i as f64 / (steps - 1) as f64),
    }
}

/// The product of the axes, the first varying slowest.
fn grid(axes: &[Axis]) -> Result<Vec<Vec<(String, f64)>>, Failure> {
    if axes.is_empty() {
        return Err(("grid".into(), "the grid has no axes".into()));
    }
    let mut members: Vec<Vec<(String, f64)>> = vec![Vec::new()];
    for axis in axes {
        let values = axis_values(axis)?;
        members = members
            .into_iter()
            .flat_map(|m| {
                values.iter().map(move |&v| [m.clone(), vec![(axis.parameter.clone(), v)]].concat())
            })
            .collect();
    }
    Ok(members)
}

/// Draws one value of a parameter from the sweep's random stream.
type Draw = Box<dyn Fn(&mut rand_chacha::ChaCha8Rng) -> f64>;

/// The members' draws; `blocks[*].x` is drawn for each of the base's `blocks` blocks
/// independently, as `blocks[0].x`, `blocks[1].x`, ...
fn sampled(samples: &Samples, blocks: usize) -> Result<Vec<Vec<(String, f64)>>, Failure> {
    if samples.count == 0 || samples.vary.is_empty() {
        return Err(("samples".into(), "samples need count >= 1 and at least one Vary".into()));
    }
    let mut draws: Vec<(String, Draw)> = Vec::new();
    let each_block = |vary: &Vary| -> Vec<String> {
        match vary.parameter.split_once("[*]") {
            Some((list, rest)) => (0..blocks).map(|i| format!("{list}[{i}]{rest}")).collect(),
            None => vec![vary.parameter.clone()],
        }
    };
    for (vary, parameter) in samples.vary.iter().flat_map(|v| each_block(v).into_iter().map(move |p| (v, p)))
    {
        let here = |m: String| (format!("{:?}", vary.parameter), format!("{}: {m}", vary.parameter));
        let draw: Draw = match vary.distribution {
            Distribution::Normal { mean, sd } => {
                let normal = rand_distr::Normal::new(mean, sd)
                    .map_err(|e| here(format!("Normal(mean: {mean}, sd: {sd}): {e}")))?;
                Box::new(move |rng| normal.sample(rng))
            }
            Distribution::Uniform { low, high } => {
                if !(low.is_finite() && high.is_finite() && low < high) {
                    return Err(here(format!("Uniform needs finite low < high, got {low} and {high}")));
                }
                let uniform = rand_distr::Uniform::new(low, high).map_err(|e| here(e.to_string()))?;
                Box::new(move |rng| uniform.sample(rng))
            }
            Distribution::LogUniform { low, high } => {
                if !(low > 0.0 && high.is_finite() && low < high) {
                    return Err(here(format!("LogUniform needs 0 < low < high, got {low} and {high}")));
                }
                let uniform =
                    rand_distr::Uniform::new(low.ln(), high.ln()).map_err(|e| here(e.to_string()))?;
                Box::new(move |rng| uniform.sample(rng).exp())
            }
        };
        draws.push((parameter, draw));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(samples.seed);
    Ok((0..samples.count)
        .map(|_| draws.iter().map(|(p, draw)| (p.clone(), draw(&mut rng))).collect())
        .collect())
}
