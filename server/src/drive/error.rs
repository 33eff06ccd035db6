//! Errors of a drive, with a small kind so the motion service can react without knowing the backend.

use cablebot_app::wire::DriveFault;

/// What went wrong, independent of the backend (as embedded-hal's `ErrorKind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum DriveErrorKind {
    /// No board answers for this coil.
    NotDetected,
    /// The board answered with a failure, or too late.
    Communication,
    /// The order breaks a limit (speed, acceleration, cable length); nothing was sent.
    Limit,
    /// The motor's safety timer expired; it must be reopened.
    Failsafe,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriveError {
    #[error("motor not detected: {0}")]
    NotDetected(String),
    #[error("communication failed: {0}")]
    Communication(String),
    #[error("{quantity} {value:.1} is beyond the limit {limit:.1}")]
    Limit {
        quantity: &'static str,
        value: f64,
        limit: f64,
    },
    #[error("the motor's failsafe expired: {0}")]
    Failsafe(String),
    /// The emergency stop's order was not taken within `ms`; it is still on its way.
    #[error("communication failed: the drive did not take the stop within {ms} ms; the order is still on its way")]
    StopNotTaken { ms: u64 },
}

impl DriveError {
    pub fn kind(&self) -> DriveErrorKind {
        match self {
            DriveError::NotDetected(_) => DriveErrorKind::NotDetected,
            DriveError::Communication(_) | DriveError::StopNotTaken { .. } => DriveErrorKind::Communication,
            DriveError::Limit { .. } => DriveErrorKind::Limit,
            DriveError::Failsafe(_) => DriveErrorKind::Failsafe,
        }
    }
}

/// The fault as the page says it (`cablebot_app::wire::DriveFault`): the backend's own words only where there
/// is no code for them (a library's error text, a fault message typed into the simulator).
pub fn fault_of(error: &DriveError) -> DriveFault {
    match error {
        DriveError::NotDetected(_) => DriveFault::NotDetected,
        DriveError::Failsafe(_) => DriveFault::FailsafeExpired,
        DriveError::Limit { quantity, value, limit } => DriveFault::Limit {
            quantity: (*quantity).to_string(),
            value: *value,
            limit: *limit,
        },
        DriveError::Communication(detail) => DriveFault::Communication { detail: detail.clone() },
        DriveError::StopNotTaken { ms } => DriveFault::StopNotTaken { ms: *ms },
    }
}

/// A drive status's error text as a fault: the two texts every backend uses have codes.
pub fn status_fault(error: Option<&str>) -> DriveFault {
    match error {
        None | Some(NOT_DETECTED) => DriveFault::NotDetected,
        Some(FAILSAFE_EXPIRED) => DriveFault::FailsafeExpired,
        Some(detail) => DriveFault::Communication { detail: detail.into() },
    }
}

/// What every backend says when no board answers for a coil.
pub const NOT_DETECTED: &str = "motor not detected";
/// What every backend says when the board's safety timer disengaged the motor.
pub const FAILSAFE_EXPIRED: &str = "failsafe expired";
