//! Phidget return codes in the drive layer's words.

use crate::drive::DriveError;
pub use crate::drive::{FAILSAFE_EXPIRED, NOT_DETECTED};
use phidget::ReturnCode;

/// Maps a failed library call (`action` says which, for the log and the message) to a [`DriveError`].
///
/// NotAttached and Timeout mean no board answers; Failsafe means the board's timer expired; anything else
/// carries the library's own description ("Invalid Argument", "Input/Output Error", …).
pub fn drive_error(action: &str, code: ReturnCode) -> DriveError {
    match code {
        ReturnCode::NotAttached | ReturnCode::Timeout => DriveError::NotDetected(NOT_DETECTED.to_string()),
        ReturnCode::Failsafe => DriveError::Failsafe(FAILSAFE_EXPIRED.to_string()),
        other => DriveError::Communication(format!("{action}: {other}")),
    }
}
