//! The byte form of an FMUstate (fmi2SerializeFMUstate): a tagged, versioned, little-endian
//! dump of a [`SavedState`]'s record, input log and speed changes that [`from_bytes`] checks
//! completely, then replays into a fresh controller (the core has no byte form; see
//! [`crate::slave`]).

use slipwalk::Sensors;

use crate::model_description::guid;
use crate::slave::{FmuError, Record, SavedState, Tuning};
use crate::state_machine::State;
use crate::variables::{N_INTEGER_OUTPUTS, N_PARAMETERS, N_REAL_INPUTS, N_REAL_OUTPUTS};

const MAGIC: &[u8; 8] = b"SLIPFMU2";

struct Writer(Vec<u8>);

impl Writer {
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn sensors(&mut self, s: &Sensors) {
        self.f64(s.time);
        for v in s.joint_pos.iter().chain(&s.joint_vel).chain(&s.imu_accel) {
            self.f64(*v);
        }
        self.f64(s.imu_pitch);
        self.f64(s.imu_pitch_rate);
        self.u8(s.contact[0] as u8 | (s.contact[1] as u8) << 1);
    }
}

/// Bytes of a state.
pub fn to_bytes(saved: &SavedState) -> Vec<u8> {
    let r = &saved.record;
    let mut w = Writer(Vec::with_capacity(128 + saved.log.len() * 105));
    w.0.extend_from_slice(MAGIC);
    w.0.extend_from_slice(guid().as_bytes());
    w.u8(r.state as u8);
    w.u8(r.initialized as u8);
    w.u8(r.stop_time.is_some() as u8);
    for v in r
        .parameters
        .values
        .iter()
        .chain(&r.inputs.real)
        .chain(&r.outputs.real)
    {
        w.f64(*v);
    }
    w.u8(r.inputs.contact[0] as u8 | (r.inputs.contact[1] as u8) << 1);
    for v in r.outputs.integer {
        w.u64(v as u32 as u64);
    }
    w.f64(r.start_time);
    w.f64(r.stop_time.unwrap_or(0.0));
    w.f64(r.time);
    w.u64(saved.log.len() as u64);
    for s in &saved.log {
        w.sensors(s);
    }
    w.u64(saved.tuned.len() as u64);
    for t in &saved.tuned {
        w.u64(t.tick);
        w.f64(t.previous);
        w.f64(t.speed);
    }
    w.0
}

struct Reader<'a>(&'a [u8]);

fn short() -> FmuError {
    FmuError::BadState("the serialized state is truncated".into())
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], FmuError> {
        if self.0.len() < n {
            return Err(short());
        }
        let (head, tail) = self.0.split_at(n);
        self.0 = tail;
        Ok(head)
    }
    fn f64(&mut self) -> Result<f64, FmuError> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().map_err(|_| short())?,
        ))
    }
    fn u64(&mut self) -> Result<u64, FmuError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().map_err(|_| short())?,
        ))
    }
    fn u8(&mut self) -> Result<u8, FmuError> {
        Ok(self.take(1)?[0])
    }
    fn flags(&mut self) -> Result<[bool; 2], FmuError> {
        let b = self.u8()?;
        if b > 3 {
            return Err(FmuError::BadState(format!("contact flags {b}")));
        }
        Ok([b & 1 != 0, b & 2 != 0])
    }
    fn array<const N: usize>(&mut self) -> Result<[f64; N], FmuError> {
        let mut a = [0.0; N];
        for v in &mut a {
            *v = self.f64()?;
        }
        Ok(a)
    }
    fn sensors(&mut self) -> Result<Sensors, FmuError> {
        let time = self.f64()?;
        let [p0, p1, p2, p3, v0, v1, v2, v3, ax, az] = self.array::<10>()?;
        Ok(Sensors {
            time,
            joint_pos: [p0, p1, p2, p3],
            joint_vel: [v0, v1, v2, v3],
            imu_accel: [ax, az],
            imu_pitch: self.f64()?,
            imu_pitch_rate: self.f64()?,
            contact: self.flags()?,
        })
    }
}

/// A state from bytes written by [`to_bytes`] of an FMU with the same interface.
pub fn from_bytes(bytes: &[u8]) -> Result<SavedState, FmuError> {
    let mut r = Reader(bytes);
    if r.take(MAGIC.len())? != MAGIC {
        return Err(FmuError::BadState("not a slipwalk FMU state".into()));
    }
    if r.take(guid().len())? != guid().as_bytes() {
        return Err(FmuError::BadState(
            "written by an FMU with another GUID".into(),
        ));
    }
    let state = State::from_code(r.u8()?).ok_or_else(|| FmuError::BadState("state code".into()))?;
    let initialized = r.u8()? != 0;
    let has_stop = r.u8()? != 0;
    let parameters = r.array::<N_PARAMETERS>()?;
    let inputs = r.array::<N_REAL_INPUTS>()?;
    let outputs = r.array::<N_REAL_OUTPUTS>()?;
    let contact = r.flags()?;
    let mut integer = [0; N_INTEGER_OUTPUTS];
    for v in &mut integer {
        *v = r.u64()? as u32 as i32;
    }
    let start_time = r.f64()?;
    let stop_time = r.f64()?;
    let time = r.f64()?;
    let n = r.u64()? as usize;
    // Each tick's record is 105 bytes, each speed change's 24, after the 8 of their count:
    // refuse lengths the buffer cannot hold before allocating.
    if n.checked_mul(105)
        .and_then(|b| b.checked_add(8))
        .is_none_or(|b| b > r.0.len())
    {
        return Err(FmuError::BadState(format!(
            "{n} ticks do not fit the buffer"
        )));
    }
    let log = (0..n).map(|_| r.sensors()).collect::<Result<Vec<_>, _>>()?;
    let m = r.u64()? as usize;
    if m.checked_mul(24) != Some(r.0.len()) {
        return Err(FmuError::BadState(format!(
            "{m} speed changes do not fit the buffer"
        )));
    }
    let tuned = (0..m)
        .map(|_| {
            Ok(Tuning {
                tick: r.u64()?,
                previous: r.f64()?,
                speed: r.f64()?,
            })
        })
        .collect::<Result<Vec<_>, FmuError>>()?;
    let record = Record {
        state,
        parameters: crate::variables::Parameters { values: parameters },
        inputs: crate::variables::Inputs {
            real: inputs,
            contact,
        },
        outputs: crate::variables::Outputs {
            real: outputs,
            integer,
        },
        start_time,
        stop_time: has_stop.then_some(stop_time),
        time,
        initialized,
        ticks: n as u64,
    };
    SavedState::replay(record, log, tuned)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slave::Slave;

    #[test]
    fn a_record_round_trips_and_corruptions_are_refused() {
        let mut s = Slave::new();
        s.set_reals(&[15, 24], &[0.3, -0.1]).unwrap();
        s.set_booleans(&[27], &[1]).unwrap();
        s.setup_experiment(0.5, Some(2.0)).unwrap();
        s.enter_initialization_mode();
        s.exit_initialization_mode().unwrap();
        s.do_step(0.5, 0.011).unwrap();
        s.set_reals(&[0], &[0.2]).unwrap();
        s.do_step(0.511, 0.004).unwrap();
        let mut saved = s.snapshot();
        assert_eq!(saved.tuned.len(), 1);
        // Both Integer outputs are written and read back in place.
        saved.record.outputs.integer = [1, 0b10111];
        let bytes = to_bytes(&saved);
        let back = from_bytes(&bytes).unwrap();
        assert_eq!(
            (back.record, &back.log, &back.tuned),
            (saved.record, &saved.log, &saved.tuned)
        );
        assert_eq!(to_bytes(&back), bytes);
        for cut in [0, 7, 20, bytes.len() - 1] {
            assert!(from_bytes(&bytes[..cut]).is_err(), "{cut}");
        }
        let mut wrong = bytes.clone();
        wrong[0] ^= 1;
        assert!(from_bytes(&wrong).is_err());
        let mut longer = bytes;
        longer.push(0);
        assert!(from_bytes(&longer).is_err());
    }
}
