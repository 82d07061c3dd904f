//! What the runner drives in process: anything that maps [`Sensors`] to an [`Actuation`] once
//! per 2 ms tick — the [`Controller`], or a test's stand-in. The plugin path
//! ([`crate::walk::Driver::Plugin`]) steps the controller inside MuJoCo instead.

use slipwalk::{Actuation, Controller, Sensors};

/// A 500 Hz controller as the runner sees it.
pub trait Walker {
    fn step(&mut self, sensors: &Sensors) -> Actuation;
}

impl Walker for Controller {
    fn step(&mut self, sensors: &Sensors) -> Actuation {
        Controller::step(self, sensors)
    }
}
