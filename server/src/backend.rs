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
