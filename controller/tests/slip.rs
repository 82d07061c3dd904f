//! SLIP planner tests (issue 2): dynamics, integration, return map, stiffness optimization.

use slipwalk::params::SlipParams;
use slipwalk::slip::{
    Infeasibility, ResidualScales, SpringParams, StanceState, StepContext, StiffnessOptimizer,
    StiffnessResult, StiffnessSettings, TouchdownState, desired_touchdown, predict, return_map,
    rk4, stance,
};

fn energy(p: &SlipParams, s: &StanceState, k: f64) -> f64 {
    let l = stance::leg_length(s);
    0.5 * p.mass * (s[2] * s[2] + s[3] * s[3])
        + p.mass * p.gravity * s[1]
        + 0.5 * k * (p.l_slack - l).powi(2)
}

#[test]
fn energy_is_conserved_without_damping() {
    let p = SlipParams::fig4();
    let u = SpringParams::new(1500.0, 1500.0, 0.0, 0.0);
    let mut s = StanceState::new(-0.05, 0.41, 0.4, 0.05);
    let e0 = energy(&p, &s, 1500.0);
    for i in 0..150 {
        s = rk4::step(&p, &s, &u, (i as f64 * p.dt, p.dt, 0.1));
        let drift = (energy(&p, &s, 1500.0) - e0).abs() / e0;
        assert!(drift < 1e-8, "tick {i}: relative drift {drift:e}");
    }
}

#[test]
fn damping_dissipates_energy() {
    let p = SlipParams::fig4();
    let u = SpringParams::new(1500.0, 1500.0, 50.0, 50.0);
    let mut s = StanceState::new(-0.05, 0.41, 0.4, 0.05);
    let e0 = energy(&p, &s, 1500.0);
    for i in 0..100 {
        s = rk4::step(&p, &s, &u, (i as f64 * p.dt, p.dt, 0.1));
    }
    assert!(energy(&p, &s, 1500.0) < e0 - 1e-3);
}

/// Integrate from `s` until `x` reaches `a` (crossing interpolated linearly in a 0.1 ms step).
fn until_x(p: &SlipParams, u: &SpringParams, mut s: StanceState, a: f64) -> StanceState {
    let dt = 1e-4;
    let mut t = 0.0;
    loop {
        let next = rk4::step(p, &s, u, (t, dt, 10.0));
        t += dt;
        if next[0] >= a {
            return s + (next - s) * ((a - s[0]) / (next[0] - s[0]));
        }
        s = next;
    }
}

#[test]
fn symmetric_stance_returns_vx() {
    // Without damping and with ks1 = ks2 the stance is time-reversible: a stance symmetric
    // about the vertical leg (entered at x = −a with the mirror image of the state it leaves
    // with at x = +a) leaves with the v_x it came in with.
    let p = SlipParams::fig4();
    let u = SpringParams::new(1200.0, 1200.0, 0.0, 0.0);
    let a = 0.04;
    let exit = until_x(&p, &u, StanceState::new(0.0, 0.41, 0.35, 0.0), a);
    let entry = StanceState::new(-a, exit[1], exit[2], -exit[3]);
    let out = until_x(&p, &u, entry, a);
    assert!(
        (out[2] - entry[2]).abs() < 1e-6,
        "v_x {} vs {}",
        out[2],
        entry[2]
    );
    assert!(
        (out[3] + entry[3]).abs() < 1e-6,
        "v_y {} vs {}",
        out[3],
        -entry[3]
    );
    assert!(
        (out[1] - entry[1]).abs() < 1e-7,
        "h {} vs {}",
        out[1],
        entry[1]
    );
}

fn setup() -> (SlipParams, TouchdownState, StepContext) {
    let p = SlipParams::fig4();
    let x = TouchdownState::new(0.3, 0.0, 0.40);
    let ctx = StepContext::start(&p, &x);
    (p, x, ctx)
}

#[test]
fn halving_the_step_changes_the_touchdown_state_by_less_than_1e_4() {
    let (p, x, ctx) = setup();
    let u = SpringParams::new(900.0, 1050.0, 40.0, 80.0);
    let target = desired_touchdown(0.28, 0.40);
    let (full, _) = return_map(&p, &x, &ctx, &u, &target).unwrap();
    let half = SlipParams {
        dt: p.dt / 2.0,
        ..p
    };
    let (fine, _) = return_map(&half, &x, &ctx, &u, &target).unwrap();
    let diff = (full.touchdown - fine.touchdown).amax();
    assert!(diff < 1e-4, "touchdown changed by {diff:e}");
    assert!((full.duration - fine.duration).abs() < 1e-4);
}

#[test]
fn jacobian_matches_finite_differences() {
    let (p, x, ctx) = setup();
    let u = SpringParams::new(900.0, 1050.0, 40.0, 80.0);
    let target = desired_touchdown(0.28, 0.40);
    let (_, jac) = return_map(&p, &x, &ctx, &u, &target).unwrap();
    for c in 0..4 {
        let d = 1e-4 * (u[c].abs() + 1.0);
        let (mut up, mut dn) = (u, u);
        up[c] += d;
        dn[c] -= d;
        let fp = return_map(&p, &x, &ctx, &up, &target).unwrap().0.touchdown;
        let fm = return_map(&p, &x, &ctx, &dn, &target).unwrap().0.touchdown;
        let fd = (fp - fm) / (2.0 * d);
        for r in 0..3 {
            let err = (fd[r] - jac.touchdown[(r, c)]).abs();
            assert!(
                err < 1e-3 * fd[r].abs() + 1e-9,
                "({r},{c}): fd {} vs {}",
                fd[r],
                jac.touchdown[(r, c)]
            );
        }
    }
}

#[test]
fn predict_is_the_return_map_without_its_jacobian() {
    let (p, x, ctx) = setup();
    let u = SpringParams::new(900.0, 1050.0, 40.0, 80.0);
    let target = desired_touchdown(0.28, 0.40);
    let (with_jacobian, _) = return_map(&p, &x, &ctx, &u, &target).unwrap();
    assert_eq!(predict(&p, &x, &ctx, &u, &target).unwrap(), with_jacobian);
}

#[test]
fn first_half_sensitivity_skips_only_zero_columns() {
    // Before midstance the (ks2, b2) columns of S are zero and are not propagated; non-zero
    // ones must be propagated like the others (compare with the general RK4 of the tangent).
    let p = SlipParams::fig4();
    let u = SpringParams::new(900.0, 1050.0, 40.0, 80.0);
    let s = StanceState::new(-0.03, 0.405, 0.3, -0.05);
    let (t, h, tm) = (0.0, p.dt, 0.1);
    let full = |sens: &rk4::Sensitivity| {
        let f = |s: &StanceState, m: &rk4::Sensitivity| {
            rk4::tangent(&p, s, m, &u, stance::StanceHalf::First)
        };
        let (k1, m1) = f(&s, sens);
        let (k2, m2) = f(&(s + k1 * (0.5 * h)), &(sens + m1 * (0.5 * h)));
        let (k3, m3) = f(&(s + k2 * (0.5 * h)), &(sens + m2 * (0.5 * h)));
        let (_, m4) = f(&(s + k3 * h), &(sens + m3 * h));
        sens + (m1 + (m2 + m3) * 2.0 + m4) * (h / 6.0)
    };
    let mut zero_second = rk4::Sensitivity::from_fn(|r, c| 0.01 * (r + 1) as f64 * (c + 1) as f64);
    zero_second.column_mut(1).fill(0.0);
    zero_second.column_mut(3).fill(0.0);
    let dense = rk4::Sensitivity::from_fn(|r, c| 0.01 * (r + 1) as f64 * (c + 2) as f64);
    for sens in [zero_second, dense] {
        let (_, fast) = rk4::step_with_sensitivity(&p, &s, &sens, &u, (t, h, tm));
        let reference = full(&sens);
        assert!((fast - reference).amax() < 1e-14, "{fast} vs {reference}");
    }
}

#[test]
fn walking_robot_converges_from_a_walk() {
    // §4.1's 4.87 kg robot, warm-started from the static-equilibrium stiffness: after a few
    // walked steps (Eq. 5's position lag built up) the steady-walk targets are reachable.
    let p = SlipParams::walking_robot();
    let opt = StiffnessOptimizer::new(p, StiffnessSettings::default());
    let k = p.mass * p.gravity / (p.l_slack - p.com_height);
    let warm = SpringParams::new(k, k, 10.0, 10.0);
    for v in [0.15, 0.25, 0.35] {
        let target = desired_touchdown(v, p.com_height);
        let (mut x, mut u) = (target, warm);
        let mut ctx = StepContext::start(&p, &x);
        for step in 0..8 {
            let result = opt.optimize(&x, &ctx, &target, &u);
            if step > 0 {
                let s = result.converged();
                assert!(s.is_some(), "v = {v}, step {step}: {result:?}");
                let s = s.unwrap();
                assert!((s.prediction.touchdown[0] - v).abs() <= 0.01);
                assert!((s.prediction.touchdown[2] - p.com_height).abs() <= 0.002);
                assert!(s.prediction.max_leg_length < p.l_slack);
            }
            u = result.u_or(&u);
            let next = predict(&p, &x, &ctx, &u, &target).unwrap();
            (x, ctx) = (next.touchdown, next.next_context);
        }
    }
}

#[test]
fn solver_finds_a_known_optimum() {
    // Pin the damping with the bounds: (ks1, ks2) are the unknowns and the target is what
    // u* reaches, so the optimum is u* with zero residual.
    let (mut p, x, ctx) = setup();
    let u_star = SpringParams::new(880.0, 1040.0, 30.0, 60.0);
    (p.bounds.lower[2], p.bounds.upper[2]) = (30.0, 30.0);
    (p.bounds.lower[3], p.bounds.upper[3]) = (60.0, 60.0);
    // The target's v_x is also Eq. 5's V_x^{n+1}: iterate to a consistent target.
    let mut target = desired_touchdown(0.28, 0.40);
    for _ in 0..20 {
        target = return_map(&p, &x, &ctx, &u_star, &target)
            .unwrap()
            .0
            .touchdown;
    }
    let reached = return_map(&p, &x, &ctx, &u_star, &target)
        .unwrap()
        .0
        .touchdown;
    assert!((reached - target).amax() < 1e-9, "target not a fixed point");
    // A tight stopping tolerance: the default stops at 0.1 scale units.
    let mut settings = StiffnessSettings::default();
    settings.solver.residual_tolerance = 1e-6;
    let opt = StiffnessOptimizer::new(p, settings);
    let r = opt.optimize(
        &x,
        &ctx,
        &target,
        &SpringParams::new(1100.0, 900.0, 0.0, 0.0),
    );
    let s = r.converged().expect("converged");
    assert!((s.u - u_star).amax() < 0.5, "{:?}", s.u);
    assert!(s.residual_norm() < 1e-3);
}

#[test]
fn bounds_hold() {
    let (mut p, x, ctx) = setup();
    p.bounds.lower = SpringParams::new(900.0, 900.0, 0.0, 0.0);
    p.bounds.upper = SpringParams::new(950.0, 950.0, 20.0, 20.0);
    let opt = StiffnessOptimizer::new(p, StiffnessSettings::default());
    let warm = SpringParams::new(5000.0, 10.0, 300.0, -4.0);
    let r = opt.optimize(&x, &ctx, &desired_touchdown(0.2, 0.39), &warm);
    let s = r.best().unwrap();
    for i in 0..4 {
        assert!(
            s.u[i] >= p.bounds.lower[i] && s.u[i] <= p.bounds.upper[i],
            "{:?}",
            s.u
        );
    }
}

#[test]
fn unreachable_target_is_reported() {
    let (p, x, ctx) = setup();
    let opt = StiffnessOptimizer::new(p, StiffnessSettings::default());
    let warm = p.initial_u;
    let r = opt.optimize(&x, &ctx, &desired_touchdown(1.5, 0.2), &warm);
    assert!(r.converged().is_none(), "{r:?}");
    assert_eq!(r.u_or(&warm), warm);
    assert!(r.residual_norm().is_none_or(|n| n > 1.0));
    let bad = TouchdownState::new(f64::NAN, 0.0, 0.4);
    assert!(matches!(
        opt.optimize(&bad, &ctx, &desired_touchdown(0.3, 0.4), &warm),
        StiffnessResult::Infeasible {
            reason: Infeasibility::NoStep(_),
            ..
        }
    ));
}

#[test]
fn leg_length_constraint_is_handled_when_active() {
    // A short slack length: without the constraint the optimum extends the leg past l_slack.
    let (mut p, x, ctx) = setup();
    p.l_slack = 0.415;
    // Landing at 0.4135 m with the foot ~3.6 cm ahead needs a leg of 0.415 m.
    let target = desired_touchdown(0.3, 0.4135);
    let warm = SpringParams::new(4000.0, 4000.0, 20.0, 20.0);
    let off = StiffnessSettings {
        scales: ResidualScales {
            leg_length: f64::INFINITY,
            ..Default::default()
        },
        ..Default::default()
    };
    let free = StiffnessOptimizer::new(p, off).optimize(&x, &ctx, &target, &warm);
    let with =
        StiffnessOptimizer::new(p, StiffnessSettings::default()).optimize(&x, &ctx, &target, &warm);
    let free_l = free.best().unwrap().prediction.max_leg_length;
    let with_l = with.best().unwrap().prediction.max_leg_length;
    assert!(
        free_l >= p.l_slack - 1e-3,
        "constraint never active: l_max {free_l}"
    );
    assert!(with_l < p.l_slack, "l_max {with_l} >= l_slack");
}
