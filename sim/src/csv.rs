//! The experiment's CSV tables.

use std::fmt::Write as _;

use crate::slip_experiment::{StepRecord, TickRecord};

/// `steps.csv`: one row per touchdown.
pub fn steps_table(steps: &[StepRecord]) -> String {
    let mut out = String::from(
        "n,t,v_x,v_y,h,v_x_desired,v_y_desired,h_desired,ks1,ks2,b1,b2,solve_us,status,residual\n",
    );
    for s in steps {
        let (a, d, u) = (&s.achieved, &s.desired, &s.u);
        let _ = writeln!(
            out,
            "{},{:.4},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.3},{:.3},{:.3},{:.3},{:.1},{},{:.6e}",
            s.n,
            s.t,
            a[0],
            a[1],
            a[2],
            d[0],
            d[1],
            d[2],
            u[0],
            u[1],
            u[2],
            u[3],
            s.solve_us,
            s.status.as_str(),
            s.residual
        );
    }
    out
}

/// `trajectory.csv`: one row per control tick.
pub fn trajectory_table(ticks: &[TickRecord]) -> String {
    let mut out =
        String::from("t,step,x,y,v_x,v_y,a_x,a_y,leg_length,foot_placement,swing_leg_length,k,b\n");
    for r in ticks {
        let _ = writeln!(
            out,
            "{:.4},{},{:.6},{:.6},{:.6},{:.6},{:.5},{:.5},{:.6},{:.6},{:.6},{:.3},{:.3}",
            r.t,
            r.step,
            r.x,
            r.y,
            r.vx,
            r.vy,
            r.ax,
            r.ay,
            r.leg_length,
            r.foot_placement,
            r.swing_leg_length,
            r.ks,
            r.b
        );
    }
    out
}
