//! The one place where a coil's limits are enforced, whatever drive sits underneath.

use super::{CoilDrive, DriveError, DriveEvent, DriveStatus};
use async_trait::async_trait;
use std::sync::Mutex;
use tokio::sync::broadcast;

/// A coil's limits in motor counts, derived from its winch model and cable length range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveLimits {
    /// Fastest allowed speed, counts/s.
    pub max_velocity: f64,
    /// Largest allowed acceleration, counts/s².
    pub max_acceleration: f64,
    /// Count of the shortest allowed cable.
    pub min_position: f64,
    /// Count of the longest allowed cable.
    pub max_position: f64,
}

/// Wraps any drive and refuses orders beyond its limits before they reach it (openrr-style decorator).
///
/// Once the coil is zeroed, continuous running becomes a move to the end of the allowed range at the asked
/// speed, so a forgotten "wind" cannot pull the platform into the coil. Before zeroing the count means
/// nothing yet, so only the speed is limited.
pub struct Limited<D> {
    inner: D,
    limits: DriveLimits,
    acceleration: Mutex<f64>,
}

impl<D: CoilDrive> Limited<D> {
    pub fn new(inner: D, limits: DriveLimits) -> Self {
        Self {
            inner,
            acceleration: Mutex::new(limits.max_acceleration),
            limits,
        }
    }

    pub fn limits(&self) -> DriveLimits {
        self.limits
    }

    pub fn inner(&self) -> &D {
        &self.inner
    }

    fn check(quantity: &'static str, value: f64, low: f64, high: f64) -> Result<(), DriveError> {
        if !value.is_finite() {
            return Err(DriveError::Limit {
                quantity,
                value,
                limit: high,
            });
        }
        if value > high {
            return Err(DriveError::Limit {
                quantity,
                value,
                limit: high,
            });
        }
        if value < low {
            return Err(DriveError::Limit {
                quantity,
                value,
                limit: low,
            });
        }
        Ok(())
    }
}

#[async_trait]
impl<D: CoilDrive> CoilDrive for Limited<D> {
    async fn engage(&self, engaged: bool) -> Result<(), DriveError> {
        self.inner.engage(engaged).await
    }

    async fn set_motion_limits(&self, velocity: f64, acceleration: f64) -> Result<(), DriveError> {
        Self::check("velocity (counts/s)", velocity, 0.0, self.limits.max_velocity)?;
        Self::check(
            "acceleration (counts/s²)",
            acceleration,
            f64::MIN_POSITIVE,
            self.limits.max_acceleration,
        )?;
        self.inner.set_motion_limits(velocity, acceleration).await?;
        if let Ok(mut current) = self.acceleration.lock() {
            *current = acceleration;
        }
        Ok(())
    }

    async fn move_to(&self, target: f64) -> Result<(), DriveError> {
        if self.inner.status().zeroed {
            Self::check(
                "target position (counts)",
                target,
                self.limits.min_position,
                self.limits.max_position,
            )?;
        }
        self.inner.move_to(target).await
    }

    async fn run(&self, velocity: f64) -> Result<(), DriveError> {
        Self::check(
            "velocity (counts/s)",
            velocity,
            -self.limits.max_velocity,
            self.limits.max_velocity,
        )?;
        if !self.inner.status().zeroed {
            return self.inner.run(velocity).await;
        }
        let acceleration = self
            .acceleration
            .lock()
            .map(|a| *a)
            .unwrap_or(self.limits.max_acceleration);
        self.inner.set_motion_limits(velocity.abs(), acceleration).await?;
        let end = if velocity >= 0.0 {
            self.limits.max_position
        } else {
            self.limits.min_position
        };
        self.inner.move_to(end).await
    }

    async fn stop(&self) -> Result<(), DriveError> {
        self.inner.stop().await
    }

    async fn zero(&self, position: f64) -> Result<(), DriveError> {
        Self::check("zero position (counts)", position, f64::MIN, f64::MAX)?;
        self.inner.zero(position).await
    }

    fn status(&self) -> DriveStatus {
        self.inner.status()
    }

    fn subscribe(&self) -> broadcast::Receiver<DriveEvent> {
        self.inner.subscribe()
    }
}
