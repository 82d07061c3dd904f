//! Looking up MuJoCo objects by name, with errors a user can act on.

use std::fmt;

use mujoco_rs::prelude::*;

/// A scene lacks an object the runner needs, or has it in the wrong form.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BindError {
    /// No object of this kind and name.
    Missing { kind: &'static str, name: String },
    /// The object exists but is not what the runner reads or writes.
    Wrong {
        kind: &'static str,
        name: String,
        expected: String,
    },
}

impl fmt::Display for BindError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Missing { kind, name } => write!(
                f,
                "the scene has no {kind} named {name:?} (models/README.md lists the names)"
            ),
            Self::Wrong {
                kind,
                name,
                expected,
            } => write!(f, "{kind} {name:?} must be {expected}"),
        }
    }
}

impl std::error::Error for BindError {}

fn kind_name(kind: MjtObjBase) -> &'static str {
    match kind {
        MjtObjBase::mjOBJ_SENSOR => "sensor",
        MjtObjBase::mjOBJ_ACTUATOR => "actuator",
        MjtObjBase::mjOBJ_BODY => "body",
        MjtObjBase::mjOBJ_GEOM => "geom",
        MjtObjBase::mjOBJ_SITE => "site",
        MjtObjBase::mjOBJ_JOINT => "joint",
        MjtObjBase::mjOBJ_KEY => "keyframe",
        _ => "object",
    }
}

/// The id of the object of `kind` named `name`.
pub fn id(model: &MjModel, kind: MjtObjBase, name: &str) -> Result<usize, BindError> {
    if name.contains('\0') {
        return Err(BindError::Missing {
            kind: kind_name(kind),
            name: name.to_owned(),
        });
    }
    model
        .name_to_id(kind, name)
        .ok_or_else(|| BindError::Missing {
            kind: kind_name(kind),
            name: name.to_owned(),
        })
}
