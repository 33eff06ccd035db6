//! Which drives the server gets: simulated (the default) or Phidget boards.

use crate::config::Config;
use crate::drive::sim::{SimClock, SimStepper};
use crate::drive::CoilDrive;
use crate::drive::Limited;
use crate::motion::Coil;
use cablebot_shared::{lowest_point_in_balls, RobotDesign, SlackAwareSolution, SuspendedDesign, Vec3};
use std::sync::Arc;

/// Largest `--sim-coil-error-m` (m): beyond it the true robot is another robot.
pub const MAX_SIM_COIL_ERROR_M: f64 = 0.2;

/// Direction of each coil's error, in units of `--sim-coil-error-m`, A first (repeated past 8 coils).
/// A keeps its x and y and B its y: they fix the frame (A at the origin, B on +x), which a calibration
/// keeps as configured; every other coordinate is off.
const COIL_ERROR_PATTERN: [[f64; 3]; 8] = [
    [0.0, 0.0, 0.5],
    [0.8, 0.0, -0.6],
    [-0.7, 0.9, 0.4],
    [0.6, -0.8, -0.5],
    [0.5, 0.7, 0.3],
    [-0.6, -0.5, 0.6],
    [0.9, 0.4, -0.3],
    [-0.4, 0.8, 0.5],
];

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// Simulated steppers that behave like Phidget ones; the platform starts zeroed at the home point.
    Sim,
    /// Phidget stepper boards (1063, STC100x) at the addresses of the configuration's `[phidget]` table. Needs a
    /// build with `--features phidget`; every coil starts not zeroed (the boards forget their zero).
    Phidget,
}

/// The simulated robot's steppers, kept for tests and fault injection, and its true geometry.
pub struct SimRobot {
    pub clock: SimClock,
    /// The true coils differ from the configured ones (`--sim-coil-error-m` ≠ 0): keep cables taut at rest.
    pub keeps_taut: bool,
    pub steppers: Vec<Arc<SimStepper>>,
    /// Where the simulated coils really are (the configured ones moved by `--sim-coil-error-m`) and the
    /// winches at start: the simulated cables hang the platform by this geometry, whatever the configuration
    /// says. A calibration changes the configuration, never this.
    pub truth: SuspendedDesign,
}

impl SimRobot {
    /// The configured design with every coil moved by its deterministic error (`error_m` × the pattern).
    pub fn true_design(design: &SuspendedDesign, error_m: f64) -> Result<SuspendedDesign, String> {
        if !error_m.is_finite() || error_m.abs() > MAX_SIM_COIL_ERROR_M {
            return Err(format!(
                "--sim-coil-error-m {error_m} is not between -{MAX_SIM_COIL_ERROR_M} and {MAX_SIM_COIL_ERROR_M} m"
            ));
        }
        let mut config = design.config().clone();
        for (i, coil) in config.coils.iter_mut().enumerate() {
            let [x, y, z] = COIL_ERROR_PATTERN[i % COIL_ERROR_PATTERN.len()];
            *coil += Vec3::new(x, y, z) * error_m;
        }
        SuspendedDesign::new(config).map_err(|error| format!("--sim-coil-error-m {error_m}: {error}"))
    }

    /// The simulated cables' lengths (m) from the shafts through the true winches.
    fn true_lengths(&self) -> Option<Vec<f64>> {
        self.steppers
            .iter()
            .zip(self.truth.winches())
            .map(|(stepper, winch)| winch.steps_to_length(stepper.true_shaft()).ok())
            .collect()
    }

    /// Where the simulated platform really hangs: the lowest point the true coils and the simulated cables
    /// allow, with each cable's slack (m; 0 when taut). `None` if the cables cannot meet.
    pub fn true_platform(&self) -> Option<SlackAwareSolution> {
        lowest_point_in_balls(self.truth.coils(), &self.true_lengths()?).ok()
    }

    /// Four cables over-constrain three coordinates: lengths planned with coils that are not the true ones
    /// leave a cable slack. While every motor is at rest, wind each slack cable in until it is taut, as
    /// winches in torque mode do (Hangprinter calibrates that way), so every recorded count is a true
    /// distance. Returns whether a shaft turned.
    pub fn take_up_slack(&self) -> bool {
        if self.steppers.iter().any(|s| {
            let status = s.status();
            status.moving || !status.attached
        }) {
            return false;
        }
        let Some(solution) = self.true_platform() else {
            return false;
        };
        let mut turned = false;
        for ((stepper, winch), anchor) in self.steppers.iter().zip(self.truth.winches()).zip(self.truth.coils()) {
            let taut = (solution.position - anchor).norm();
            let Ok(shaft) = winch.length_to_steps(taut) else {
                continue;
            };
            // Less than a count of slack is the counts' own rounding.
            if (shaft - stepper.true_shaft()).abs() >= 1.0 {
                turned |= stepper.take_up(shaft.round());
            }
        }
        turned
    }

    /// With a true geometry that differs from the configured one, keeps the cables taut at rest
    /// ([`SimRobot::take_up_slack`]) every 20 ms for as long as the server runs. It holds the motion lock
    /// for those microseconds, so it never turns a shaft under a running motion's plan.
    pub fn spawn_slack_keeper(robot: Arc<SimRobot>, service: crate::motion::MotionService) {
        tokio::spawn(async move {
            let mut tick = tokio::time::interval(std::time::Duration::from_millis(20));
            loop {
                tick.tick().await;
                // The monitor publishes the new counts within 20 ms; no file write under the lock.
                if let Ok(_guard) = service.handle().exclusive(cablebot_app::wire::MotionName::TakeUpSlack) {
                    robot.take_up_slack();
                }
            }
        });
    }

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
/// can move as soon as the server is up. With `coil_error_m` ≠ 0 the true coils differ from the configured
/// ones ([`SimRobot::true_design`]): the platform hangs at home by the true geometry, and the configured one
/// sees it elsewhere, with a residual.
pub fn simulated(
    config: &Config,
    design: &SuspendedDesign,
    time_scale: f64,
    coil_error_m: f64,
) -> Result<(Vec<Coil>, SimRobot), String> {
    let truth = SimRobot::true_design(design, coil_error_m)?;
    let clock = SimClock::new(time_scale);
    let mut coils = Vec::new();
    let mut steppers = Vec::new();
    for (i, (shaft, winch)) in SimRobot::home_shafts(&truth)
        .into_iter()
        .zip(design.winches())
        .enumerate()
    {
        let stepper = Arc::new(SimStepper::new(clock.clone(), shaft, true));
        let limits = Coil::drive_limits(winch, &config.motion);
        coils.push(Coil::new(i, Arc::new(Limited::new(stepper.clone(), limits)), *winch));
        steppers.push(stepper);
    }
    Ok((
        coils,
        SimRobot {
            clock,
            keeps_taut: coil_error_m != 0.0,
            steppers,
            truth,
        },
    ))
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
