//! Which drives the server gets: simulated (the default) or Phidget boards.

use crate::config::Config;
use crate::drive::sim::{SimClock, SimStepper};
use crate::drive::Limited;
use crate::motion::Coil;
use cablebot_shared::{RobotDesign, SuspendedDesign};
use std::sync::Arc;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// Simulated steppers that behave like Phidget ones; the platform starts zeroed at the home point.
    Sim,
    /// Phidget stepper boards (1063, STC100x) at the addresses of the configuration's `[phidget]` table. Needs a
    /// build with `--features phidget`; every coil starts not zeroed (the boards forget their zero).
    Phidget,
}

/// The simulated robot's steppers, kept for tests and fault injection.
pub struct SimRobot {
    pub clock: SimClock,
    pub steppers: Vec<Arc<SimStepper>>,
}

impl SimRobot {
    /// Shaft counts that hang the platform at the design's home point.
    pub fn home_shafts(design: &SuspendedDesign) -> Vec<f64> {
        let home = design.home();
        design
            .coils()
            .iter()
            .zip(design.winches())
            .map(|(anchor, winch)| winch.length_to_steps((home - anchor).norm()).unwrap_or(0.0))
            .collect()
    }
}

/// Simulated coils hanging the platform at the configured home point, every coil zeroed, so the robot
/// can move as soon as the server is up.
pub fn simulated(config: &Config, design: &SuspendedDesign, time_scale: f64) -> (Vec<Coil>, SimRobot) {
    let clock = SimClock::new(time_scale);
    let mut coils = Vec::new();
    let mut steppers = Vec::new();
    for (i, (shaft, winch)) in SimRobot::home_shafts(design)
        .into_iter()
        .zip(design.winches())
        .enumerate()
    {
        let stepper = Arc::new(SimStepper::new(clock.clone(), shaft, true));
        let limits = Coil::drive_limits(winch, &config.motion);
        coils.push(Coil::new(i, Arc::new(Limited::new(stepper.clone(), limits)), *winch));
        steppers.push(stepper);
    }
    (coils, SimRobot { clock, steppers })
}

/// The message of a build without the hardware backend.
pub const NO_PHIDGET_SUPPORT: &str = "this cablebot was built without Phidget support: rebuild it with \
    `cargo build --release -p cablebot --features phidget` (libphidget22 must be installed, see docs/CONFIG.md), \
    or start it with --backend sim";

/// Phidget coils, one per configured address, each behind the limits wrapper. Blocks while each board has its
/// chance to attach (`phidget.open_timeout_ms` per missing board): call it from `spawn_blocking`. A missing
/// board is not an error: its coil reports "motor not detected" until it is plugged in.
#[cfg(feature = "phidget")]
pub fn phidget(config: &Config, design: &SuspendedDesign) -> Result<Vec<Coil>, String> {
    use crate::drive::phidget::{open_all, PhidgetOptions};
    use crate::drive::CoilDrive;
    use std::time::Duration;

    #[cfg(feature = "phidget-double")]
    plug_test_boards()?;
    let addresses = config.phidget.addresses(design.coils().len());
    let options = PhidgetOptions {
        open_timeout: Duration::from_millis(config.phidget.open_timeout_ms),
        failsafe: (config.phidget.failsafe_ms > 0).then(|| Duration::from_millis(config.phidget.failsafe_ms)),
        ..PhidgetOptions::default()
    };
    let drives = open_all(&addresses, options).map_err(|error| format!("cannot start the Phidget backend: {error}"))?;
    Ok(drives
        .into_iter()
        .zip(design.winches())
        .enumerate()
        .map(|(i, (drive, winch))| {
            let status = drive.status();
            if status.attached {
                tracing::info!(coil = %cablebot_shared::coil_name(i), address = %drive.address(), "board attached");
            } else {
                tracing::warn!(coil = %cablebot_shared::coil_name(i), address = %drive.address(), "motor not detected");
            }
            let limits = Coil::drive_limits(winch, &config.motion);
            Coil::new(i, Arc::new(Limited::new(drive, limits)), *winch)
        })
        .collect())
}

#[cfg(not(feature = "phidget"))]
pub fn phidget(_config: &Config, _design: &SuspendedDesign) -> Result<Vec<Coil>, String> {
    Err(NO_PHIDGET_SUPPORT.to_string())
}

/// Test hook of builds linked against the libphidget22 test double: `CABLEBOT_DOUBLE_BOARDS` lists boards to
/// plug in before the channels open, as `serial/hub_port/kind` separated by commas, kind `1063` or `stc1005`
/// (e.g. `500123/0/stc1005,500123/1/stc1005`).
#[cfg(feature = "phidget-double")]
fn plug_test_boards() -> Result<(), String> {
    use cablebot_phidget_double::{self as double, Address, BoardKind};

    let Ok(list) = std::env::var("CABLEBOT_DOUBLE_BOARDS") else {
        return Ok(());
    };
    for entry in list.split(',').map(str::trim).filter(|entry| !entry.is_empty()) {
        let bad = || format!("CABLEBOT_DOUBLE_BOARDS: {entry:?} is not serial/hub_port/kind (kind 1063 or stc1005)");
        let mut parts = entry.split('/');
        let serial = parts.next().and_then(|s| s.parse().ok()).ok_or_else(bad)?;
        let port = parts.next().and_then(|s| s.parse().ok()).ok_or_else(bad)?;
        let kind = match parts.next() {
            Some("1063") => BoardKind::Phidget1063,
            Some(kind) if kind.eq_ignore_ascii_case("stc1005") => BoardKind::Stc1005,
            _ => return Err(bad()),
        };
        double::plug(Address::new(serial, port), kind).map_err(|error| format!("{}: {error}", bad()))?;
        tracing::info!(serial, port, ?kind, "test double: board plugged in");
    }
    Ok(())
}
