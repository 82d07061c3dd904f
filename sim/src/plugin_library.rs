//! Finding and loading `libslipwalk_mujoco.so` (the `slipwalk.walker` plugin, mujoco_plugin/)
//! so that scenes that attach the plugin compile: `$SLIPWALK_MUJOCO_PLUGIN`, else next to the
//! running executable or one directory up (`target/release/` for both `slipwalk` and test
//! executables in `target/release/deps/`).

use std::ffi::{CStr, CString};
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::walker_config::PLUGIN_NAME;

/// Overrides where the library is looked for.
pub const ENV: &str = "SLIPWALK_MUJOCO_PLUGIN";
/// The file name cargo gives the cdylib.
pub const FILE: &str = "libslipwalk_mujoco.so";

/// The library's path, if it exists.
pub fn path() -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os(ENV) {
        let p = PathBuf::from(p);
        // dlopen searches the library path for a name without a slash.
        return if p.is_file() {
            p.canonicalize()
                .map_err(|e| format!("{ENV}={}: {e}", p.display()))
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
    LOADED.get_or_init(|| open(&path()?)).clone()
}

/// `dlopen`s `path`, as `mj_loadPluginLibrary` does, and checks that [`PLUGIN_NAME`] is
/// registered then: MuJoCo's own loader ends the process on a file it cannot load.
pub fn open(path: &Path) -> Result<(), String> {
    let name = CString::new(path.as_os_str().as_bytes())
        .map_err(|_| format!("{}: the path holds a NUL byte", path.display()))?;
    // SAFETY: a NUL-terminated path; the handle is kept for the process's lifetime (the
    // library's constructor registers the plugin with MuJoCo).
    let handle = unsafe { libc::dlopen(name.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
    if handle.is_null() {
        // SAFETY: dlerror returns NULL or a NUL-terminated message of the failed dlopen.
        let why = unsafe { libc::dlerror() };
        let why = if why.is_null() {
            "unknown error".into()
        } else {
            unsafe { CStr::from_ptr(why) }
                .to_string_lossy()
                .into_owned()
        };
        return Err(format!("cannot load {}: {why}", path.display()));
    }
    let mut slot = -1;
    // SAFETY: a NUL-terminated name and a valid slot pointer.
    let found = unsafe { mujoco_rs::mujoco_c::mjp_getPlugin(PLUGIN_NAME.as_ptr(), &mut slot) };
    if found.is_null() {
        return Err(format!(
            "{} loads but registers no {} plugin (is it {FILE}? set {ENV})",
            path.display(),
            PLUGIN_NAME.to_string_lossy()
        ));
    }
    Ok(())
}
