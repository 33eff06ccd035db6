//! The hardware backend: Phidget stepper boards (1063, STC100x) through libphidget22.
//!
//! One worker thread owns every channel ([`worker`]); each coil is a [`PhidgetDrive`] that sends it commands
//! and reads a status cache kept by the worker and the library's handlers ([`state`]). A coil whose board is
//! missing reports "motor not detected" and attaches whenever the board is plugged in; every attach resets
//! the channel in the library, so the coil is not zeroed until [`CoilDrive::zero`](crate::drive::CoilDrive::zero)
//! is called again. See `docs/PHIDGET.md` for the library's behaviour.

mod drive;
mod errors;
mod state;
mod sys;
mod worker;

pub use crate::drive::PhidgetAddress;
pub use drive::PhidgetDrive;
pub use errors::{FAILSAFE_EXPIRED, NOT_DETECTED};

use crate::drive::DriveError;
use state::CoilState;
use std::sync::Arc;
use std::time::Duration;

// Keeps the test double in the link, so `-lphidget22` resolves to it in every binary built with the feature.
#[cfg(feature = "phidget-double")]
use cablebot_phidget_double as _;

/// How the backend opens, watches and protects the boards.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhidgetOptions {
    /// How long the start waits for each board to attach before going on without it.
    pub open_timeout: Duration,
    /// How often a channel that the library closed is opened again (a pending open attaches on plug-in).
    pub retry_period: Duration,
    /// Failsafe time on the boards that have one (STC100x), clamped to the board's range; `None` = off.
    /// If the server stops feeding it, the board releases the motor.
    pub failsafe: Option<Duration>,
    /// How often the worker feeds the failsafe (well under `failsafe`).
    pub failsafe_reset_period: Duration,
    /// Data interval asked of each board (clamped to its range): how often position and velocity arrive.
    pub data_interval: Option<Duration>,
    /// How often the worker refreshes the cached status from the library's getters.
    pub poll_period: Duration,
}

impl Default for PhidgetOptions {
    fn default() -> Self {
        PhidgetOptions {
            open_timeout: Duration::from_millis(500),
            retry_period: Duration::from_secs(2),
            failsafe: Some(Duration::from_millis(1000)),
            failsafe_reset_period: Duration::from_millis(250),
            data_interval: Some(Duration::from_millis(100)),
            poll_period: Duration::from_millis(50),
        }
    }
}

/// Opens one stepper channel per address (in this order) on a new worker thread, and returns the coils.
///
/// Blocks until each channel had its chance to attach: up to `options.open_timeout` per missing board, so
/// call it before serving, or from `spawn_blocking`. A missing board is not an error: its coil reports
/// `attached: false` and "motor not detected" until the board is plugged in. Wrap each drive in
/// [`Limited`](crate::drive::Limited) and share it as `Arc<dyn CoilDrive>`.
pub fn open_all(addresses: &[PhidgetAddress], options: PhidgetOptions) -> Result<Vec<PhidgetDrive>, DriveError> {
    let states: Vec<Arc<CoilState>> = addresses.iter().map(|_| Arc::new(CoilState::new())).collect();
    let coils = addresses.iter().copied().zip(states.iter().cloned()).collect();
    let worker = Arc::new(worker::spawn(coils, options)?);
    Ok(addresses
        .iter()
        .zip(states)
        .enumerate()
        .map(|(coil, (&address, state))| PhidgetDrive::new(coil, address, state, Arc::clone(&worker)))
        .collect())
}
