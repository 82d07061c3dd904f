//! `--scene NAME|PATH`: a scene of `models/scenes` by name, or any MJCF file built the same
//! way (the robot included, terrain added; models/README.md).

use std::fmt;
use std::path::{Path, PathBuf};

/// A resolved scene: its MJCF file and the name its outputs go under.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Scene {
    /// The MJCF file.
    pub path: PathBuf,
    /// `NAME` as given (e.g. `large/course`), or the file stem of a `PATH`.
    pub name: String,
}

/// The argument is neither an existing file nor a scene name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownScene {
    pub given: String,
    pub dir: PathBuf,
    pub available: Vec<String>,
}

impl fmt::Display for UnknownScene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "no scene {:?}: not a file, nor a name in {} (available: {})",
            self.given,
            self.dir.display(),
            self.available.join(", ")
        )
    }
}

impl std::error::Error for UnknownScene {}

/// `models/scenes` of this workspace.
pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/scenes")
}

/// The scene names in `dir`: every `*.xml` below it, relative, without the extension, sorted.
pub fn available(dir: &Path) -> Vec<String> {
    fn walk(dir: &Path, prefix: &str, out: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let name = entry.file_name().to_string_lossy().into_owned();
            if path.is_dir() {
                walk(&path, &format!("{prefix}{name}/"), out);
            } else if let Some(stem) = name.strip_suffix(".xml") {
                out.push(format!("{prefix}{stem}"));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, "", &mut out);
    out.sort();
    out
}

/// Resolve `arg` against `dir`: an existing file is a `PATH`; otherwise `dir/arg.xml`.
pub fn resolve_in(dir: &Path, arg: &str) -> Result<Scene, UnknownScene> {
    let as_path = Path::new(arg);
    if as_path.is_file() {
        let name = as_path
            .file_stem()
            .map_or_else(|| arg.to_owned(), |s| s.to_string_lossy().into_owned());
        return Ok(Scene {
            path: as_path.to_path_buf(),
            name,
        });
    }
    let named = dir.join(format!("{arg}.xml"));
    if !arg.is_empty() && !arg.contains("..") && named.is_file() {
        return Ok(Scene {
            path: named,
            name: arg.to_owned(),
        });
    }
    Err(UnknownScene {
        given: arg.to_owned(),
        dir: dir.to_path_buf(),
        available: available(dir),
    })
}

/// Resolve `arg` against [`scenes_dir`].
pub fn resolve(arg: &str) -> Result<Scene, UnknownScene> {
    resolve_in(&scenes_dir(), arg)
}
