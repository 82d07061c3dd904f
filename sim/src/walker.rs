//! What the runner drives: anything that maps [`Sensors`] to an [`Actuation`] once per 2 ms
//! tick — the in-process [`Controller`], and later the MuJoCo-plugin path beside it.

use slipwalk::{Actuation, Controller, Sensors};

/// A 500 Hz controller as the runner sees it.
pub trait Walker {
    fn step(&mut self, sensors: &Sensors) -> Actuation;
    fn reset(&mut self);
}

impl Walker for Controller {
    fn step(&mut self, sensors: &Sensors) -> Actuation {
        Controller::step(self, sensors)
    }

    fn reset(&mut self) {
        Controller::reset(self);
    }
}
