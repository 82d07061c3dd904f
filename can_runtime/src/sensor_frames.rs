//! The IMU and foot-switch frames and the optional speed command (layout in
//! [`crate::config::ImuConfig`] / [`crate::config::SwitchConfig`] /
//! [`crate::config::SpeedCommandConfig`]; README "CAN runtime" documents the default layout).

use crate::config::{Bit, Field, ImuConfig, SpeedCommandConfig, SwitchConfig};

/// One IMU reading.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImuReading {
    pub pitch: f64,
    pub pitch_rate: f64,
    pub accel: [f64; 2],
}

fn raw(data: &[u8], f: &Field, big_endian: bool) -> Option<i16> {
    let o = usize::from(f.offset);
    let b = [*data.get(o)?, *data.get(o + 1)?];
    Some(if big_endian {
        i16::from_be_bytes(b)
    } else {
        i16::from_le_bytes(b)
    })
}

fn put(data: &mut [u8; 8], f: &Field, big_endian: bool, value: f64) {
    let v = (value / f.scale)
        .round()
        .clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16;
    let b = if big_endian {
        v.to_be_bytes()
    } else {
        v.to_le_bytes()
    };
    let o = usize::from(f.offset);
    data[o..o + 2].copy_from_slice(&b);
}

impl ImuConfig {
    /// Decode an IMU frame's data; `None` if a field lies beyond its length.
    pub fn decode(&self, data: &[u8]) -> Option<ImuReading> {
        let be = self.big_endian;
        let value = |f: &Field| raw(data, f, be).map(|r| f64::from(r) * f.scale);
        Some(ImuReading {
            pitch: value(&self.pitch)?,
            pitch_rate: value(&self.pitch_rate)?,
            accel: [value(&self.accel_x)?, value(&self.accel_z)?],
        })
    }

    /// Encode a reading (the emulator's side); values saturate at the i16 range.
    pub fn encode(&self, r: &ImuReading) -> [u8; 8] {
        let mut d = [0; 8];
        let be = self.big_endian;
        put(&mut d, &self.pitch, be, r.pitch);
        put(&mut d, &self.pitch_rate, be, r.pitch_rate);
        put(&mut d, &self.accel_x, be, r.accel[0]);
        put(&mut d, &self.accel_z, be, r.accel[1]);
        d
    }

    /// Frame length: up to the last byte of any field.
    pub fn frame_len(&self) -> usize {
        [self.pitch, self.pitch_rate, self.accel_x, self.accel_z]
            .iter()
            .map(|f| usize::from(f.offset) + 2)
            .max()
            .unwrap_or(8)
    }
}

impl SpeedCommandConfig {
    /// Decode the desired speed (m/s); `None` if the field lies beyond the frame.
    pub fn decode(&self, data: &[u8]) -> Option<f64> {
        raw(data, &self.speed, self.big_endian).map(|r| f64::from(r) * self.speed.scale)
    }

    /// Encode a speed (a sender's side); it saturates at the i16 range.
    pub fn encode(&self, speed: f64) -> [u8; 8] {
        let mut d = [0; 8];
        put(&mut d, &self.speed, self.big_endian, speed);
        d
    }

    /// Frame length: up to the field's last byte.
    pub fn frame_len(&self) -> usize {
        usize::from(self.speed.offset) + 2
    }
}

fn bit(data: &[u8], b: &Bit) -> Option<bool> {
    data.get(usize::from(b.byte)).map(|v| v & b.mask != 0)
}

impl SwitchConfig {
    /// Decode the contacts [right, left]; `None` if the frame is too short.
    pub fn decode(&self, data: &[u8]) -> Option<[bool; 2]> {
        Some([bit(data, &self.right)?, bit(data, &self.left)?])
    }

    /// Encode contacts (the emulator's side) into a frame of [`SwitchConfig::frame_len`] bytes.
    pub fn encode(&self, contact: [bool; 2]) -> [u8; 8] {
        let mut d = [0; 8];
        for (b, on) in [self.right, self.left].iter().zip(contact) {
            if on {
                d[usize::from(b.byte)] |= b.mask;
            }
        }
        d
    }

    /// Frame length.
    pub fn frame_len(&self) -> usize {
        usize::from(self.right.byte.max(self.left.byte)) + 1
    }
}

#[cfg(test)]
mod tests {
    use crate::config::RobotConfig;

    #[test]
    fn imu_and_switch_frames_round_trip_within_one_lsb() {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/robot.toml"));
        let c = RobotConfig::parse(&text.unwrap()).unwrap();
        let r = super::ImuReading {
            pitch: -0.1234,
            pitch_rate: 2.345,
            accel: [1.23, 9.81],
        };
        let d = c.imu.encode(&r);
        let back = c.imu.decode(&d[..c.imu.frame_len()]).unwrap();
        assert!((back.pitch - r.pitch).abs() <= 0.5e-4);
        assert!((back.pitch_rate - r.pitch_rate).abs() <= 0.5e-3);
        assert!((back.accel[1] - r.accel[1]).abs() <= 0.5e-2);
        assert!(c.imu.decode(&d[..5]).is_none());
        let s = c.switches.encode([false, true]);
        assert_eq!(
            c.switches.decode(&s[..c.switches.frame_len()]),
            Some([false, true])
        );
        assert_eq!(c.switches.frame_len(), 1);
    }
}
