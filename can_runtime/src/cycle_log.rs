//! The per-cycle CSV (`--csv FILE`), written without allocating.

use crate::runtime::CycleRecord;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Header of the CSV.
pub const HEADER: &str = "cycle,time,late_us,work_us,status,q_hip_r,q_knee_r,q_hip_l,q_knee_l,\
dq_hip_r,dq_knee_r,dq_hip_l,dq_knee_l,pitch,pitch_rate,accel_x,accel_z,contact_r,contact_l,\
tau_hip_r,tau_knee_r,tau_hip_l,tau_knee_l,pm_hip_r,pm_knee_r,pm_hip_l,pm_knee_l\n";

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
        o.write_all(b"\n")
    }

    pub fn flush(&mut self) -> io::Result<()> {
        self.0.flush()
    }
}
