//! Random HQP stacks shared by the HQP tests and bench (deterministic from a seed).
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};
use slipwalk::hqp::{HqpProblem, TaskId};

#[path = "../support/splitmix.rs"]
mod splitmix;

/// The tests' generator ([`splitmix::SplitMix64`]), seeded through the golden-ratio constant.
pub struct Rng(splitmix::SplitMix64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(splitmix::SplitMix64(seed ^ 0x9E37_79B9_7F4A_7C15))
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }
    /// Uniform in [−1, 1).
    pub fn unit(&mut self) -> f64 {
        self.0.uniform(-1.0, 1.0)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| self.unit())
    }
    pub fn vector(&mut self, r: usize) -> DVector<f64> {
        DVector::from_fn(r, |_, _| self.unit())
    }
}

/// A random stack: `vars` variables, levels of the given rows (priorities 0, 1, …), and
/// `ineqs` random inequality rows `C x ≤ d` with `d` from `margin` around a random point x0
/// (negative margins make rows violated at x0).
pub fn random_stack(
    rng: &mut Rng,
    vars: usize,
    rows: &[usize],
    ineqs: usize,
) -> (HqpProblem, Vec<TaskId>) {
    let mut p = HqpProblem::new(vars, ineqs);
    let mut ids = Vec::new();
    for (i, &r) in rows.iter().enumerate() {
        let id = p.add_task(format!("task{i}"), i as u32, r).unwrap();
        ids.push(id);
        let t = p.task_mut(id);
        *t.a_mut() = rng.matrix(r, vars);
        *t.b_mut() = rng.vector(r) * 2.0;
    }
    let x0 = rng.vector(vars) * 0.3;
    let (c, d) = p.inequalities_mut();
    *c = rng.matrix(ineqs, vars);
    for j in 0..ineqs {
        let cx: f64 = (0..vars).map(|k| c[(j, k)] * x0[k]).sum();
        d[j] = cx + 0.2 * rng.unit().abs();
    }
    (p, ids)
}

/// The WBC's shape (§3.4): X = [q̈ (7), τ (7), F (4)], a closed-form top level with an 18×11
/// Z_1 (Eq. 16, X_1* = [q̈₀, 0, 0]), levels of 4/3/2/2 rows (11/7/4/2 unknowns) and 20
/// inequality rows: torque limits on the 4 actuated joints (8), zero floating-base torques
/// (±τ_b ≤ 0, 6), friction |F_x| ≤ μ F_z per foot (4) and F_z ≥ 0 per foot (2).
pub fn wbc_like(rng: &mut Rng) -> (HqpProblem, DVector<f64>, DMatrix<f64>) {
    let n = 18;
    let mut p = HqpProblem::new(n, 20);
    for (i, (name, r)) in [("contact", 4), ("com", 3), ("swing", 2), ("posture", 2)]
        .into_iter()
        .enumerate()
    {
        let id = p.add_task(name, i as u32, r).unwrap();
        let t = p.task_mut(id);
        *t.a_mut() = rng.matrix(r, n);
        *t.b_mut() = rng.vector(r) * 10.0;
    }
    let (c, d) = p.inequalities_mut();
    let mut row = 0;
    for joint in 10..14 {
        for sign in [1.0, -1.0] {
            c[(row, joint)] = sign;
            d[row] = 2.0;
            row += 1;
        }
    }
    for base in 7..10 {
        for sign in [1.0, -1.0] {
            c[(row, base)] = sign;
            d[row] = 0.0;
            row += 1;
        }
    }
    let mu = 0.7;
    for foot in 0..2 {
        let (fx, fz) = (14 + 2 * foot, 15 + 2 * foot);
        for sign in [1.0, -1.0] {
            c[(row, fx)] = sign;
            c[(row, fz)] = -mu;
            d[row] = 0.0;
            row += 1;
        }
        c[(row, fz)] = -1.0;
        d[row] = 0.0;
        row += 1;
    }
    let mut x1 = DVector::zeros(n);
    for k in 0..7 {
        x1[k] = rng.unit();
    }
    let z1 = rng.matrix(n, 11);
    (p, x1, z1)
}
