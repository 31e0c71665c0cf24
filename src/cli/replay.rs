use super::error::CliError;
use super::output::Stdout;
use super::{conclude, table_text};
use crate::record::replay::replay;
use std::path::{Path, PathBuf};

/// `janus replay`: every recording is read before anything is printed, so a damaged one stops
/// the run with status 2 and no report.
pub(super) fn run(paths: &[PathBuf], report_path: Option<&Path>) -> Result<u8, CliError> {
    let results = paths.iter().map(|p| replay(p)).collect::<Result<Vec<_>, _>>()?;
    let mut out = Stdout::default();
    for result in &results {
        out.print(&table_text(result));
    }
    Ok(conclude(&results, report_path, Vec::new(), &[], &mut out))
}
