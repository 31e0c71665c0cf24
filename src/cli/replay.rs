use super::{conclude, print_result};
use crate::record::replay::replay;
use std::path::{Path, PathBuf};

/// `janus replay`: every recording is read before anything is printed, so a damaged one stops
/// the run with status 2 and no report.
pub(super) fn run(paths: &[PathBuf], report_path: Option<&Path>) -> Result<u8, String> {
    let results =
        paths.iter().map(|p| replay(p)).collect::<Result<Vec<_>, _>>().map_err(|e| e.to_string())?;
    for result in &results {
        print_result(result)?;
    }
    conclude(&results, report_path)
}
