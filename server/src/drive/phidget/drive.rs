//! [`PhidgetDrive`]: one coil's stepper, driven through the worker thread.

use super::state::CoilState;
use super::worker::{Command, Request, WorkerHandle};
use super::PhidgetAddress;
use crate::drive::{CoilDrive, DriveError, DriveEvent, DriveStatus};
use async_trait::async_trait;
use std::sync::Arc;
use tokio::sync::{broadcast, oneshot};

/// A coil driven by a Phidget stepper board. Commands go to the worker thread and are awaited; the status
/// is the cache the worker and the library's handlers keep up to date, so [`CoilDrive::status`] never waits.
///
/// Units are the board's native counts (1/16 step, rescale factor 1). When the last drive of an
/// [`open_all`](super::open_all) call is dropped, the worker closes every channel (the library then resets
/// the boards: motors released).
pub struct PhidgetDrive {
    coil: usize,
    address: PhidgetAddress,
    state: Arc<CoilState>,
    worker: Arc<WorkerHandle>,
}

impl PhidgetDrive {
    pub(super) fn new(coil: usize, address: PhidgetAddress, state: Arc<CoilState>, worker: Arc<WorkerHandle>) -> Self {
        PhidgetDrive {
            coil,
            address,
            state,
            worker,
        }
    }

    /// Where this coil's board is expected.
    pub fn address(&self) -> PhidgetAddress {
        self.address
    }

    async fn send(&self, command: Command) -> Result<(), DriveError> {
        let (reply, answer) = oneshot::channel();
        self.worker.send(Request {
            coil: self.coil,
            command,
            reply,
        })?;
        answer
            .await
            .map_err(|_| DriveError::Communication("the Phidget worker thread dropped the command".to_string()))?
    }
}

#[async_trait]
impl CoilDrive for PhidgetDrive {
    async fn engage(&self, engaged: bool) -> Result<(), DriveError> {
        self.send(Command::Engage(engaged)).await
    }

    async fn set_motion_limits(&self, velocity: f64, acceleration: f64) -> Result<(), DriveError> {
        self.send(Command::MotionLimits { velocity, acceleration }).await
    }

    async fn move_to(&self, target: f64) -> Result<(), DriveError> {
        self.send(Command::MoveTo(target)).await
    }

    async fn run(&self, velocity: f64) -> Result<(), DriveError> {
        self.send(Command::Run(velocity)).await
    }

    async fn stop(&self) -> Result<(), DriveError> {
        self.send(Command::Stop).await
    }

    async fn zero(&self, position: f64) -> Result<(), DriveError> {
        self.send(Command::Zero(position)).await
    }

    fn status(&self) -> DriveStatus {
        self.state.status()
    }

    fn subscribe(&self) -> broadcast::Receiver<DriveEvent> {
        self.state.subscribe()
    }
}
