//! The per-cycle CSV (`--csv FILE`), written without allocating.

use crate::runtime::CycleRecord;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Header of the CSV.
pub const HEADER: &str = "cycle,time,late_us,work_us,status,q_hip_r,q_knee_r,q_hip_l,q_knee_l,\
dq_hip_r,dq_knee_r,dq_hip_l,dq_knee_l,pitch,pitch_rate,accel_x,accel_z,contact_r,contact_l,\
tau_hip_r,tau_knee_r,tau_hip_l,tau_knee_l,pm_hip_r,pm_knee_r,pm_hip_l,pm_knee_l,hqp_failed_levels,speed\n";

pub struct CycleLog(BufWriter<File>);

impl CycleLog {
    pub fn create(path: &Path) -> io::Result<Self> {
        let mut out = BufWriter::with_capacity(1 << 16, File::create(path)?);
        out.write_all(HEADER.as_bytes())?;
        Ok(Self(out))
    }

    pub fn row(&mut self, r: &CycleRecord) -> io::Result<()> {
        let s = &r.sensors;
        let o = &mut self.0;
        write!(
            o,
            "{},{:.4},{:.1},{:.1},{:?}",
            r.cycle,
            s.time,
            r.late_ns as f64 / 1e3,
            r.work_ns as f64 / 1e3,
            r.status
        )?;
        for v in s.joint_pos.iter().chain(&s.joint_vel) {
            write!(o, ",{v:.6}")?;
        }
        write!(
            o,
            ",{:.5},{:.4},{:.3},{:.3},{},{}",
            s.imu_pitch,
            s.imu_pitch_rate,
            s.imu_accel[0],
            s.imu_accel[1],
            u8::from(s.contact[0]),
            u8::from(s.contact[1])
        )?;
        for t in &r.torque {
            write!(o, ",{t:.4}")?;
        }
        for p in &r.permille {
            write!(o, ",{p}")?;
        }
        writeln!(o, ",{},{:.3}", r.hqp_failed_levels, r.speed)
    }

    pub fn flush(&mut self) -> io::Result<()> {
        self.0.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_has_a_value_under_every_header_column() {
        let path = std::env::temp_dir().join(format!("cycle_log_{}.csv", std::process::id()));
        let mut log = CycleLog::create(&path).unwrap();
        log.row(&CycleRecord {
            cycle: 7,
            hqp_failed_levels: 0b101,
            speed: 0.25,
            ..CycleRecord::default()
        })
        .unwrap();
        log.flush().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        let lines: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
        assert_eq!(lines.len(), 2, "{text}");
        assert_eq!(lines[0].len(), lines[1].len(), "{text}");
        let at = |name: &str| lines[1][lines[0].iter().position(|c| *c == name).unwrap()];
        assert_eq!(at("cycle"), "7");
        assert_eq!(at("hqp_failed_levels"), "5");
        assert_eq!(at("speed"), "0.250");
    }
}
