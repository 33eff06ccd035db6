//! The motion service: the only owner of the drives. One motion at a time; the emergency stop never waits.

mod coils;
mod events;
mod lock;
mod monitor;
mod service;
mod state;
mod stream;

pub use coils::Coil;
pub use events::MotionEvent;
pub use lock::{Busy, MotionLock};
pub use service::{MotionError, MotionService, Started};
pub use state::{CoilState, CoilStatus, RobotState};
