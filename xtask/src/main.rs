//! Project tasks: `cargo xtask setup | demo | fmu | test`.
//!
//! - `setup` installs what the project needs on a fresh machine: missing Debian packages (when
//!   run as root), `.venv/` with the pinned Python peers of `tests/python/requirements.txt`, and
//!   the `libmujoco.so` link that mujoco-rs builds against. Idempotent; a no-op when done.
//! - `demo` runs the main job — the terrain course in MuJoCo — and prints its summary.
//! - `fmu` builds the FMU's shared library and packages `target/fmu/SlipwalkController.fmu`.
//! - `test` runs every test: all crates' cargo tests (optimized), then packages the FMU and
//!   runs the pytest suite (which co-simulates it).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// Debian packages the build and tests need: libclang for the `fmi` crate's bindgen,
/// pkg-config and fontconfig for the plots, a font to label them; EGL and Mesa's drivers
/// (llvmpipe without a GPU) for `slipwalk walk --video`; Chromium to open `report.html` in a
/// test.
const DEBIAN_PACKAGES: &[&str] = &[
    "libclang-dev",
    "pkg-config",
    "libfontconfig1-dev",
    "fonts-dejavu-core",
    "libegl1",
    "libegl-mesa0",
    "libgl1-mesa-dri",
    "chromium",
];

const REQUIREMENTS: &str = "tests/python/requirements.txt";
/// Where the `libmujoco.so` link lives (the binaries' rpath and LD_LIBRARY_PATH).
const MUJOCO_LINK_DIR: &str = ".venv/mujoco/lib";
/// The same directory under the name `.cargo/config.toml` gives mujoco-rs's build script.
const MUJOCO_BUILD_LINK: &str = ".venv/mujoco/lib-from-cargo-xtask-setup";

type Result<T = ()> = std::result::Result<T, String>;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("setup") => setup(),
        Some("demo") => setup().and_then(|()| demo(&args[1..])),
        Some("fmu") => fmu().map(drop),
        Some("test") => setup().and_then(|()| test(&args[1..])),
        _ => Err("usage: cargo xtask <setup | demo | fmu | test>".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask/ has a parent")
        .to_path_buf()
}

fn run(command: &mut Command) -> Result {
    let status = command
        .current_dir(root())
        .status()
        .map_err(|e| format!("cannot start {command:?}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{command:?} failed ({status})"))
    }
}

fn setup() -> Result {
    install_debian_packages()?;
    build_venv()?;
    link_mujoco()
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
        .unwrap_or(false)
}

fn is_installed(package: &str) -> bool {
    Command::new("dpkg-query")
        .args(["-W", "-f=${Status}", package])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).contains("install ok installed"))
        .unwrap_or(false)
}

fn install_debian_packages() -> Result {
    let missing: Vec<&str> = DEBIAN_PACKAGES
        .iter()
        .copied()
        .filter(|p| !is_installed(p))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    if !is_root() {
        eprintln!(
            "xtask: missing Debian packages (not root, so not installing): {}",
            missing.join(" ")
        );
        return Ok(());
    }
    eprintln!("xtask: installing {}", missing.join(" "));
    run(Command::new("apt-get").args(["update", "-qq"]))?;
    run(Command::new("apt-get")
        .args(["install", "-y", "-qq", "--no-install-recommends"])
        .args(&missing)
        .env("DEBIAN_FRONTEND", "noninteractive"))
}

/// Creates `.venv/` and installs the pinned requirements when they changed since last time.
fn build_venv() -> Result {
    let root = root();
    let python = root.join(".venv/bin/python");
    if !python.exists() {
        eprintln!("xtask: creating .venv/");
        run(Command::new("python3").args(["-m", "venv", ".venv"]))?;
    }
    let wanted = fs::read_to_string(root.join(REQUIREMENTS))
        .map_err(|e| format!("cannot read {REQUIREMENTS}: {e}"))?;
    let stamp = root.join(".venv/slipwalk-requirements.txt");
    if fs::read_to_string(&stamp).ok().as_deref() == Some(wanted.as_str()) {
        return Ok(());
    }
    eprintln!("xtask: installing {REQUIREMENTS} into .venv/");
    run(Command::new(&python).args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
        "-r",
        REQUIREMENTS,
    ]))?;
    fs::write(&stamp, wanted).map_err(|e| format!("cannot write {}: {e}", stamp.display()))
}

/// The wheel ships only `libmujoco.so.<version>`; mujoco-rs links `libmujoco.so`.
fn link_mujoco() -> Result {
    let root = root();
    let site = fs::read_dir(root.join(".venv/lib"))
        .map_err(|e| format!(".venv/lib: {e}"))?
        .filter_map(|e| e.ok())
        .map(|e| e.path().join("site-packages/mujoco"))
        .find(|p| p.is_dir())
        .ok_or("mujoco is not installed in .venv (run `cargo xtask setup` again)")?;
    let library = fs::read_dir(&site)
        .map_err(|e| format!("{}: {e}", site.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .find(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libmujoco.so."))
        })
        .ok_or_else(|| format!("no libmujoco.so.* in {}", site.display()))?;
    let dir = root.join(MUJOCO_LINK_DIR);
    fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for name in [
        "libmujoco.so",
        library.file_name().and_then(|n| n.to_str()).unwrap(),
    ] {
        let link = dir.join(name);
        if fs::read_link(&link).ok().as_deref() == Some(library.as_path()) {
            continue;
        }
        let _ = fs::remove_file(&link);
        std::os::unix::fs::symlink(&library, &link)
            .map_err(|e| format!("cannot link {}: {e}", link.display()))?;
    }
    let build = root.join(MUJOCO_BUILD_LINK);
    if fs::read_link(&build).ok().as_deref() != Some(Path::new("lib")) {
        let _ = fs::remove_file(&build);
        std::os::unix::fs::symlink("lib", &build)
            .map_err(|e| format!("cannot link {}: {e}", build.display()))?;
    }
    Ok(())
}

fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

/// The paper's terrain course (§4.1, Fig. 6) walked in MuJoCo, with its report in out/course.
/// Through the scenes' `slipwalk.walker` plugin (the default path), which hands its
/// diagnostics to the runner in `plugin_state`; the plugin library is built first.
fn demo(args: &[String]) -> Result {
    run(cargo().args(["build", "--release", "--quiet", "-p", "slipwalk-mujoco"]))?;
    run(cargo()
        .args([
            "run",
            "--release",
            "--quiet",
            "-p",
            "slipwalk-sim",
            "--",
            "walk",
        ])
        .args(["--scene", "course", "--duration", "20"])
        .args(args))
}

/// Where the packaged FMU goes, relative to the workspace root.
const FMU_PATH: &str = "target/fmu/SlipwalkController.fmu";

/// The target directory cargo uses (CARGO_TARGET_DIR or `target/`).
fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(|d| root().join(d))
        .unwrap_or_else(|| root().join("target"))
}

/// Builds the FMU's cdylib and packager (release) and writes the `.fmu`.
fn fmu() -> Result<PathBuf> {
    run(cargo().args(["build", "--release", "--quiet", "-p", "slipwalk-fmu"]))?;
    let fmu = root().join(FMU_PATH);
    // The packager finds the cdylib cargo built next to it.
    run(Command::new(target_dir().join("release/slipwalk-fmu-package")).arg(&fmu))?;
    Ok(fmu)
}

fn test(args: &[String]) -> Result {
    // Tests load the adapters' shared libraries (libslipwalk_mujoco.so, libslipwalk_fmu.so),
    // which `cargo test` does not link.
    run(cargo().args([
        "build",
        "--release",
        "-p",
        "slipwalk-mujoco",
        "-p",
        "slipwalk-fmu",
    ]))?;
    run(cargo()
        .args(["test", "--workspace", "--release", "--no-fail-fast"])
        .args(args))?;
    // pytest co-simulates the packaged FMU and compares it with the `slipwalk` binary.
    fmu()?;
    run(cargo().args([
        "build",
        "--release",
        "--quiet",
        "-p",
        "slipwalk-sim",
        "--bin",
        "slipwalk",
    ]))?;
    run(Command::new(root().join(".venv/bin/python")).args(["-m", "pytest", "-q", "tests/python"]))
}
