//! The MuJoCo actuator plugin `slipwalk.walker` (issue 6).
//!
//! Not written yet: this crate will build `libslipwalk_mujoco.so`, which registers the
//! plugin at load time and drives a robot's 4 joint actuators with `slipwalk::Controller`.
