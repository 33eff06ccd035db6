//! The JSON API's types, shared by the server (which answers) and the browser (which asks). Student scripts see
//! the same shapes; docs/API.md shows them.

mod addresses;
mod answers;
mod calibration;
mod challenge;
mod challenge_summary;
mod events;
mod platform;
mod program;
mod requests;
mod said;
mod saved_position;
mod session;
mod signal_at;
mod state;
mod steps;
#[cfg(test)]
mod tagged_tests;

pub use addresses::Addresses;
pub use answers::*;
pub use calibration::*;
pub use challenge::{ChallengeMode, ChallengeResult, ChallengeStartRequest, ChallengeState, ChallengeTarget};
pub use challenge_summary::{ModeSummary, WITHIN_S};
pub use events::MotionEvent;
pub use platform::{
    PlatformAlignment, PlatformBump, PlatformCommandedLine, PlatformCounts, PlatformDesignateRequest, PlatformFrame,
    PlatformMessage, PlatformObstacleRequest, PlatformPhone, PlatformRecordRequest, PlatformRecording, PlatformSample,
    PlatformState, PlatformThresholds,
};
pub use program::{
    ListedProgram, ProgramButton, ProgramCause, ProgramChecked, ProgramEnd, ProgramInstant, ProgramName,
    ProgramRequest, ProgramRun, ProgramRunRequest, SavedProgram, SimSignalRequest, SimSignaled,
};
pub use requests::*;
pub use said::{DriveFault, MotionName, Said};
pub use saved_position::SavedPosition;
pub use session::{ClientInfo, ClientNameRequest, HandRequest, Role, SessionInfo, UnlockRequest};
pub use signal_at::SignalAt;
pub use state::{CoilState, CoilStatus, Progress, RobotState};
pub use steps::{run_steps, statements, validate_steps, Step, StepError, StepPlace, StepProgram};

/// `POST /api/trilaterate/report` answers with the geometry layer's report as it is.
pub use cablebot_shared::TrilaterationReport;
