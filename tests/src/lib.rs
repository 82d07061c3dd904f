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

/// Compile a scene of models/scenes for driving its motors directly: loads
/// target/release/libslipwalk_mujoco.so (scenes attach the slipwalk.walker plugin; `cargo xtask
/// test` builds it) and disables the plugin's actuator group 1 (models/walker.xml).
pub fn load_scene_for_motors(path: &std::path::Path) -> mujoco_rs::prelude::MjModel {
    let library = workspace_root().join("target/release/libslipwalk_mujoco.so");
    assert!(
        library.is_file(),
        "{} missing: cargo build --release -p slipwalk-mujoco",
        library.display()
    );
    mujoco_rs::wrappers::mj_plugin::load_plugin_library(&library).expect("plugin path");
    let mut model = mujoco_rs::prelude::MjModel::from_xml(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    model.opt_mut().disableactuator |= 1 << 1;
    model
}

#[path = "../../controller/tests/support/splitmix.rs"]
mod splitmix;

/// SplitMix64 uniform numbers in [lo, hi): deterministic test states without a dependency.
pub use splitmix::SplitMix64 as Rng;

/// The joint angles of the `walk_start` keyframe (models/biped.xml), where runs start.
pub const STAND: [f64; 4] = [-0.512045, 0.764686, -0.25264, 0.764686];

/// Joint-space PD to [`STAND`]: a fixture that holds the start pose for I/O tests (status
/// standing); it does not balance.
pub fn hold_stand(s: &slipwalk::Sensors) -> slipwalk::Actuation {
    let mut a = slipwalk::Actuation::default();
    for (i, t) in a.torque.iter_mut().enumerate() {
        *t = 60.0 * (STAND[i] - s.joint_pos[i]) - 2.0 * s.joint_vel[i];
    }
    a.status = slipwalk::Status::Standing;
    a
}
