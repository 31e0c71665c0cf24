//! Where external engines are found: each shipped adapter has a file of its own in
//! `adapters/registry/` (its engine's name is the file's stem: `mujoco-py-3.17.ron` is engine
//! `mujoco-py-3.17`), saying how to start it and how to install it; a user's own adapter comes
//! from `--engine NAME=COMMAND` ([`add_user_engine`]). The engine states its name and version in
//! the protocol's handshake, so no file repeats them.

use super::rig::ExternalEngine;
use crate::outcome::{invalid_name, ExternalName, ModelId};
use crate::scenario::{ron_error, ron_options};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// How long an adapter may leave a call unanswered before its run ends as a rig failure, unless
/// its file says otherwise: long enough for a Python engine's import and build (about 1 s here),
/// short enough that a hung adapter costs half a minute.
pub const DEFAULT_TIMEOUT_S: f64 = 30.0;

/// The scenario blocks an adapter can be sent in `build` (`process_model::rig::ProcessRig`).
pub const SETTINGS_BLOCKS: [&str; 3] = ["mujoco", "pybullet", "drake"];

/// One file of `adapters/registry/`.
#[derive(Debug, Deserialize)]
#[serde(rename = "Adapter", deny_unknown_fields)]
struct AdapterFile {
    /// What the engine is, for `--help` and tables.
    summary: String,
    /// The program and its arguments; relative paths are relative to the repository root.
    command: Vec<String>,
    /// The scenario block whose settings the adapter reads (`mujoco`), if any.
    #[serde(default)]
    settings_block: Option<String>,
    /// The command that installs the engine, shown when it is missing.
    #[serde(default)]
    install: Option<String>,
    /// Seconds a call may go unanswered ([`DEFAULT_TIMEOUT_S`] if absent).
    #[serde(default)]
    timeout_s: Option<f64>,
}

/// An engine janus can start: from a registry file or from `--engine`.
#[derive(Debug, Clone)]
pub struct Registered {
    pub name: ExternalName,
    pub summary: String,
    pub install: Option<String>,
    /// How to start it (command, settings block, timeout): the one engine, and so the one
    /// version cache, that every model of this name shares.
    engine: Arc<ExternalEngine>,
}

impl Registered {
    fn new(
        name: ExternalName,
        summary: String,
        command: Vec<String>,
        settings_block: Option<String>,
        install: Option<String>,
        timeout: Duration,
    ) -> Registered {
        let engine = Arc::new(ExternalEngine::new(name.as_str(), command, settings_block, timeout));
        Registered { name, summary, install, engine }
    }

    /// The command, settings block and timeout it runs with.
    pub fn adapter(&self) -> &ExternalEngine {
        &self.engine
    }

    pub fn id(&self) -> ModelId {
        ModelId::External(self.name)
    }

    pub fn engine(&self) -> Arc<ExternalEngine> {
        Arc::clone(&self.engine)
    }

    /// Why the adapter cannot start, if its program is missing: a path that does not exist, or a
    /// bare name not on PATH; with the install command when the file names one.
    pub fn not_installed(&self) -> Option<String> {
        let program = Path::new(&self.engine.command[0]);
        let found = if program.components().count() > 1 {
            program.exists()
        } else {
            std::env::var_os("PATH")
                .is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join(program).is_file()))
        };
        if found {
            return None;
        }
        let fix = match &self.install {
            Some(install) => format!("install it with `{install}`"),
            None => "install it, or fix the command".into(),
        };
        Some(format!(
            "engine {}: its adapter's program {} is missing: {fix}",
            self.name.as_str(),
            program.display()
        ))
    }
}

/// The repository root, where the registry's relative paths start.
fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The folder of shipped adapters' files.
pub fn registry_dir() -> PathBuf {
    root().join("adapters/registry")
}

/// An error in a registry file: which file, where, and why.
#[derive(Debug, thiserror::Error)]
#[error("{path}:{line}:{column}: {message}")]
pub struct RegistryError {
    pub path: String,
    pub line: usize,
    pub column: usize,
    pub message: String,
}

/// Every adapter in the registry folder, by name; an unreadable or malformed file is an error
/// that names it (a registry with a broken file must not silently lose an engine).
pub fn shipped() -> Result<Vec<Registered>, RegistryError> {
    static SHIPPED: Mutex<Option<Vec<Registered>>> = Mutex::new(None);
    let mut cached = SHIPPED.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(list) = cached.as_ref() {
        return Ok(list.clone());
    }
    let list = read_dir(&registry_dir())?;
    *cached = Some(list.clone());
    Ok(list)
}

fn read_dir(dir: &Path) -> Result<Vec<Registered>, RegistryError> {
    let whole_file = |path: &Path, message: String| RegistryError {
        path: path.display().to_string(),
        line: 1,
        column: 1,
        message,
    };
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(whole_file(dir, e.to_string())),
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|entry| Some(entry.ok()?.path()))
        .filter(|path| path.extension().is_some_and(|ext| ext == "ron"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|path| {
            read_file(path).map_err(|(line, column, message)| RegistryError {
                path: path.display().to_string(),
                line,
                column,
                message,
            })
        })
        .collect()
}

fn read_file(path: &Path) -> Result<Registered, (usize, usize, String)> {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
    if let Some(why) = invalid_name(stem) {
        return Err((1, 1, format!("the file's name is the engine's: {why}")));
    }
    let text = std::fs::read_to_string(path).map_err(|e| (1, 1, e.to_string()))?;
    let file: AdapterFile = ron_options().from_str(&text).map_err(|e| ron_error(&e))?;
    if file.command.is_empty() {
        return Err((1, 1, "command: empty; give the adapter's program and its arguments".into()));
    }
    if let Some(block) = file.settings_block.as_deref().filter(|b| !SETTINGS_BLOCKS.contains(b)) {
        return Err((1, 1, format!("settings_block: a scenario has no block {block:?}; the blocks an adapter can read: {SETTINGS_BLOCKS:?}")));
    }
    let timeout_s = file.timeout_s.unwrap_or(DEFAULT_TIMEOUT_S);
    if !(timeout_s > 0.0 && timeout_s.is_finite()) {
        return Err((1, 1, format!("timeout_s: {timeout_s} is not a positive number of seconds")));
    }
    if ModelId::ALL.iter().any(|id| id.name() == stem) {
        return Err((1, 1, format!("{stem} is a built-in model's name; name the file after its engine")));
    }
    let command = file.command.iter().map(|part| resolve(part)).collect();
    Ok(Registered::new(
        ExternalName::intern(stem),
        file.summary,
        command,
        file.settings_block,
        file.install,
        Duration::from_secs_f64(timeout_s),
    ))
}

/// A relative path (one with a `/`) from the repository root; a bare program name as it is.
fn resolve(part: &str) -> String {
    if part.contains('/') && Path::new(part).is_relative() {
        root().join(part).display().to_string()
    } else {
        part.to_string()
    }
}

static USER_ENGINES: Mutex<Vec<Registered>> = Mutex::new(Vec::new());

/// Registers `--engine NAME=COMMAND` (COMMAND: the program and its arguments, separated by spaces,
/// paths as given), ahead of a shipped adapter of the same name; returns its model id.
pub fn add_user_engine(spec: &str) -> Result<ModelId, String> {
    let (name, command) = spec.split_once('=').ok_or_else(|| {
        format!("--engine {spec:?}: write NAME=COMMAND, e.g. --engine mine='python3 my_adapter.py'")
    })?;
    if let Some(why) = invalid_name(name) {
        return Err(format!("--engine {spec:?}: {why}"));
    }
    if ModelId::ALL.iter().any(|id| id.name() == name) {
        return Err(format!(
            "--engine {spec:?}: {name} is a built-in model; give your engine a name of its own"
        ));
    }
    let command: Vec<String> = command.split_whitespace().map(String::from).collect();
    if command.is_empty() {
        return Err(format!("--engine {spec:?}: the command is empty"));
    }
    let registered = Registered::new(
        ExternalName::intern(name),
        format!("your adapter: {}", command.join(" ")),
        command,
        None,
        None,
        Duration::from_secs_f64(DEFAULT_TIMEOUT_S),
    );
    let id = registered.id();
    let mut user = USER_ENGINES.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    user.retain(|r| r.name != registered.name);
    user.push(registered);
    Ok(id)
}

/// Every external engine janus can name: the user's, then the shipped ones not shadowed by them.
pub fn all() -> Result<Vec<Registered>, RegistryError> {
    let mut list = USER_ENGINES.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).clone();
    for shipped in shipped()? {
        if !list.iter().any(|r| r.name == shipped.name) {
            list.push(shipped);
        }
    }
    Ok(list)
}

/// The engine registered as `name`, if any.
pub fn find(name: ExternalName) -> Result<Option<Registered>, RegistryError> {
    Ok(all()?.into_iter().find(|r| r.name == name))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) {
        std::fs::write(dir.join(name), text).unwrap();
    }

    #[test]
    fn the_shipped_registry_reads_and_names_its_engines_by_file() {
        let names: Vec<&str> = shipped().unwrap().iter().map(|r| r.name.as_str()).collect();
        assert!(names.contains(&"mujoco-py-3.17") && names.contains(&"mujoco-py-4.2"), "{names:?}");
        let r = shipped().unwrap().into_iter().find(|r| r.name.as_str() == "mujoco-py-3.17").unwrap();
        let adapter = r.adapter();
        assert!(
            Path::new(&adapter.command[0]).is_absolute(),
            "relative paths start at the root: {:?}",
            adapter.command
        );
        assert_eq!(adapter.settings_block.as_deref(), Some("mujoco"));
        assert_eq!(adapter.timeout, Duration::from_secs(30));
    }

    #[test]
    fn a_malformed_registry_file_is_an_error_naming_the_file_line_and_field() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "good.ron", "Adapter(summary: \"x\", command: [\"python3\", \"a.py\"])");
        write(dir.path(), "bad.ron", "Adapter(\n  summary: \"x\",\n  comand: [\"python3\"],\n)");
        let err = read_dir(dir.path()).unwrap_err();
        assert!(err.path.ends_with("bad.ron") && err.line == 3, "{err}");
        assert!(err.message.contains("comand"), "{err}");
        std::fs::remove_file(dir.path().join("bad.ron")).unwrap();
        write(
            dir.path(),
            "odd.ron",
            "Adapter(summary: \"x\", command: [\"python3\"], settings_block: \"bullet\")",
        );
        assert!(read_dir(dir.path()).unwrap_err().message.contains("no block \"bullet\""));
        std::fs::remove_file(dir.path().join("odd.ron")).unwrap();
        write(dir.path(), "rapier.ron", "Adapter(summary: \"x\", command: [\"python3\"])");
        assert!(read_dir(dir.path()).unwrap_err().message.contains("built-in"));
    }

    #[test]
    fn a_missing_program_says_how_to_install_it() {
        let dir = tempfile::tempdir().unwrap();
        write(
            dir.path(),
            "ghost.ron",
            "Adapter(summary: \"x\", command: [\"no/such/python\"], install: \"bash scripts/x.sh\")",
        );
        let ghost = &read_dir(dir.path()).unwrap()[0];
        let why = ghost.not_installed().expect("missing");
        assert!(why.contains("engine ghost") && why.contains("bash scripts/x.sh"), "{why}");
    }

    #[test]
    fn engine_specs_are_name_equals_command_and_refuse_built_in_names() {
        let id = add_user_engine("mine-1=python3 adapters/null_adapter.py").unwrap();
        assert_eq!(id.name(), "mine-1");
        let mine = all().unwrap().into_iter().find(|r| r.id() == id).unwrap();
        assert_eq!(mine.adapter().command, ["python3", "adapters/null_adapter.py"]);
        assert!(mine.not_installed().is_none(), "python3 is on PATH");
        assert!(add_user_engine("rapier=python3 x.py").unwrap_err().contains("built-in"));
        assert!(add_user_engine("python3 x.py").unwrap_err().contains("NAME=COMMAND"));
        assert!(add_user_engine("Mine=python3").unwrap_err().contains("'M'"));
    }
}
