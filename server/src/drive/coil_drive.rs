//! The capability every coil drive offers, simulated or real.

use super::DriveError;
use async_trait::async_trait;
use serde::Serialize;
use tokio::sync::broadcast;

/// What a drive knows about itself, read without waiting (cached, like Phidget getters).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveStatus {
    /// The board answers (a Phidget that is plugged in and opened).
    pub attached: bool,
    /// The count is tied to the cable mark: set by [`CoilDrive::zero`], lost on every detach or restart.
    pub zeroed: bool,
    /// The motor holds its position and can move.
    pub engaged: bool,
    /// The controller's own plan says the shaft is turning (open loop: a missed step is invisible).
    pub moving: bool,
    /// Position in motor counts (1/16 steps), including the zero offset.
    pub position: f64,
    /// Velocity in counts per second, signed.
    pub velocity: f64,
    /// The last fault, in words a teacher understands ("motor not detected").
    pub error: Option<String>,
}

/// Something that happened to a drive, pushed to whoever listens (the motion service).
#[derive(Debug, Clone, PartialEq)]
pub enum DriveEvent {
    Attached,
    Detached,
    /// Arrived at the target, or stopped.
    Stopped,
    Error(String),
}

/// One coil's winch. Object-safe, so the motion service holds `Arc<dyn CoilDrive>` whatever the backend.
///
/// Units are motor counts (1/16 steps): positions in counts, velocities in counts/s, accelerations in
/// counts/s². Commands return as soon as the drive has taken them; motion happens afterwards.
#[async_trait]
pub trait CoilDrive: Send + Sync {
    /// Powers the motor (it holds position) or releases it.
    async fn engage(&self, engaged: bool) -> Result<(), DriveError>;
    /// Velocity limit (magnitude) and acceleration for the following moves.
    async fn set_motion_limits(&self, velocity: f64, acceleration: f64) -> Result<(), DriveError>;
    /// Step mode: go to this position under the current limits.
    async fn move_to(&self, target: f64) -> Result<(), DriveError>;
    /// Run mode: turn continuously at this velocity (the sign is the direction) until [`CoilDrive::stop`].
    async fn run(&self, velocity: f64) -> Result<(), DriveError>;
    /// Decelerate to a halt now and stay engaged.
    async fn stop(&self) -> Result<(), DriveError>;
    /// Declares that the shaft is now at `position` counts (the count of the cable mark): the coil is zeroed.
    async fn zero(&self, position: f64) -> Result<(), DriveError>;
    /// The current state, without waiting for the drive.
    fn status(&self) -> DriveStatus;
    /// Attach, detach, stop and error events from now on.
    fn subscribe(&self) -> broadcast::Receiver<DriveEvent>;
}

/// A shared drive is a drive: the simulator keeps a handle on its steppers for fault injection.
#[async_trait]
impl<D: CoilDrive + ?Sized> CoilDrive for std::sync::Arc<D> {
    async fn engage(&self, engaged: bool) -> Result<(), DriveError> {
        (**self).engage(engaged).await
    }
    async fn set_motion_limits(&self, velocity: f64, acceleration: f64) -> Result<(), DriveError> {
        (**self).set_motion_limits(velocity, acceleration).await
    }
    async fn move_to(&self, target: f64) -> Result<(), DriveError> {
        (**self).move_to(target).await
    }
    async fn run(&self, velocity: f64) -> Result<(), DriveError> {
        (**self).run(velocity).await
    }
    async fn stop(&self) -> Result<(), DriveError> {
        (**self).stop().await
    }
    async fn zero(&self, position: f64) -> Result<(), DriveError> {
        (**self).zero(position).await
    }
    fn status(&self) -> DriveStatus {
        (**self).status()
    }
    fn subscribe(&self) -> broadcast::Receiver<DriveEvent> {
        (**self).subscribe()
    }
}
