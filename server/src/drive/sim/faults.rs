//! Faults a test (or a curious teacher) can inject into a simulated stepper.

use crate::drive::DriveError;
use std::time::Duration;

/// Pending faults of one simulated stepper.
#[derive(Debug, Default, Clone)]
pub struct Faults {
    /// The next command fails with this error and changes nothing.
    pub fail_next: Option<DriveError>,
    /// Every command waits this long before it is taken (a slow USB link).
    pub reply_delay: Duration,
}
