//! Deterministic pseudo-random states for the model's unit tests (SplitMix64).

use super::{RobotModel, Vector7};
use crate::params::RobotParams;

pub(crate) struct States(u64);

impl States {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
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
