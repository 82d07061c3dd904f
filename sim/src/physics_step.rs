//! The runner's physics step: `mj_step` without the sensor stage.
//!
//! The runner reads the sensors only after each control tick's own `mj_forward`, so the sensor
//! evaluations inside the tick's physics steps are never read; the accelerometer's
//! post-constraint pass and the touch sensors' contact scan cost ≈ 1 µs of a 7–10 µs step on
//! the course. The first step after the tick's `mj_forward` also reuses its position and
//! velocity stages, computed at the same state. Positions and velocities come out exactly as
//! `mj_step`'s.

use mujoco_rs::prelude::*;

/// Steps a scene's physics the way `mj_step` would, skipping what the runner never reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PhysicsStep {
    integrator: i32,
}

impl PhysicsStep {
    pub fn new(model: &MjModel) -> Self {
        Self {
            integrator: model.opt().integrator,
        }
    }

    /// One step. `after_forward`: `mj_forward` already ran at this state.
    pub fn step(&self, data: &mut MjData<&MjModel>, after_forward: bool) {
        if self.integrator == MjtIntegrator::mjINT_RK4 as i32 {
            // mj_RungeKutta evaluates its own stages (and the sensors with them).
            data.step();
            return;
        }
        let skip = if after_forward {
            MjtStage::mjSTAGE_VEL
        } else {
            data.check_pos();
            data.check_vel();
            MjtStage::mjSTAGE_NONE
        };
        data.forward_skip(skip, true);
        data.check_acc();
        if self.integrator == MjtIntegrator::mjINT_EULER as i32 {
            data.euler();
        } else {
            data.implicit();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::name_binding;
    use crate::walk::{Driver, load_model};

    /// On the course's stairs under motor torques (contacts made and broken), with and without
    /// a preceding `mj_forward`, the step leaves positions and velocities exactly as `mj_step`.
    #[test]
    fn steps_exactly_as_mj_step() {
        let scene = crate::scene::resolve("course").unwrap();
        let model = load_model(&scene.path, Driver::InProcess).unwrap();
        let key = name_binding::id(&model, MjtObjBase::mjOBJ_KEY, "walk_start").unwrap();
        let stepper = PhysicsStep::new(&model);
        let mut ours = model.make_data();
        let mut reference = model.make_data();
        for data in [&mut ours, &mut reference] {
            data.reset_keyframe(key).unwrap();
            data.qvel_mut()[0] = 0.8;
        }
        let mut contacts = 0;
        for k in 0..2000 {
            let torque = 3.0 * (k as f64 * 0.01).sin();
            for data in [&mut ours, &mut reference] {
                data.ctrl_mut()[..4].copy_from_slice(&[torque, -torque, -torque, torque]);
            }
            let after_forward = k % 4 == 0;
            if after_forward {
                ours.forward();
            }
            stepper.step(&mut ours, after_forward);
            reference.step();
            assert_eq!(ours.qpos(), reference.qpos(), "step {k}");
            assert_eq!(ours.qvel(), reference.qvel(), "step {k}");
            contacts += reference.contact().len();
        }
        assert!(contacts > 0, "the robot never touched the ground");
    }
}
