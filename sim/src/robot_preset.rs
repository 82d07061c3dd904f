//! Which controller preset a scene's robot needs: the paper's 4.87 kg robot (Table 2) or the
//! 65 kg large robot of §4.1 (models/biped_large.xml), detected from the compiled model's mass.

use std::fmt;
use std::str::FromStr;

/// A controller preset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Robot {
    /// Table 2: 4.874 kg.
    Paper,
    /// §4.1: 1.2 m, 65 kg.
    Large,
}

impl Robot {
    /// Total mass of the preset's MJCF model (kg).
    pub fn mass(self) -> f64 {
        match self {
            Robot::Paper => 4.874,
            Robot::Large => 65.0,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Robot::Paper => "paper",
            Robot::Large => "large",
        }
    }

    /// The controller's configuration for this robot.
    pub fn config(self) -> slipwalk::Config {
        match self {
            Robot::Paper => slipwalk::Config::paper(),
            Robot::Large => slipwalk::Config::large(),
        }
    }

    /// The preset whose mass is within 25 % of `mass`, if any (the two are 13× apart).
    pub fn from_mass(mass: f64) -> Option<Robot> {
        [Robot::Paper, Robot::Large]
            .into_iter()
            .find(|r| (mass / r.mass() - 1.0).abs() <= 0.25)
    }
}

impl fmt::Display for Robot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Robot {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "paper" => Ok(Robot::Paper),
            "large" => Ok(Robot::Large),
            _ => Err(format!("unknown robot {s:?} (paper | large)")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_by_mass() {
        assert_eq!(Robot::from_mass(4.874), Some(Robot::Paper));
        assert_eq!(Robot::from_mass(65.0), Some(Robot::Large));
        assert_eq!(Robot::from_mass(20.0), None);
        assert_eq!("large".parse::<Robot>(), Ok(Robot::Large));
        assert!("huge".parse::<Robot>().is_err());
    }
}
