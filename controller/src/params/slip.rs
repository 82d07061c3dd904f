//! SLIP planner and gait parameters (paper §2, §2.4 and §4.1 / Table 3).
//!
//! Two presets: [`SlipParams::fig4`] (the numerical experiment of §2.4, Fig. 4) and
//! [`SlipParams::walking_robot`] (the 4.87 kg planar robot of §4.1). Values the paper does not
//! give (the swing leg's maximum contraction `l_ret`, the bounds on `u`, the solver tolerances)
//! are our choices and say so.

use nalgebra::SVector;

/// Gains of the foot-placement law, Eq. 5 (Table 3: `[K_vx, K_px, K_Ix] = [0.12, 0.2, 0.1]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPlacementGains {
    /// Velocity feed-forward `K_vx` (s).
    pub k_v: f64,
    /// Velocity feedback `K_px` (s).
    pub k_p: f64,
    /// Position feedback `K_Ix` (dimensionless).
    pub k_i: f64,
}

impl Default for FootPlacementGains {
    fn default() -> Self {
        Self {
            k_v: 0.12,
            k_p: 0.2,
            k_i: 0.1,
        }
    }
}

/// Box bounds on `u = [ks1, ks2, b1, b2]` for the stiffness optimization (Eq. 7). Our choice:
/// stiffness 100–60 000 N/m (the paper's §4.1 values lie well inside), damping 0–500 N·s/m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringBounds {
    pub lower: SVector<f64, 4>,
    pub upper: SVector<f64, 4>,
}

impl Default for SpringBounds {
    fn default() -> Self {
        Self {
            lower: SVector::from([100.0, 100.0, 0.0, 0.0]),
            upper: SVector::from([60_000.0, 60_000.0, 500.0, 500.0]),
        }
    }
}

/// Everything the SLIP planner needs (§2.1–2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipParams {
    /// Point mass `m` (kg).
    pub mass: f64,
    /// Gravity `g` (m/s²).
    pub gravity: f64,
    /// Spring slack (rest) length `l_slack` (m), constant, so `l̇_slack = 0` in Eq. 2.
    pub l_slack: f64,
    /// Desired CoM height at support switch (m): 0.41 m in Fig. 4's first steps, 0.40 m in §4.1.
    pub com_height: f64,
    /// Maximum contraction of the swing leg `l_ret` (m), reached at mid-swing. Not given in the
    /// paper; our choice leaves 5 cm of foot clearance below the desired CoM height.
    pub l_ret: f64,
    /// Swing duration `T_sw` (s, Table 3: 0.3 s): the swing leg reaches `l_slack` at `T_sw`.
    pub t_swing: f64,
    /// Control period (s): 2 ms (§1, §2.4).
    pub dt: f64,
    /// Longest step the return map integrates before reporting "no touchdown" (s).
    pub max_step_duration: f64,
    /// Foot placement gains, Eq. 5.
    pub foot: FootPlacementGains,
    /// Bounds on `u`.
    pub bounds: SpringBounds,
    /// `u` before the first optimization.
    pub initial_u: SVector<f64, 4>,
}

impl SlipParams {
    /// The numerical experiment of §2.4 / Fig. 4: `m = 10 kg`, `l_slack = 0.5 m`, 2 ms period,
    /// desired CoM height 0.41 / 0.40 m. The initial `u` is the static-equilibrium stiffness
    /// `m g / (l_slack − 0.41 m)` with light damping (the paper gives none for Fig. 4).
    pub fn fig4() -> Self {
        let mass = 10.0;
        let gravity = 9.81;
        let l_slack = 0.5;
        let k_static = mass * gravity / (l_slack - 0.41);
        Self {
            mass,
            gravity,
            l_slack,
            com_height: 0.41,
            l_ret: 0.36,
            t_swing: 0.3,
            dt: 0.002,
            max_step_duration: 0.9,
            foot: FootPlacementGains::default(),
            bounds: SpringBounds::default(),
            initial_u: SVector::from([k_static, k_static, 10.0, 10.0]),
        }
    }

    /// The 4.87 kg planar robot of §4.1: `l_slack = 0.45 m`, CoM height 0.40 m at support
    /// switch, `T_sw = 0.3 s`, initial stiffness 20 000 N/m and damping 100 N·s/m.
    pub fn walking_robot() -> Self {
        Self {
            mass: 4.87,
            l_slack: 0.45,
            com_height: 0.40,
            l_ret: 0.35,
            initial_u: SVector::from([20_000.0, 20_000.0, 100.0, 100.0]),
            ..Self::fig4()
        }
    }
}

impl Default for SlipParams {
    fn default() -> Self {
        Self::walking_robot()
    }
}
