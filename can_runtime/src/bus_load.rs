//! Bus load of one cycle: bits of every frame of the mapping at worst-case bit stuffing
//! (classical base frame, n data bytes: 8n + 47 + ⌊(34 + 8n − 1)/4⌋ bits, incl. 3 bits
//! intermission; 135 bits for 8 bytes).

use crate::config::RobotConfig;

/// Worst-case bits on the wire of a base-format data frame with `n` bytes.
pub fn frame_bits(n: u32) -> u32 {
    8 * n + 47 + (34 + 8 * n - 1) / 4
}

/// Frames and bits of one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    pub frames: u32,
    pub bits: u32,
    /// Fraction of the cycle's bit time.
    pub fraction: f64,
}

/// Worst-case bits of the frames every SYNC brings: the SYNC, 4 TPDO1 (8 B), the IMU and
/// switch frames.
fn sensor_bits(config: &RobotConfig) -> u32 {
    frame_bits(0)
        + 4 * frame_bits(8)
        + frame_bits(config.imu.frame_len() as u32)
        + frame_bits(config.switches.frame_len() as u32)
}

/// Worst-case bits from the start of the SYNC to the end of the last frame the master reads
/// after it: [`sensor_bits`], and a speed command that may land among them.
pub fn read_window_bits(config: &RobotConfig) -> u32 {
    let command = config
        .speed_command
        .map(|c| frame_bits(c.frame_len() as u32));
    sensor_bits(config) + command.unwrap_or(0)
}

/// The cyclic traffic of `config`: the frames every SYNC brings and 4 RPDO1 (4 B), plus the
/// heartbeats averaged per cycle. A speed command is not cyclic and is left out.
pub fn cycle_load(config: &RobotConfig) -> Load {
    let b = &config.bus;
    let bits = sensor_bits(config) + 4 * frame_bits(4);
    let heartbeat = 4.0 * f64::from(frame_bits(1)) * f64::from(b.period_us)
        / (1000.0 * f64::from(b.heartbeat_ms));
    let cycle_bits = f64::from(b.bitrate) * f64::from(b.period_us) * 1e-6;
    Load {
        frames: 11,
        bits,
        fraction: (f64::from(bits) + heartbeat) / cycle_bits,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_bits_match_the_known_sizes_and_the_example_mapping_is_under_60_percent() {
        assert_eq!(frame_bits(8), 135);
        assert_eq!(frame_bits(0), 55);
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/robot.toml"));
        let load = cycle_load(&RobotConfig::parse(&text.unwrap()).unwrap());
        assert_eq!(load.frames, 11);
        assert_eq!(load.bits, 55 + 4 * 95 + 4 * 135 + 135 + 65);
        assert!(load.fraction <= 0.60, "{load:?}");
    }
}
