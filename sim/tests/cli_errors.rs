//! The `slipwalk` command line on bad input: errors before the work, no panics.

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::Instant;

fn slipwalk() -> Command {
    Command::new(env!("CARGO_BIN_EXE_slipwalk"))
}

/// Runs `args`, expecting a failure whose stderr contains `expected`.
fn refused(args: &[&str], expected: &str) {
    let output = slipwalk().args(args).output().expect("run slipwalk");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "{args:?} succeeded");
    assert!(stderr.contains(expected), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
}

#[test]
fn falls_checks_its_output_directory_before_the_runs() {
    // Two 20 s course runs take tens of seconds; the error comes first.
    let started = Instant::now();
    refused(
        &["falls", "--seeds", "2", "--out", "/proc/slipwalk-falls"],
        "cannot create /proc/slipwalk-falls",
    );
    assert!(
        started.elapsed().as_secs_f64() < 5.0,
        "{:?}",
        started.elapsed()
    );
}

#[test]
fn seeds_past_the_largest_are_refused() {
    refused(
        &["falls", "--seeds", "2", "--first", "18446744073709551615"],
        "runs past the largest seed",
    );
}

#[test]
fn slip_steps_are_bounded() {
    refused(&["slip", "--steps", "0"], "--steps must be in [1, 10000]");
    refused(
        &["slip", "--steps", "1000000000000"],
        "--steps must be in [1, 10000]",
    );
}

#[test]
fn a_one_step_slip_run_has_no_errors_to_report() {
    let out = std::env::temp_dir().join(format!("slipwalk-cli-slip-{}", std::process::id()));
    let output = slipwalk()
        .args(["slip", "--steps", "1", "--out", out.to_str().unwrap()])
        .output()
        .expect("run slipwalk");
    assert!(output.status.success(), "{output:?}");
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in [
        "max_velocity_error_mps",
        "max_vy_error_mps",
        "max_height_error_m",
    ] {
        assert!(summary[key].is_null(), "{key}: {}", summary[key]);
    }
    std::fs::remove_dir_all(&out).unwrap();
}

/// `slipwalk walk … | head -1`: the closed pipe ends the process as SIGPIPE does, not with a
/// panic in println!.
#[test]
fn a_closed_stdout_pipe_is_not_a_panic() {
    let out = std::env::temp_dir().join(format!("slipwalk-cli-pipe-{}", std::process::id()));
    let mut child = slipwalk()
        .args([
            "walk",
            "--scene",
            "flat",
            "--inprocess",
            "--duration",
            "0.2",
        ])
        .args(["--out", out.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run slipwalk");
    drop(child.stdout.take());
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let status = child.wait().unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_ne!(status.code(), Some(101), "{status:?}: {stderr}");
    // The run finished and wrote its files before it printed.
    assert!(out.join("summary.json").is_file(), "{status:?}: {stderr}");
    std::fs::remove_dir_all(&out).unwrap();
}
