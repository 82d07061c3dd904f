//! Shared helpers for the cross-crate tests in `tests/tests/` (Rust, against MuJoCo through
//! mujoco-rs) and `tests/python/` (pytest, against the .venv's mujoco and FMPy).

use std::path::PathBuf;

/// The workspace root (the parent of this crate's directory).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// `models/` under the workspace root.
pub fn models_dir() -> PathBuf {
    workspace_root().join("models")
}
