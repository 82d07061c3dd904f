//! The `.fmu` archive: modelDescription.xml, binaries/linux64/<modelIdentifier>.so and
//! documentation/index.html.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::model_description::{MODEL_IDENTIFIER, documentation, model_description};

/// The shared library cargo builds for this crate in `profile_dir` (e.g. `target/release`).
pub fn built_library(profile_dir: &Path) -> PathBuf {
    profile_dir.join("libslipwalk_fmu.so")
}

/// Writes `fmu` from the built `library`.
pub fn write_fmu(library: &Path, fmu: &Path) -> Result<(), String> {
    let binary =
        fs::read(library).map_err(|e| format!("cannot read {}: {e}", library.display()))?;
    if let Some(dir) = fmu.parent() {
        fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let file =
        fs::File::create(fmu).map_err(|e| format!("cannot create {}: {e}", fmu.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let (description, docs) = (model_description(), documentation());
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), description.as_bytes()),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), &binary),
        ("documentation/index.html".into(), docs.as_bytes()),
    ];
    let error = |e: &dyn std::fmt::Display| format!("writing {}: {e}", fmu.display());
    for (name, data) in entries {
        zip.start_file(name, options).map_err(|e| error(&e))?;
        zip.write_all(data).map_err(|e| error(&e))?;
    }
    zip.finish().map_err(|e| error(&e))?;
    Ok(())
}
