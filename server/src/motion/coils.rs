//! A coil as the motion service sees it: its drive (behind the limits wrapper) and its winch model.

use crate::drive::{CoilDrive, DriveLimits};
use cablebot_shared::{coil_name, MotionLimits, WinchModel};
use std::sync::Arc;

/// Head-room of the drive's hard speed limit over the planner's cable speed, so streamed setpoints
/// never hit it; the planner shapes every motion, the drive limit only guards against a wild order.
const SPEED_HEADROOM: f64 = 1.5;
/// The drive's acceleration cap, as a multiple of the planned cable acceleration: per-tick setpoint
/// changes must be followed without lag.
const ACCELERATION_HEADROOM: f64 = 20.0;

#[derive(Clone)]
pub struct Coil {
    pub name: String,
    pub drive: Arc<dyn CoilDrive>,
    /// The winch at start: drive limits and single-coil speeds. Lengths use the current design's winch.
    pub winch: WinchModel,
}

impl Coil {
    pub fn new(index: usize, drive: Arc<dyn CoilDrive>, winch: WinchModel) -> Self {
        Self {
            name: coil_name(index).to_string(),
            drive,
            winch,
        }
    }

    /// The limits in counts that the wrapper enforces for this winch.
    pub fn drive_limits(winch: &WinchModel, motion: &MotionLimits) -> DriveLimits {
        let per_metre = winch
            .steps_per_metre(winch.min_length_m)
            .abs()
            .max(winch.steps_per_metre(winch.max_length_m).abs());
        let ends = [
            winch.length_to_steps(winch.min_length_m),
            winch.length_to_steps(winch.max_length_m),
        ];
        let (low, high) = match ends {
            [Ok(a), Ok(b)] => (a.min(b), a.max(b)),
            _ => (f64::MIN, f64::MAX),
        };
        DriveLimits {
            max_velocity: motion.max_cable_speed_m_s * per_metre * SPEED_HEADROOM,
            max_acceleration: motion.max_cable_accel_m_s2 * per_metre * ACCELERATION_HEADROOM,
            min_position: low,
            max_position: high,
        }
    }

    /// Counts that turn the drum by `turns` (> 0 winds): winding shortens the cable, so the count moves
    /// against the pay-out direction.
    pub fn counts_for_turns(&self, turns: f64) -> f64 {
        -turns * self.winch.steps_per_turn * self.winch.direction.sign()
    }

    /// The coil's speed alone (counts/s): the cable speed limit at the home length.
    pub fn single_speed(&self, motion: &MotionLimits) -> f64 {
        motion.max_cable_speed_m_s * self.winch.steps_per_metre(self.winch.home_length_m).abs()
    }

    /// Cable length (m) from the drive's reported count through `winch` (the current design's, which a
    /// calibration may have changed since start), `None` before zeroing or on a fault.
    pub fn length(&self, winch: &WinchModel) -> Option<f64> {
        let status = self.drive.status();
        if !status.attached || !status.zeroed {
            return None;
        }
        winch.steps_to_length(status.position).ok()
    }
}
