//! The SLIP planner of §2: stance dynamics (Eqs. 1–3), swing leg, foot placement (Eq. 5),
//! virtual touchdown (Eq. 6), touchdown return map (Eq. 4), stiffness optimization (Eq. 7)
//! and the per-tick CoM reference (§2.4).
//!
//! Use from a 500 Hz gait: at each touchdown call [`StiffnessOptimizer::optimize`] with the
//! measured `X^n`, its [`StepContext`], `X_d^{n+1}` ([`desired_touchdown`]) and the last `u`;
//! keep the last `u` unless it converged ([`StiffnessResult::u_or`]); then start a
//! [`ComReference`] and [`ComReference::tick`] it every control period.

pub mod foot_placement;
pub mod least_squares;
pub mod reference;
pub mod return_map;
pub mod rk4;
pub mod stance;
pub mod stiffness;
pub mod swing_leg;
pub mod touchdown;

pub use reference::{ComReference, ComSample};
pub use return_map::{
    MapError, MapJacobian, StepContext, StepPrediction, TouchdownState, predict, return_map,
};
pub use stance::{SpringParams, StanceHalf, StanceState};
pub use stiffness::{
    Infeasibility, ResidualScales, SolveStatus, StiffnessOptimizer, StiffnessResult,
    StiffnessSettings, StiffnessSolution, desired_touchdown,
};
pub use swing_leg::{LegMotion, SwingLegProfile};
