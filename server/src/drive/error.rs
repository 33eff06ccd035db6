//! Errors of a drive, with a small kind so the motion service can react without knowing the backend.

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
}

impl DriveError {
    pub fn kind(&self) -> DriveErrorKind {
        match self {
            DriveError::NotDetected(_) => DriveErrorKind::NotDetected,
            DriveError::Communication(_) => DriveErrorKind::Communication,
            DriveError::Limit { .. } => DriveErrorKind::Limit,
            DriveError::Failsafe(_) => DriveErrorKind::Failsafe,
        }
    }
}
