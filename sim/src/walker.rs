//! What the runner drives in process: anything that maps [`Sensors`] to an [`Actuation`] once
//! per 2 ms tick — the [`Controller`], or a test's stand-in. The plugin path
//! ([`crate::walk::Driver::Plugin`]) steps the controller inside MuJoCo instead.

use slipwalk::{Actuation, Controller, Sensors};

/// A 500 Hz controller as the runner sees it.
pub trait Walker {
    fn step(&mut self, sensors: &Sensors) -> Actuation;

    /// A new desired speed (m/s) while running (`--speed-change`); an error if the walker
    /// takes none or refuses this one.
    fn set_speed(&mut self, speed: f64) -> Result<(), String> {
        Err(format!(
            "this walker takes no speed change (asked for {speed} m/s)"
        ))
    }
}

impl Walker for Controller {
    fn step(&mut self, sensors: &Sensors) -> Actuation {
        Controller::step(self, sensors)
    }

    fn set_speed(&mut self, speed: f64) -> Result<(), String> {
        Controller::set_speed(self, speed).map_err(|e| e.to_string())
    }
}
