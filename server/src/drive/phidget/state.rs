//! What is known of one coil, shared by the worker thread and the library's handler threads, and read by
//! [`status`](crate::drive::CoilDrive::status) without waiting.

use super::errors::{FAILSAFE_EXPIRED, NOT_DETECTED};
use crate::drive::{DriveEvent, DriveStatus};
use std::sync::{Mutex, MutexGuard, PoisonError};
use tokio::sync::broadcast;

/// A coil's cached state and its event channel. Never held across a library call.
pub struct CoilState {
    cache: Mutex<Cache>,
    events: broadcast::Sender<DriveEvent>,
}

#[derive(Debug)]
struct Cache {
    status: DriveStatus,
    /// Bumped by every attach, so the worker knows the library reset the channel and sets it up again.
    attaches: u64,
    /// The board's safety timer expired: commands fail until the channel is reopened.
    failsafe_expired: bool,
}

/// A snapshot of the board's own state, read from the library's cached getters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readings {
    pub position: Option<f64>,
    pub velocity: Option<f64>,
    pub engaged: Option<bool>,
    pub moving: Option<bool>,
}

impl CoilState {
    /// A coil that is not attached yet: red, "motor not detected".
    pub fn new() -> Self {
        let status = DriveStatus {
            attached: false,
            zeroed: false,
            engaged: false,
            moving: false,
            position: 0.0,
            velocity: 0.0,
            error: Some(NOT_DETECTED.to_string()),
        };
        CoilState {
            cache: Mutex::new(Cache {
                status,
                attaches: 0,
                failsafe_expired: false,
            }),
            events: broadcast::channel(64).0,
        }
    }

    fn lock(&self) -> MutexGuard<'_, Cache> {
        self.cache.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn send(&self, event: DriveEvent) {
        // Nobody listening is fine.
        let _ = self.events.send(event);
    }

    pub fn status(&self) -> DriveStatus {
        self.lock().status.clone()
    }

    pub fn subscribe(&self) -> broadcast::Receiver<DriveEvent> {
        self.events.subscribe()
    }

    pub fn attaches(&self) -> u64 {
        self.lock().attaches
    }

    pub fn failsafe_expired(&self) -> bool {
        self.lock().failsafe_expired
    }

    /// The library attached the channel and reset it: offset 0, rescale 1, disengaged. The zero is lost.
    pub fn attached(&self, readings: Readings) {
        {
            let mut cache = self.lock();
            cache.attaches += 1;
            cache.failsafe_expired = false;
            let status = &mut cache.status;
            status.attached = true;
            status.zeroed = false;
            status.error = None;
            status.engaged = false;
            status.moving = false;
            status.velocity = 0.0;
            apply(status, readings);
        }
        self.send(DriveEvent::Attached);
    }

    /// The board went away: the motor is unpowered and the zero is lost.
    pub fn detached(&self) {
        {
            let status = &mut self.lock().status;
            status.attached = false;
            status.zeroed = false;
            status.engaged = false;
            status.moving = false;
            status.velocity = 0.0;
            status.error = Some(NOT_DETECTED.to_string());
        }
        self.send(DriveEvent::Detached);
    }

    /// The worker closed the channel on purpose (to reopen it): the library resets it, without a detach event.
    pub fn closed(&self) {
        let status = &mut self.lock().status;
        status.attached = false;
        status.zeroed = false;
        status.engaged = false;
        status.moving = false;
        status.velocity = 0.0;
        status.error = Some(NOT_DETECTED.to_string());
    }

    pub fn position_changed(&self, position: f64) {
        self.lock().status.position = position;
    }

    pub fn velocity_changed(&self, velocity: f64) {
        self.lock().status.velocity = velocity;
    }

    /// The controller's plan came to rest (arrived, braked to 0 in run mode, or disengaged by the failsafe).
    pub fn stopped(&self) {
        {
            let status = &mut self.lock().status;
            status.moving = false;
            status.velocity = 0.0;
        }
        self.send(DriveEvent::Stopped);
    }

    /// The failsafe expired: the board disengaged the motor and refuses commands until reopened.
    pub fn failsafe(&self) {
        {
            let mut cache = self.lock();
            cache.failsafe_expired = true;
            let status = &mut cache.status;
            status.engaged = false;
            status.moving = false;
            status.velocity = 0.0;
            status.error = Some(FAILSAFE_EXPIRED.to_string());
        }
        self.send(DriveEvent::Error(FAILSAFE_EXPIRED.to_string()));
    }

    /// Another asynchronous error of the board (power, overheating, …), in the library's words; a `lasting`
    /// one stays in the status until the next attach.
    pub fn error(&self, description: String, lasting: bool) {
        if lasting {
            self.lock().status.error = Some(description.clone());
        }
        self.send(DriveEvent::Error(description));
    }

    /// The coil's count now matches the cable mark.
    pub fn zeroed(&self, readings: Readings) {
        let status = &mut self.lock().status;
        status.zeroed = true;
        apply(status, readings);
    }

    /// Fresh values from the library's getters (only while attached: a detach wins over a late refresh).
    pub fn refresh(&self, readings: Readings) {
        let status = &mut self.lock().status;
        if status.attached {
            apply(status, readings);
        }
    }
}

fn apply(status: &mut DriveStatus, readings: Readings) {
    if let Some(position) = readings.position {
        status.position = position;
    }
    if let Some(velocity) = readings.velocity {
        status.velocity = velocity;
    }
    if let Some(engaged) = readings.engaged {
        status.engaged = engaged;
    }
    if let Some(moving) = readings.moving {
        status.moving = moving;
    }
}
