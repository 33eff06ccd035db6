//! Why a command was not carried out, the few ways of saying it that every kind of motion shares, and the
//! checks of a request's numbers that answer with them.

use super::coils::Coil;
use super::lock::Busy;
use crate::config::ConfigError;
use crate::drive::{DriveError, DriveStatus};
use cablebot_app::wire::Said;
use cablebot_shared::{GeometryError, Refusal, Vec3};

/// Why a command was not carried out. Nothing moved and nothing changed.
#[derive(Debug, thiserror::Error)]
pub enum MotionError {
    #[error(transparent)]
    Busy(#[from] Busy),
    #[error("{field}: {said}")]
    Invalid { field: String, said: Said },
    #[error("{field}: {refusal}")]
    Unreachable { field: String, refusal: Refusal },
    #[error("{field}: {said}")]
    NotFound { field: String, said: Said },
    #[error("{field}: {said}")]
    NotReady { field: String, said: Said },
    /// The calibration data cannot determine the robot; `said` says what to add.
    #[error("{field}: {said}")]
    Unfit { field: String, said: Said },
    #[error("coil {coil}: {error}")]
    Drive { coil: String, error: DriveError },
    #[error(transparent)]
    Config(#[from] ConfigError),
}

pub(super) fn invalid(field: &str, said: impl Into<Said>) -> MotionError {
    MotionError::Invalid {
        field: field.into(),
        said: said.into(),
    }
}

pub(super) fn not_ready(field: &str, said: impl Into<Said>) -> MotionError {
    MotionError::NotReady {
        field: field.into(),
        said: said.into(),
    }
}

/// The coil turns: stop it before this.
pub(super) fn turning(coil: &Coil) -> MotionError {
    not_ready(
        &coil.name,
        Said::CoilTurning {
            coil: coil.name.clone(),
        },
    )
}

pub(super) fn drive_error(coil: &Coil, error: DriveError) -> MotionError {
    MotionError::Drive {
        coil: coil.name.clone(),
        error,
    }
}

/// The coil's drive status if it is attached, fault-free and zeroed; otherwise why not, naming the coil.
pub(super) fn ready_status(coil: &Coil) -> Result<DriveStatus, MotionError> {
    let status = coil.drive.status();
    if !status.attached || status.error.is_some() {
        return Err(not_ready(
            &coil.name,
            Said::CoilNotReady {
                coil: coil.name.clone(),
                fault: crate::drive::status_fault(status.error.as_deref()),
            },
        ));
    }
    if !status.zeroed {
        return Err(not_ready(
            &coil.name,
            Said::CoilNotZeroed {
                coil: coil.name.clone(),
            },
        ));
    }
    Ok(status)
}

/// A planner error as the user's fault: the target (unreachable) or an input.
pub(super) fn geometry_error(error: GeometryError) -> MotionError {
    match error {
        GeometryError::Refused(refusal) => MotionError::Unreachable {
            field: "target".into(),
            refusal,
        },
        other => MotionError::Invalid {
            field: "target".into(),
            said: Said::Geometry { error: other },
        },
    }
}

/// A point of three finite numbers, or which one is not.
pub(super) fn finite_point(field: &str, p: [f64; 3]) -> Result<Vec3, MotionError> {
    for (i, value) in p.iter().enumerate() {
        if !value.is_finite() {
            return Err(invalid(&format!("{field}[{i}]"), Said::NotFiniteMetres));
        }
    }
    Ok(Vec3::new(p[0], p[1], p[2]))
}

/// `x`, `y` or `z` as an index.
pub(super) fn axis_index(axis: &str) -> Result<usize, MotionError> {
    match axis.to_ascii_lowercase().as_str() {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        other => Err(invalid("axis", format!("must be \"x\", \"y\" or \"z\", not {other:?}"))),
    }
}
