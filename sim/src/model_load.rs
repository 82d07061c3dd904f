//! Compiling a scene with MuJoCo's whole error text: mujoco-rs keeps 99 characters of it, and
//! MuJoCo's own prefix ("Error: engine error: plugin->init failed …") leaves the plugin's
//! message (`config key 'speed' = 'fast': not a number`) cut before the key. Loading a scene
//! that fails is rare and cheap, so the failed load is simply repeated with a larger buffer.

use std::ffi::{CStr, CString, c_char, c_int};
use std::path::Path;

use mujoco_rs::mujoco_c::{mj_deleteModel, mj_loadXML};
use mujoco_rs::prelude::MjModel;

/// MuJoCo's error messages, with room to spare.
const ERROR_LEN: usize = 4096;

/// Compile the MJCF file at `path`; on failure, MuJoCo's full error message.
pub fn from_xml(path: &Path) -> Result<MjModel, String> {
    MjModel::from_xml(path).map_err(|e| full_error(path).unwrap_or_else(|| e.to_string()))
}

/// The error of compiling `path` again into a buffer that holds all of it (`None` if the path
/// is no C string or it compiles this time).
fn full_error(path: &Path) -> Option<String> {
    let path = CString::new(path.to_str()?).ok()?;
    let mut buffer = vec![0 as c_char; ERROR_LEN];
    // SAFETY: a NUL-terminated path, no VFS, and a buffer of the stated length.
    let model = unsafe {
        mj_loadXML(
            path.as_ptr(),
            std::ptr::null(),
            buffer.as_mut_ptr(),
            ERROR_LEN as c_int,
        )
    };
    if !model.is_null() {
        // SAFETY: a model mj_loadXML made, deleted once.
        unsafe { mj_deleteModel(model) };
        return None;
    }
    // SAFETY: MuJoCo writes a NUL-terminated message within the buffer.
    let text = unsafe { CStr::from_ptr(buffer.as_ptr()) }.to_string_lossy();
    // The compile makes its data twice, and a failed plugin init warns each time.
    let mut lines: Vec<&str> = text.trim().lines().collect();
    lines.dedup();
    Some(lines.join("\n"))
}
