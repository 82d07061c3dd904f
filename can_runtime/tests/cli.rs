//! The `slipwalk-can` command line: bad values are refused before the bus is opened.

use std::process::Command;

#[test]
fn a_duration_that_is_not_positive_is_refused() {
    let config = concat!(env!("CARGO_MANIFEST_DIR"), "/robot.toml");
    for (value, shown) in [("-1", "-1"), ("0", "0"), ("nan", "NaN")] {
        let output = Command::new(env!("CARGO_BIN_EXE_slipwalk-can"))
            .args(["run", "--iface", "no-such-can", "--config", config])
            .args(["--duration", value])
            .output()
            .expect("run slipwalk-can");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "--duration {value} succeeded");
        assert!(
            stderr.contains(&format!("--duration must be > 0, got {shown}")),
            "--duration {value}: {stderr}"
        );
    }
}

/// Runs slipwalk-can with `args`, expecting a failure whose stderr contains `expected`.
fn refused(args: &[&str], expected: &str) {
    let output = Command::new(env!("CARGO_BIN_EXE_slipwalk-can"))
        .args(args)
        .output()
        .expect("run slipwalk-can");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "{args:?} succeeded");
    assert!(stderr.contains(expected), "{args:?}: {stderr}");
}

#[test]
fn a_replay_with_nothing_to_compare_is_an_error() {
    let config = concat!(env!("CARGO_MANIFEST_DIR"), "/robot.toml");
    let log = std::env::temp_dir().join(format!("slipwalk-can-empty-{}.log", std::process::id()));
    std::fs::write(&log, "").unwrap();
    refused(
        &["replay", log.to_str().unwrap(), "--config", config],
        "no cycle to replay",
    );
    std::fs::remove_file(&log).unwrap();
}

#[test]
fn jitter_refuses_periods_and_cycle_counts_it_cannot_time() {
    refused(
        &["jitter", "--period-us", "18446744073709551615"],
        "--period-us must be in [100, 1000000]",
    );
    refused(&["jitter", "--period-us", "0"], "--period-us must be in");
    refused(&["jitter", "--cycles", "0"], "--cycles must be at least 1");
}
