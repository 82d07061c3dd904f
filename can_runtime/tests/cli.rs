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
