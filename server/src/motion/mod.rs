//! The motion service: the only owner of the drives. One motion at a time; the emergency stop never waits.

mod brakes;
mod calibration;
mod challenge;
mod coils;
mod commanded_log;
mod coordinates;
mod drum;
mod error;
mod follow;
mod guided;
mod hold;
mod lock;
mod monitor;
mod platform_hooks;
mod program;
mod program_store;
mod sequence;
mod service;
mod stream;
mod supervisor;

pub use cablebot_app::wire::{CoilState, CoilStatus, MotionEvent, Progress, RobotState, Started};
pub use challenge::results_csv;
pub use coils::Coil;
pub use commanded_log::CommandedLine;
pub use error::MotionError;
pub use guided::GuidedMotion;
pub use hold::HEARTBEAT_TIMEOUT;
pub use lock::{Busy, MotionGuard, MotionLock};
pub use service::MotionService;
