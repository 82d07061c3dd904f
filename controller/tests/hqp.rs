//! Hierarchical QP (§3.1, Eqs. 8–11): strict priority, agreement with the closed-form
//! recursive pseudo-inverse, inequality handling, flags, backend agreement and warm start.

mod common;

use common::{Rng, random_stack, wbc_like};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use slipwalk::hqp::{HqpProblem, HqpSettings, HqpSolver, QpBackend, QpError};

fn residual(p: &HqpProblem, priority: u32, x: &DVector<f64>) -> f64 {
    p.tasks()
        .iter()
        .filter(|t| t.priority() == priority && t.enabled())
        .map(|t| (t.a() * x - t.b()).norm_squared())
        .sum::<f64>()
        .sqrt()
}

/// `M⁺ = Mᵀ (M Mᵀ)⁺` with the symmetric eigendecomposition of `M Mᵀ` (eigenvalues below
/// 1e-14 dropped). nalgebra's SVD-based `pseudo_inverse` returned a wrong right singular
/// vector for a rank-1 2×4 matrix here, so the reference avoids it. `None` when a singular
/// value lies in (1e-7, 1e-3): squaring makes this reference too inaccurate there.
fn pinv(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let eig = (m * m.transpose()).symmetric_eigen();
    let mut inv = DMatrix::zeros(m.nrows(), m.nrows());
    for (i, &l) in eig.eigenvalues.iter().enumerate() {
        if l > 1e-14 && l < 1e-6 {
            return None;
        }
        if l > 1e-14 {
            let v = eig.eigenvectors.column(i);
            inv += v * v.transpose() / l;
        }
    }
    Some(m.transpose() * inv)
}

/// `x += (A P)⁺ (b − A x)`, `P ← P − (A P)⁺ (A P)`: the closed-form recursive null-space
/// pseudo-inverse solution of an equality-only stack (one task per priority).
fn recursive_pinv(
    p: &HqpProblem,
    mut x: DVector<f64>,
    mut proj: DMatrix<f64>,
) -> Option<DVector<f64>> {
    for t in p.tasks() {
        let ap = t.a() * &proj;
        let pinv = pinv(&ap)?;
        x += &pinv * (t.b() - t.a() * &x);
        proj -= &pinv * ap;
    }
    Some(x)
}

fn stack_shape() -> impl Strategy<Value = (u64, usize, Vec<usize>, usize)> {
    (
        any::<u64>(),
        3usize..10,
        proptest::collection::vec(1usize..4, 1..5),
        0usize..12,
    )
}

fn solver(p: &HqpProblem, backend: QpBackend) -> HqpSolver {
    HqpSolver::new(p, backend, HqpSettings::default())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// (a) Strict priority: each level's residual is the same with and without the levels
    /// below it, stays at that value in the final solution, and no level raises the
    /// inequality violation the levels above accepted.
    #[test]
    fn lower_levels_never_raise_higher_residuals((seed, n, rows, m) in stack_shape()) {
        let (mut p, ids) = random_stack(&mut Rng::new(seed), n, &rows, m);
        let mut s = solver(&p, QpBackend::ActiveSet);
        let full = s.solve(&p).unwrap().clone();
        for (i, lvl) in full.levels.iter().enumerate() {
            let fin = residual(&p, lvl.priority, &full.x);
            prop_assert!((fin - lvl.residual).abs() <= 1e-8 * (1.0 + lvl.residual),
                "level {i}: residual {} at its solve, {fin} at the end", lvl.residual);
            if i > 0 {
                prop_assert!(lvl.slack_norm <= full.levels[i - 1].slack_norm + 1e-8);
            }
        }
        for cut in 1..rows.len() {
            for (t, &id) in ids.iter().enumerate() {
                p.task_mut(id).set_enabled(t < cut);
            }
            let partial = s.solve(&p).unwrap();
            for i in 0..cut {
                let (a, b) = (partial.levels[i].residual, full.levels[i].residual);
                prop_assert!((a - b).abs() <= 1e-7 * (1.0 + b),
                    "level {i}: {a} with levels < {cut} only, {b} with all");
            }
        }
    }

    /// (b) Equality-only stacks equal the recursive null-space pseudo-inverse solution (to 1e-8
/// relative to ‖x‖∞ where that exceeds 1: random stacks can be ill-conditioned).
    #[test]
    fn equality_stack_matches_recursive_pseudo_inverse((seed, n, rows, _m) in stack_shape()) {
        let (p, _) = random_stack(&mut Rng::new(seed), n, &rows, 0);
        let x = solver(&p, QpBackend::ActiveSet).solve(&p).unwrap().x.clone();
        let expect = recursive_pinv(&p, DVector::zeros(n), DMatrix::identity(n, n));
        prop_assume!(expect.is_some());
        let expect = expect.unwrap();
        prop_assert!((&x - &expect).amax() < 1e-8 * expect.amax().max(1.0), "{x} vs {expect}");
    }

    /// (b) The same with a closed-form top level (X_1*, Z_1), Z_1 not orthonormal.
    #[test]
    fn closed_form_top_matches_recursive_pseudo_inverse((seed, n, rows, _m) in stack_shape()) {
        let mut rng = Rng::new(seed);
        let (p, _) = random_stack(&mut rng, n, &rows, 0);
        let x1 = rng.vector(n);
        let z1 = rng.matrix(n, n - 1);
        let x = solver(&p, QpBackend::ActiveSet).solve_with_top(&p, &x1, &z1).unwrap().x.clone();
        let z1_pinv = pinv(&z1.transpose()).map(|m| m.transpose());
        prop_assume!(z1_pinv.is_some());
        let expect = recursive_pinv(&p, x1, &z1 * z1_pinv.unwrap());
        prop_assume!(expect.is_some());
        let expect = expect.unwrap();
        prop_assert!((&x - &expect).amax() < 1e-8 * expect.amax().max(1.0), "{x} vs {expect}");
    }

    /// (c) Feasible inequalities hold: with a feasible closed-form top level at every level,
    /// and in the plain solve when the first task is compatible with them.
    #[test]
    fn feasible_inequalities_hold((seed, n, rows, m) in stack_shape()) {
        let mut rng = Rng::new(seed);
        let (mut p, ids) = random_stack(&mut rng, n, &rows, m.max(1));
        let x0 = rng.vector(n) * 0.1;
        {
            let (c, d) = p.inequalities_mut();
            let cx = &*c * &x0;
            for j in 0..d.len() {
                d[j] = cx[j] + 0.05 * rng.unit().abs();
            }
        }
        let z1 = rng.matrix(n, n - 1);
        let mut s = solver(&p, QpBackend::ActiveSet);
        let sol = s.solve_with_top(&p, &x0, &z1).unwrap();
        prop_assert!(p.max_violation(&sol.x) < 1e-8, "violation {}", p.max_violation(&sol.x));
        let b0 = p.task(ids[0]).a() * &x0;
        *p.task_mut(ids[0]).b_mut() = b0;
        let sol = s.solve(&p).unwrap();
        prop_assert!(p.max_violation(&sol.x) < 1e-8, "violation {}", p.max_violation(&sol.x));
    }
}

/// Active set vs clarabel on 300 random stacks: per-level objective and violation to 1e-6,
/// and the solution when the stack leaves no freedom (unique solution). clarabel (interior
/// point) can stall on degenerate levels without a strict interior; such cases are counted,
/// must stay rare, and are printed.
#[test]
fn active_set_agrees_with_clarabel_on_random_stacks() {
    let (mut compared, mut unique, mut reference_failed) = (0, 0, 0);
    for seed in 0..300u64 {
        let mut rng = Rng::new(seed);
        let n = 3 + rng.below(7);
        let rows: Vec<usize> = (0..1 + rng.below(4)).map(|_| 1 + rng.below(3)).collect();
        let m = rng.below(12);
        let (p, _) = random_stack(&mut rng, n, &rows, m);
        let a = solver(&p, QpBackend::ActiveSet).solve(&p).unwrap().clone();
        let Ok(c) = solver(&p, QpBackend::Clarabel).solve(&p).cloned() else {
            reference_failed += 1;
            println!("seed {seed}: clarabel failed");
            continue;
        };
        compared += 1;
        for (la, lc) in a.levels.iter().zip(&c.levels) {
            assert!(
                (la.objective - lc.objective).abs() <= 1e-6 * (1.0 + lc.objective),
                "seed {seed}: objective {} vs {}",
                la.objective,
                lc.objective
            );
            assert!((la.slack_norm - lc.slack_norm).abs() <= 1e-6, "seed {seed}");
        }
        let free = a.levels.last().map_or(n, |l| l.null_dim_in - l.rank);
        if free == 0 {
            unique += 1;
            assert!(
                (&a.x - &c.x).amax() <= 1e-6 * c.x.amax().max(1.0),
                "seed {seed}: {} vs {}",
                a.x,
                c.x
            );
        }
    }
    println!("compared {compared}, unique {unique}, clarabel failed {reference_failed}");
    assert!(reference_failed <= 3 && unique >= 30);
}

/// The same comparison on the WBC-shaped stack with its closed-form top level, where the
/// stack leaves no freedom, so the solutions must agree.
#[test]
fn active_set_agrees_with_clarabel_on_wbc_stacks() {
    let mut active_seen = 0;
    for seed in 0..40 {
        let (p, x1, z1) = wbc_like(&mut Rng::new(seed));
        let a = solver(&p, QpBackend::ActiveSet)
            .solve_with_top(&p, &x1, &z1)
            .unwrap()
            .clone();
        let c = solver(&p, QpBackend::Clarabel)
            .solve_with_top(&p, &x1, &z1)
            .unwrap()
            .clone();
        for (la, lc) in a.levels.iter().zip(&c.levels) {
            assert!((la.objective - lc.objective).abs() <= 1e-6 * (1.0 + lc.objective));
            active_seen += la.active_constraints;
        }
        assert!(p.max_violation(&a.x) < 1e-8);
        assert!(
            (&a.x - &c.x).amax() <= 1e-6 * c.x.amax().max(1.0),
            "seed {seed}: {} vs {}",
            a.x,
            c.x
        );
    }
    assert!(
        active_seen > 40,
        "the WBC-like stacks should have active inequalities"
    );
}

/// (d) Contradictory inequalities (x₀ ≤ −1 and x₀ ≥ 1) give positive slack, not an error,
/// and no later level raises it.
#[test]
fn infeasible_inequalities_give_positive_slack() {
    let mut p = HqpProblem::new(3, 2);
    let t0 = p.add_task("first", 0, 1).unwrap();
    let t1 = p.add_task("second", 1, 2).unwrap();
    p.task_mut(t0).a_mut().copy_from_slice(&[0.0, 1.0, 0.0]);
    p.task_mut(t0).b_mut()[0] = 1.0;
    *p.task_mut(t1).a_mut() = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    *p.task_mut(t1).b_mut() = DVector::from_vec(vec![5.0, 2.0]);
    {
        let (c, d) = p.inequalities_mut();
        *c = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, -1.0, 0.0, 0.0]);
        *d = DVector::from_vec(vec![-1.0, -1.0]);
    }
    for backend in [QpBackend::ActiveSet, QpBackend::Clarabel] {
        let mut s = solver(&p, backend);
        let sol = s.solve(&p).unwrap();
        // min over x₀ of (x₀+1)⁺² + (1−x₀)⁺² is 2 at x₀ = 0: slack norm √2.
        for lvl in &sol.levels {
            assert!(
                (lvl.slack_norm - 2f64.sqrt()).abs() < 1e-6,
                "{backend}: {lvl:?}"
            );
        }
        assert!(sol.x[0].abs() < 1e-6 && (sol.x[1] - 1.0).abs() < 1e-9);
        assert!((sol.x[2] - 2.0).abs() < 1e-6);
        // A violating closed-form top level: slack stays, bounded by what X_1* violates.
        let x1 = DVector::from_vec(vec![3.0, 0.0, 0.0]);
        let sol = s.solve_with_top(&p, &x1, &DMatrix::identity(3, 3)).unwrap();
        assert!(
            sol.levels
                .iter()
                .all(|l| l.slack_norm > 0.0 && l.slack_norm <= 4.0 + 1e-9)
        );
    }
}

/// (e) Rank-deficient levels and an exhausted null space are flagged and handled.
#[test]
fn rank_deficiency_and_exhausted_null_space_are_flagged() {
    let mut rng = Rng::new(7);
    let mut p = HqpProblem::new(4, 0);
    let top = p.add_task("top", 0, 3).unwrap();
    let dup = p.add_task("duplicate", 1, 2).unwrap();
    let rest = p.add_task("rest", 2, 2).unwrap();
    let late = p.add_task("late", 3, 1).unwrap();
    let a_top = rng.matrix(3, 4);
    *p.task_mut(top).a_mut() = a_top.clone();
    *p.task_mut(top).b_mut() = rng.vector(3);
    // Level 2 repeats a row of level 1 (conflict) and adds a row dependent on level 1's.
    let mut a_dup = DMatrix::zeros(2, 4);
    a_dup.row_mut(0).copy_from(&a_top.row(0));
    a_dup
        .row_mut(1)
        .copy_from(&(a_top.row(1) * 2.0 - a_top.row(2)));
    *p.task_mut(dup).a_mut() = a_dup;
    *p.task_mut(dup).b_mut() = rng.vector(2);
    // Two equal rows in one task: rank 1, and it consumes the last free direction.
    let r = rng.matrix(1, 4);
    *p.task_mut(rest).a_mut() = DMatrix::from_fn(2, 4, |_, j| r[(0, j)]);
    *p.task_mut(rest).b_mut() = DVector::from_vec(vec![1.0, 3.0]);
    *p.task_mut(late).a_mut() = rng.matrix(1, 4);
    *p.task_mut(late).b_mut() = rng.vector(1);
    for backend in [QpBackend::ActiveSet, QpBackend::Clarabel] {
        let mut s = solver(&p, backend);
        let sol = s.solve(&p).unwrap();
        let l = &sol.levels;
        assert!(!l[0].rank_deficient && l[0].rank == 3 && l[0].residual < 1e-12);
        assert!(l[1].rank_deficient && l[1].rank == 0 && l[1].null_dim_in == 1);
        assert!(l[2].rank_deficient && l[2].rank == 1);
        // The two equal rows ask for 1 and 3: the least-squares compromise is 2.
        assert!((l[2].residual - 2f64.sqrt()).abs() < 1e-9, "{:?}", l[2]);
        assert!(l[3].null_space_exhausted && l[3].null_dim_in == 0);
        assert!((l[3].residual - residual(&p, 3, &sol.x)).abs() < 1e-12);
    }
}

/// A level whose QP fails (here: two bounds to activate, one active-set iteration allowed)
/// keeps the solution of the levels above, and is flagged.
#[test]
fn a_failed_level_keeps_the_solution_above_and_is_flagged() {
    let mut p = HqpProblem::new(3, 2);
    let first = p.add_task("first", 0, 1).unwrap();
    let second = p.add_task("second", 1, 2).unwrap();
    p.task_mut(first).a_mut().copy_from_slice(&[1.0, 0.0, 0.0]);
    p.task_mut(first).b_mut()[0] = 2.0;
    *p.task_mut(second).a_mut() = DMatrix::from_row_slice(2, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
    *p.task_mut(second).b_mut() = DVector::from_vec(vec![5.0, 5.0]);
    {
        let (c, d) = p.inequalities_mut();
        *c = DMatrix::from_row_slice(2, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        *d = DVector::from_vec(vec![1.0, 1.0]);
    }
    let solved = solver(&p, QpBackend::ActiveSet).solve(&p).unwrap().clone();
    assert_eq!(solved.failed_levels(), 0);
    assert!((solved.x - DVector::from_vec(vec![2.0, 1.0, 1.0])).norm() < 1e-9);
    let mut settings = HqpSettings::default();
    settings.active_set.max_iterations = 1;
    let mut limited = HqpSolver::new(&p, QpBackend::ActiveSet, settings);
    let sol = limited.solve(&p).unwrap();
    assert_eq!(sol.failed_levels(), 0b10, "{:?}", sol.levels);
    assert_eq!(sol.levels[1].failed, Some(QpError::MaxIterations(1)));
    assert!((&sol.x - DVector::from_vec(vec![2.0, 0.0, 0.0])).norm() < 1e-9);
}

/// Warm start: the same problem again needs no active-set change, a slightly perturbed one at
/// most one per level.
#[test]
fn warm_start_needs_at_most_one_change_after_a_small_perturbation() {
    let mut total_active = 0;
    for seed in 0..20 {
        let mut rng = Rng::new(100 + seed);
        let (p, x1, z1) = wbc_like(&mut rng);
        let mut s = solver(&p, QpBackend::ActiveSet);
        s.solve_with_top(&p, &x1, &z1).unwrap();
        let again = s.solve_with_top(&p, &x1, &z1).unwrap();
        total_active += again
            .levels
            .iter()
            .map(|l| l.active_constraints)
            .sum::<usize>();
        assert!(
            again.levels.iter().all(|l| l.active_set_changes == 0),
            "{again:?}"
        );
        // X_1* = [q̈₀, 0, 0] (Eq. 16) moves in q̈₀ only.
        let mut x1p = x1.clone();
        for k in 0..7 {
            x1p[k] += 1e-4 * rng.unit();
        }
        let z1p = &z1 + rng.matrix(18, 11) * 1e-4;
        let perturbed = s.solve_with_top(&p, &x1p, &z1p).unwrap();
        for l in &perturbed.levels {
            assert!(l.active_set_changes <= 1, "seed {seed}: {l:?}");
        }
    }
    assert!(
        total_active >= 20,
        "the stacks should have active inequalities"
    );
}
