//! `--noise SEED`: Gaussian noise on the measurements, as §4.1 ("Gaussian noise and a low-pass
//! filter were added to the state values, including joint velocity, IMU data, and contact
//! force"). The runner adds the noise; the low-pass is the controller's (its estimator). The
//! paper gives no σ's; ours, of the order of an MPU6000 IMU and a differentiated joint encoder:
//!
//! | value | σ |
//! |---|---|
//! | joint velocity | 0.05 rad/s |
//! | IMU pitch | 0.005 rad |
//! | IMU pitch rate | 0.02 rad/s |
//! | IMU acceleration (x, z) | 0.1 m/s² |
//! | foot touch force (before the contact threshold) | 1 % of the robot's weight |
//!
//! Joint angles are exact (encoders). Deterministic for a seed (xoshiro256++).

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rand_distr::{Distribution, StandardNormal};

use crate::measurement::Measurement;

/// The standard deviations of the noise.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NoiseSigmas {
    pub joint_vel: f64,
    pub pitch: f64,
    pub pitch_rate: f64,
    pub accel: f64,
    /// Touch force (N).
    pub touch: f64,
}

impl NoiseSigmas {
    /// The table above for a robot of `weight` newtons, every σ times `scale`.
    pub fn for_weight(weight: f64, scale: f64) -> Self {
        Self {
            joint_vel: scale * 0.05,
            pitch: scale * 0.005,
            pitch_rate: scale * 0.02,
            accel: scale * 0.1,
            touch: scale * 0.01 * weight,
        }
    }
}

/// A seeded noise source.
#[derive(Debug, Clone)]
pub struct SensorNoise {
    pub sigmas: NoiseSigmas,
    rng: Xoshiro256PlusPlus,
}

impl SensorNoise {
    pub fn new(seed: u64, sigmas: NoiseSigmas) -> Self {
        Self {
            sigmas,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
        }
    }

    fn normal(&mut self, sigma: f64) -> f64 {
        let z: f64 = StandardNormal.sample(&mut self.rng);
        sigma * z
    }

    /// Add noise to `m` in place.
    pub fn apply(&mut self, m: &mut Measurement) {
        let s = self.sigmas;
        for v in &mut m.joint_vel {
            *v += self.normal(s.joint_vel);
        }
        m.pitch += self.normal(s.pitch);
        m.pitch_rate += self.normal(s.pitch_rate);
        for a in &mut m.accel {
            *a += self.normal(s.accel);
        }
        for f in &mut m.touch {
            *f += self.normal(s.touch);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn noisy(seed: u64, n: usize) -> Vec<Measurement> {
        let mut noise = SensorNoise::new(seed, NoiseSigmas::for_weight(48.0, 1.0));
        (0..n)
            .map(|_| {
                let mut m = Measurement::default();
                noise.apply(&mut m);
                m
            })
            .collect()
    }

    #[test]
    fn deterministic_per_seed() {
        assert_eq!(noisy(7, 50), noisy(7, 50));
        assert_ne!(noisy(7, 50), noisy(8, 50));
    }

    #[test]
    fn sigmas_as_documented() {
        let samples = noisy(1, 20_000);
        let std = |f: &dyn Fn(&Measurement) -> f64| {
            let n = samples.len() as f64;
            let mean = samples.iter().map(f).sum::<f64>() / n;
            (samples.iter().map(|m| (f(m) - mean).powi(2)).sum::<f64>() / n).sqrt()
        };
        let s = NoiseSigmas::for_weight(48.0, 1.0);
        let close = |got: f64, want: f64| (got / want - 1.0).abs() < 0.03;
        assert!(close(std(&|m| m.joint_vel[2]), s.joint_vel));
        assert!(close(std(&|m| m.pitch), s.pitch));
        assert!(close(std(&|m| m.pitch_rate), s.pitch_rate));
        assert!(close(std(&|m| m.accel[1]), s.accel));
        assert!(close(std(&|m| m.touch[0]), 0.48));
        assert!(samples.iter().all(|m| m.joint_pos == [0.0; 4]));
    }
}
