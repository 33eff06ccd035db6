//! The motion service: the only owner of the drives. One motion at a time; the emergency stop never waits.

mod calibration;
mod coils;
mod coordinates;
mod lock;
mod monitor;
mod service;
mod stream;

pub use cablebot_app::wire::{CoilState, CoilStatus, MotionEvent, Progress, RobotState, Started};
pub use coils::Coil;
pub use lock::{Busy, MotionGuard, MotionLock};
pub use service::{MotionError, MotionService};
