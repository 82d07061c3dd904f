//! The directory a walk writes: `summary.json`, `log.csv`, `steps.csv`, `fig7.png`,
//! `fig8.png`, `fig9.png`.

use std::path::Path;

use crate::walk::WalkRun;
use crate::{walk_log, walk_plots};

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// `summary.json` text.
pub fn summary_json(run: &WalkRun) -> Result<String, String> {
    serde_json::to_string_pretty(&run.summary).map_err(|e| e.to_string())
}

/// Write every output of `run` into `dir` (created if needed); `ground_truth` adds the true
/// state's columns to `log.csv`.
pub fn write_outputs(dir: &Path, run: &WalkRun, ground_truth: bool) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    write(&dir.join("summary.json"), &summary_json(run)?)?;
    write(
        &dir.join("log.csv"),
        &walk_log::ticks_table(&run.ticks, ground_truth),
    )?;
    write(&dir.join("steps.csv"), &walk_log::steps_table(&run.steps))?;
    walk_plots::write_figures(dir, run)
}
