//! Editing the drum radius at run time (the Setup page): checked, under the motion lock, saved atomically,
//! then every later motion and the monitor use it.
//!
//! As with the coil coordinates, each drive keeps its count: the same counts now mean other cable lengths, so
//! the computed position moves, as on a real robot whose drums were measured again.

use super::error::{invalid, turning, MotionError};
use super::handle::MotionHandle;
use cablebot_app::wire::{MotionName, Said};
use cablebot_shared::SuspendedDesign;

/// A drum smaller than 2 mm or larger than 20 cm is a typo (metres for millimetres, a diameter for a radius).
pub const MIN_DRUM_RADIUS_M: f64 = 0.002;
pub const MAX_DRUM_RADIUS_M: f64 = 0.2;

/// The drum radius, edited.
#[derive(Clone)]
pub struct Drum {
    handle: MotionHandle,
}

impl Drum {
    pub(super) fn new(handle: MotionHandle) -> Self {
        Self { handle }
    }

    /// Gives every winch the drum radius `radius_m`. Refused without changing anything when it is not a
    /// sensible radius, or while a motion runs.
    pub async fn set_radius(&self, radius_m: f64) -> Result<(), MotionError> {
        if !radius_m.is_finite() || !(MIN_DRUM_RADIUS_M..=MAX_DRUM_RADIUS_M).contains(&radius_m) {
            return Err(invalid(
                "drum_radius_m",
                Said::DrumRadiusRange {
                    value_mm: radius_m * 1000.0,
                    min_mm: MIN_DRUM_RADIUS_M * 1000.0,
                    max_mm: MAX_DRUM_RADIUS_M * 1000.0,
                },
            ));
        }
        let handle = &self.handle;
        let held = handle.exclusive(MotionName::ChangeDrum)?;
        if let Some(coil) = handle.coils().iter().find(|coil| coil.drive.status().moving) {
            return Err(turning(coil));
        }
        let mut robot = handle.config().get().robot;
        for winch in &mut robot.winches {
            winch.drum_radius_m = radius_m;
        }
        let design =
            SuspendedDesign::new(robot.clone()).map_err(|error| invalid("drum_radius_m", Said::Geometry { error }))?;
        handle.config().update(|config| config.robot = robot)?;
        handle.replace_design(&held, design);
        handle.publish_state();
        tracing::info!(radius_m, "drum radius changed");
        Ok(())
    }
}
