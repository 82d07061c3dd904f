//! Finding and loading `libslipwalk_mujoco.so` (the `slipwalk.walker` plugin, mujoco_plugin/)
//! so that scenes that attach the plugin compile: `$SLIPWALK_MUJOCO_PLUGIN`, else next to the
//! running executable or one directory up (`target/release/` for both `slipwalk` and test
//! executables in `target/release/deps/`).

use std::path::PathBuf;
use std::sync::OnceLock;

use mujoco_rs::wrappers::mj_plugin::load_plugin_library;

/// Overrides where the library is looked for.
pub const ENV: &str = "SLIPWALK_MUJOCO_PLUGIN";
/// The file name cargo gives the cdylib.
pub const FILE: &str = "libslipwalk_mujoco.so";

/// The library's path, if it exists.
pub fn path() -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os(ENV) {
        let p = PathBuf::from(p);
        return if p.is_file() {
            Ok(p)
        } else {
            Err(format!("{ENV}={} is not a file", p.display()))
        };
    }
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    exe.ancestors()
        .skip(1)
        .take(2)
        .map(|dir| dir.join(FILE))
        .find(|p| p.is_file())
        .ok_or_else(|| {
            format!(
                "{FILE} not found next to {} (build it: cargo build --release -p slipwalk-mujoco, \
                 or set {ENV})",
                exe.display()
            )
        })
}

/// Load the library once per process (MuJoCo keeps the registration).
pub fn load() -> Result<(), String> {
    static LOADED: OnceLock<Result<(), String>> = OnceLock::new();
    LOADED
        .get_or_init(|| {
            let p = path()?;
            load_plugin_library(&p).map_err(|e| format!("{}: {e}", p.display()))
        })
        .clone()
}
