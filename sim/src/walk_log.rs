//! The CSV tables of a walk: `log.csv` (one row per control tick) and `steps.csv` (one row per
//! touchdown).

use std::fmt::Write as _;

use slipwalk::Status;
use slipwalk::model::Foot;

use crate::walk::{StepRecord, TickRecord};

fn status(s: Status) -> &'static str {
    match s {
        Status::Standing => "standing",
        Status::Walking => "walking",
        Status::Fault => "fault",
        Status::Stopped => "stopped",
    }
}

fn foot(f: Option<Foot>) -> &'static str {
    match f {
        Some(Foot::Right) => "right",
        Some(Foot::Left) => "left",
        None => "",
    }
}

fn row(out: &mut String, values: &[f64]) {
    for v in values {
        let _ = write!(out, ",{v:.6}");
    }
}

/// `log.csv`. With `ground_truth`, the true state's columns (`true_*`) are appended.
pub fn ticks_table(ticks: &[TickRecord], ground_truth: bool) -> String {
    let mut out = String::from(
        "t,status,step,stance,phase,ks1,ks2,b1,b2,\
         com_x,com_z,com_vx,com_vz,ref_x,ref_z,ref_vx,ref_vz,foot_target_x,foot_target_z,\
         spring_length,tau_hip_r,tau_knee_r,tau_hip_l,tau_knee_l,\
         imu_pitch,imu_pitch_rate,imu_ax,imu_az,contact_r,contact_l,tick_us,hqp_us,push_force,\
         force_r_x,force_r_z,force_l_x,force_l_z,touch_r,touch_l,hqp_failed_levels,speed_desired",
    );
    if ground_truth {
        out.push_str(
            ",true_com_x,true_com_z,true_com_vx,true_com_vz,true_pitch,true_hip_x,true_hip_z,\
             true_foot_r_x,true_foot_r_z,true_foot_l_x,true_foot_l_z",
        );
    }
    out.push('\n');
    for t in ticks {
        let d = &t.diagnostics;
        let s = &t.sensors;
        let _ = write!(
            out,
            "{:.4},{},{},{},{:.4}",
            t.time,
            status(t.status),
            d.step,
            foot(d.stance),
            d.phase
        );
        row(&mut out, &d.spring);
        row(&mut out, &d.com_estimate);
        row(&mut out, &d.com_reference);
        row(&mut out, &d.foot_target);
        row(&mut out, &[d.spring_length]);
        row(&mut out, &t.torque);
        row(
            &mut out,
            &[
                s.imu_pitch,
                s.imu_pitch_rate,
                s.imu_accel[0],
                s.imu_accel[1],
            ],
        );
        let _ = write!(
            out,
            ",{},{},{:.2},{:.2},{:.4}",
            u8::from(s.contact[0]),
            u8::from(s.contact[1]),
            t.tick_us,
            d.hqp_us,
            t.push_force
        );
        row(&mut out, &d.contact_force);
        row(&mut out, &t.touch);
        let _ = write!(out, ",{}", d.hqp_failed_levels);
        row(&mut out, &[t.desired_speed]);
        if ground_truth {
            let g = &t.truth;
            row(&mut out, &[g.com[0], g.com[1], g.com_vel[0], g.com_vel[1]]);
            row(&mut out, &[g.pitch, g.hip[0], g.hip[1]]);
            row(
                &mut out,
                &[g.feet[0][0], g.feet[0][1], g.feet[1][0], g.feet[1][1]],
            );
        }
        out.push('\n');
    }
    out
}

/// `steps.csv`: the touchdown state `X^n` and `X_d^{n+1}` are the controller's; `true_*` are
/// MuJoCo's CoM at the touchdown tick.
pub fn steps_table(steps: &[StepRecord]) -> String {
    let mut out = String::from(
        "n,t,stance,period,length,ks1,ks2,b1,b2,v_x,v_y,h,v_x_desired,v_y_desired,h_desired,\
         true_com_x,true_com_z,true_com_vx,true_com_vz,solve_status,solve_us,converged,speed_desired\n",
    );
    for s in steps {
        let td = &s.touchdown;
        let _ = write!(out, "{},{:.4},{}", s.n, s.time, foot(s.stance));
        row(&mut out, &[s.period, s.length]);
        row(&mut out, &s.spring);
        row(&mut out, &td.state);
        row(&mut out, &td.desired);
        row(&mut out, &[s.com[0], s.com[1], s.com_vel[0], s.com_vel[1]]);
        let _ = writeln!(
            out,
            ",{},{:.1},{},{:.6}",
            td.solve_status, td.solve_us, td.converged, s.desired_speed
        );
    }
    out
}
