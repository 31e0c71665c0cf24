//! Output formats for validation results, one file per format behind [`Export`].

pub mod conformance;
pub mod json;
pub mod table;

use crate::compare::ScenarioResult;
use std::io::{self, Write};
use std::path::Path;

pub trait Export {
    fn export(&self, results: &[ScenarioResult], out: &mut dyn Write) -> io::Result<()>;
}

/// Writes the export to `path` through a temporary file beside it and a rename, so a reader
/// never sees a half-written report, and a failed run leaves any earlier report untouched.
pub fn write_file(path: &Path, format: &dyn Export, results: &[ScenarioResult]) -> io::Result<()> {
    write_atomically(path, |out| format.export(results, out))
}

/// Writes `path` through a temporary file beside it and a rename: readers see the old file or the
/// whole new one, and a failure leaves no file behind (the temporary file is removed).
pub fn write_atomically(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    write(&mut tmp)?;
    tmp.as_file_mut().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}
