//! The motion service: the only owner of the drives. One motion at a time; the emergency stop never waits.
//!
//! Floors, from the ground up: the leaves (`coils`, `lock`, `commanded_log`, `supervisor`, `panel`, `error`,
//! `brakes`); the core (`core`) and the engine that alone touches it (`stream`, `monitor`), with its faces
//! `handle` and `lease`; the kinds of motion, one file each, on the handle and the lease (`moves`,
//! `coil_moves`, `hold`, `program` with `program_store`, `challenge`, `calibration`,
//! `coordinates`, `drum`; `follow` is the lease's line under brakes); `service` on top.

mod brakes;
mod calibration;
mod challenge;
mod coil_moves;
mod coils;
mod commanded_log;
mod coordinates;
mod core;
mod drum;
mod error;
mod follow;
mod handle;
mod hold;
mod lease;
mod lock;
mod monitor;
mod moves;
mod panel;
mod program;
mod program_store;
mod service;
mod stream;
mod supervisor;

pub use cablebot_app::wire::{CoilState, CoilStatus, MotionEvent, Progress, RobotState, Started};
pub use calibration::Calibration;
pub use challenge::{results_csv, Challenge};
pub use coil_moves::CoilMoves;
pub use coils::Coil;
pub use commanded_log::CommandedLine;
pub use coordinates::Coordinates;
pub use drum::Drum;
pub use error::MotionError;
pub use handle::MotionHandle;
pub use hold::{HoldJog, HEARTBEAT_TIMEOUT};
pub use lease::Lease;
pub use lock::{Busy, MotionGuard, MotionLock};
pub use moves::Moves;
pub use program::Programs;
pub use service::MotionService;
