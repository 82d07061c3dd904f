//! An [`Actuation`] as a flat array of numbers, for hosts that pass numbers rather than
//! structs: the MuJoCo plugin publishes its last tick in `mjData.plugin_state` this way, and
//! `slipwalk walk` reads it back (issue 6).
//!
//! Layout ([`PACKED_LEN`] values): 0 status (0 standing, 1 walking, 2 fault, 3 stopped);
//! 1–4 torques [hip_r, knee_r, hip_l, knee_l]; 5 touchdowns so far; 6 stance foot (−1 none,
//! 0 right, 1 left); 7 phase time; 8–11 spring [ks1, ks2, b1, b2]; 12–15 CoM estimate
//! [x, z, v_x, v_z]; 16–19 CoM reference; 20–21 swing-foot target [x, z]; 22 spring length;
//! 23 tick µs; 24 HQP µs; 25 touchdown on this tick (0 / 1); 26–28 its `X^n`; 29–31 its
//! `X_d^{n+1}`; 32 its solve status (0 converged, 1 iteration limit, 2 infeasible); 33 its solve
//! µs; 34–37 the WBC's contact forces [F_rx, F_rz, F_lx, F_lz]; 38 the WBC's failed QP levels
//! (bits, [`Diagnostics::hqp_failed_levels`]; 0 normally).

use crate::controller::{Actuation, Diagnostics};
use crate::gait::TouchdownReport;
use crate::io::Status;
use crate::model::Foot;
use crate::slip::SolveStatus;

/// Number of values of a packed [`Actuation`].
pub const PACKED_LEN: usize = 39;

const STATUSES: [Status; 4] = [
    Status::Standing,
    Status::Walking,
    Status::Fault,
    Status::Stopped,
];
const SOLVES: [SolveStatus; 3] = [
    SolveStatus::Converged,
    SolveStatus::IterationLimit,
    SolveStatus::Infeasible,
];

fn code<T: PartialEq>(table: &[T], value: &T) -> f64 {
    table.iter().position(|t| t == value).unwrap_or(0) as f64
}

fn decode<T: Copy>(table: &[T], value: f64) -> Option<T> {
    (value >= 0.0 && value.fract() == 0.0)
        .then(|| table.get(value as usize).copied())
        .flatten()
}

impl Actuation {
    /// The layout of the module doc.
    pub fn pack(&self) -> [f64; PACKED_LEN] {
        let d = &self.diagnostics;
        let mut p = [0.0; PACKED_LEN];
        p[0] = code(&STATUSES, &self.status);
        p[1..5].copy_from_slice(&self.torque);
        p[5] = f64::from(d.step);
        p[6] = d.stance.map_or(-1.0, |f| f.index() as f64);
        p[7] = d.phase;
        p[8..12].copy_from_slice(&d.spring);
        p[12..16].copy_from_slice(&d.com_estimate);
        p[16..20].copy_from_slice(&d.com_reference);
        p[20..22].copy_from_slice(&d.foot_target);
        p[22] = d.spring_length;
        p[23] = d.tick_us;
        p[24] = d.hqp_us;
        if let Some(t) = &d.touchdown {
            p[25] = 1.0;
            p[26..29].copy_from_slice(&t.state);
            p[29..32].copy_from_slice(&t.desired);
            p[32] = SOLVES
                .iter()
                .position(|s| s.as_str() == t.solve_status)
                .unwrap_or(2) as f64;
            p[33] = t.solve_us;
        }
        p[34..38].copy_from_slice(&d.contact_force);
        p[38] = f64::from(d.hqp_failed_levels);
        p
    }

    /// The inverse of [`Actuation::pack`]; `None` if `p` is not a packed actuation (wrong
    /// length, unknown codes, a negative or fractional count).
    pub fn unpack(p: &[f64]) -> Option<Actuation> {
        let p: &[f64; PACKED_LEN] = p.try_into().ok()?;
        let part = |from: usize| -> [f64; 4] { [p[from], p[from + 1], p[from + 2], p[from + 3]] };
        let triple = |from: usize| -> [f64; 3] { [p[from], p[from + 1], p[from + 2]] };
        let stance = match p[6] {
            -1.0 => None,
            i => Some(decode(&Foot::BOTH, i)?),
        };
        let touchdown = match p[25] {
            0.0 => None,
            1.0 => {
                let solve = decode(&SOLVES, p[32])?;
                Some(TouchdownReport {
                    state: triple(26),
                    desired: triple(29),
                    solve_status: solve.as_str(),
                    solve_us: p[33],
                    converged: solve == SolveStatus::Converged,
                })
            }
            _ => return None,
        };
        let count =
            |v: f64| (v >= 0.0 && v.fract() == 0.0 && v <= f64::from(u32::MAX)).then_some(v as u32);
        let step = count(p[5])?;
        let hqp_failed_levels = count(p[38])?;
        Some(Actuation {
            torque: part(1),
            status: decode(&STATUSES, p[0])?,
            diagnostics: Diagnostics {
                step,
                stance,
                phase: p[7],
                spring: part(8),
                com_estimate: part(12),
                com_reference: part(16),
                foot_target: [p[20], p[21]],
                spring_length: p[22],
                contact_force: part(34),
                touchdown,
                tick_us: p[23],
                hqp_us: p[24],
                hqp_failed_levels,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn walking() -> Actuation {
        Actuation {
            torque: [1.0, -2.0, 3.5, -4.25],
            status: Status::Walking,
            diagnostics: Diagnostics {
                step: 17,
                stance: Some(Foot::Left),
                phase: 0.123,
                spring: [956.0, 1100.0, 60.0, 150.0],
                com_estimate: [1.0, 0.4, 0.3, -0.1],
                com_reference: [1.01, 0.41, 0.29, -0.05],
                foot_target: [1.1, 0.02],
                spring_length: 0.41,
                contact_force: [0.0, 0.0, -3.5, 47.25],
                touchdown: Some(TouchdownReport {
                    state: [0.31, -0.2, 0.4],
                    desired: [0.3, 0.0, 0.4],
                    solve_status: "iteration_limit",
                    solve_us: 140.5,
                    converged: false,
                }),
                tick_us: 150.0,
                hqp_us: 11.0,
                hqp_failed_levels: 0b10100,
            },
        }
    }

    #[test]
    fn pack_then_unpack_is_the_identity() {
        let a = walking();
        assert_eq!(Actuation::unpack(&a.pack()), Some(a));
        let standing = Actuation::default();
        assert_eq!(Actuation::unpack(&standing.pack()), Some(standing));
        let mut converged = walking();
        let td = converged.diagnostics.touchdown.as_mut().unwrap();
        td.solve_status = "converged";
        td.converged = true;
        assert_eq!(Actuation::unpack(&converged.pack()), Some(converged));
    }

    #[test]
    fn malformed_arrays_are_rejected() {
        let p = walking().pack();
        assert!(Actuation::unpack(&p[..PACKED_LEN - 1]).is_none());
        for (index, bad) in [
            (0, 7.0),
            (0, 0.5),
            (5, -1.0),
            (6, 2.0),
            (25, 0.5),
            (32, 3.0),
            (38, -1.0),
            (38, 1.5),
        ] {
            let mut q = p;
            q[index] = bad;
            assert!(Actuation::unpack(&q).is_none(), "index {index} = {bad}");
        }
    }
}
