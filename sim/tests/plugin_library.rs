//! Loading the plugin library: a bad `SLIPWALK_MUJOCO_PLUGIN` is an error, not an exit of the
//! process (MuJoCo's own loader ends it). Its own test binary: nothing here loads the real
//! plugin, whose registration would outlive any library loaded after it.

use slipwalk_sim::plugin_library::open;
use std::path::Path;

#[test]
fn a_file_that_is_not_a_library_is_an_error_not_an_exit() {
    let dir = std::env::temp_dir().join(format!("slipwalk-plugin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let junk = dir.join("junk.so");
    std::fs::write(&junk, b"not a library").unwrap();
    let e = open(&junk).unwrap_err();
    assert!(e.starts_with("cannot load") && e.contains("junk.so"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_library_without_the_plugin_is_named() {
    // libc is a shared library that registers no MuJoCo plugin.
    let e = open(Path::new("libc.so.6")).unwrap_err();
    assert!(e.contains("registers no slipwalk.walker"), "{e}");
}
