//! The drive layer: one trait for a coil's winch, and the implementations behind it.
//!
//! Everything above this layer (the motion service) speaks in motor counts (1/16 steps) through
//! [`CoilDrive`]; the winch model of the geometry layer turns counts into metres of cable.

mod coil_drive;
mod error;
mod limited;
#[cfg(feature = "phidget")]
pub mod phidget;
mod phidget_address;
pub mod sim;

pub use coil_drive::{CoilDrive, DriveEvent, DriveStatus};
pub use error::{fault_of, status_fault, DriveError, DriveErrorKind, FAILSAFE_EXPIRED, NOT_DETECTED};
pub use limited::{DriveLimits, Limited};
pub use phidget_address::PhidgetAddress;
