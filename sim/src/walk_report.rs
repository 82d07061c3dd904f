//! The directory a walk writes: `summary.json`, `log.csv`, `steps.csv`, `fig7.png`,
//! `fig8.png`, `fig9.png`, `contact.png`, `report.html` (all of it on one page) and, with `--video`,
//! `walk.gif`.

use std::path::Path;

use crate::walk::WalkRun;
use crate::walk_html::{self, Figure};
use crate::walk_video::VIDEO_FILE;
use crate::{walk_log, walk_plots};

/// The figures of the report: file and caption.
const FIGURES: [(&str, &str); 4] = [
    (
        "fig7.png",
        "Fig. 7 analogue: (a) stiffness and (b) damping chosen at each touchdown, (c) virtual \
         spring length, (d) CoM velocity",
    ),
    ("fig8.png", "Fig. 8 analogue: step period"),
    ("fig9.png", "Fig. 9 analogue: step length"),
    (
        "contact.png",
        "Stance foot contact force: (a) MuJoCo's touch sensor minus the normal force the WBC \
         asked (robot weights), (b) F_x/F_z against the friction cone ±μ (Eq. 15)",
    ),
];

fn write(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), String> {
    std::fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// `summary.json` text.
pub fn summary_json(run: &WalkRun) -> Result<String, String> {
    serde_json::to_string_pretty(&run.summary).map_err(|e| e.to_string())
}

/// Write every output of `run` into `dir` (created if needed); `ground_truth` adds the true
/// state's columns to `log.csv`. Returns the names of the files written.
pub fn write_outputs(
    dir: &Path,
    run: &WalkRun,
    ground_truth: bool,
) -> Result<Vec<&'static str>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    write(&dir.join("summary.json"), summary_json(run)?)?;
    write(
        &dir.join("log.csv"),
        walk_log::ticks_table(&run.ticks, ground_truth),
    )?;
    write(&dir.join("steps.csv"), walk_log::steps_table(&run.steps))?;
    walk_plots::write_figures(dir, run)?;
    let mut files = vec!["summary.json", "log.csv", "steps.csv"];
    let mut pngs = Vec::new();
    for (file, _) in FIGURES {
        let path = dir.join(file);
        pngs.push(
            std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?,
        );
        files.push(file);
    }
    let figures: Vec<Figure> = FIGURES
        .iter()
        .zip(&pngs)
        .map(|(&(_, caption), png)| Figure { caption, png })
        .collect();
    if let Some(video) = &run.video {
        write(&dir.join(VIDEO_FILE), &video.gif)?;
        files.push(VIDEO_FILE);
    }
    let gif = run.video.as_ref().map(|v| v.gif.as_slice());
    write(
        &dir.join("report.html"),
        walk_html::report_html(run, gif, &figures),
    )?;
    files.push("report.html");
    Ok(files)
}
