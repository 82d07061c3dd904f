//! Deterministic pseudo-random states for the model's unit tests (SplitMix64).

use super::{RobotModel, Vector7};
use crate::params::RobotParams;

#[path = "../../tests/support/splitmix.rs"]
mod splitmix;

pub(crate) struct States(splitmix::SplitMix64);

impl States {
    pub fn new(seed: u64) -> Self {
        Self(splitmix::SplitMix64(seed))
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }

    /// q with hip x in [-1, 1] m, z in [0.2, 1] m, angles in [-π, π]; q̇ in [-3, 3].
    pub fn next_state(&mut self) -> (Vector7, Vector7) {
        let pi = std::f64::consts::PI;
        let mut q = Vector7::zeros();
        q[0] = self.uniform(-1.0, 1.0);
        q[1] = self.uniform(0.2, 1.0);
        for i in 2..7 {
            q[i] = self.uniform(-pi, pi);
        }
        let qd = Vector7::from_fn(|_, _| self.uniform(-3.0, 3.0));
        (q, qd)
    }
}

/// Both presets' models.
pub(crate) fn models() -> [RobotModel; 2] {
    [RobotParams::table2(), RobotParams::large()]
        .map(|p| RobotModel::new(&p).expect("valid preset"))
}
