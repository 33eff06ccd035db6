//! The robot's state as every client sees it (`GET /api/state` and the event stream).

use serde::{Deserialize, Serialize};

/// Green, orange or red in the UI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CoilStatus {
    /// The count is tied to the cable mark: lengths are known.
    Zeroed,
    /// Attached, but the zero is unknown (first start of a real robot, or after a detach).
    NotZeroed,
    /// Not detected, or a fault; see the message.
    Error,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoilState {
    pub name: String,
    /// Cable exit point, metres.
    pub anchor: [f64; 3],
    /// Free cable length, metres; `null` when unknown (not zeroed or not detected).
    pub length: Option<f64>,
    /// Motor position in counts (1/16 steps), as the drive reports it.
    pub steps: f64,
    pub status: CoilStatus,
    /// Why the coil is red or orange, in English.
    pub message: Option<String>,
    /// `message` as a code, for the page.
    #[serde(default)]
    pub said: Option<super::Said>,
    pub moving: bool,
}

/// Progress of the running motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// 0 to 1.
    pub fraction: f64,
    pub remaining_s: f64,
    /// A straight line's own time (s): how far along its plan the drives are, on the clock of its setpoints as
    /// they really went out (a loaded server sends some late, and the platform follows late; `fraction` is
    /// the wall clock since the motion was announced). `null` for a motion that is not a line.
    #[serde(default)]
    pub plan_s: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    /// Platform position from forward kinematics on the current lengths; `null` when a length is unknown.
    pub position: Option<[f64; 3]>,
    /// Cable lengths, metres, A first (`null` where unknown).
    pub lengths: Vec<Option<f64>>,
    /// How much the lengths disagree with one rigid point (forward-kinematics residual), mm.
    pub residual_mm: Option<f64>,
    /// Some coil is turning.
    pub moving: bool,
    /// What holds the motion lock, if anything, in English.
    pub motion: Option<String>,
    /// `motion` as a code with its numbers, for the page.
    #[serde(default)]
    pub motion_name: Option<super::MotionName>,
    pub progress: Option<Progress>,
    /// Where the running straight-line motion started, metres; `null` when none runs.
    #[serde(default)]
    pub start: Option<[f64; 3]>,
    /// Where the running straight-line motion goes, metres; `null` when none runs. With `start`, every
    /// client can draw the planned path, whoever sent the move.
    #[serde(default)]
    pub target: Option<[f64; 3]>,
    pub coils: Vec<CoilState>,
    /// The cable lengths the server last knew (metres, A first), offered when some attached coil lost its zero
    /// (after a restart or a re-plug): `POST /api/coil/restore` gives them back instead of a re-zero. `null`
    /// when every attached coil is zeroed or no lengths are known.
    #[serde(default)]
    pub restorable: Option<Vec<f64>>,
    /// The running Pythagoras challenge, with the live distance to its target; `null` when none runs.
    #[serde(default)]
    pub challenge: Option<super::ChallengeState>,
    /// The running reactive program, or how the last one ended (`null` before the first).
    #[serde(default)]
    pub program: Option<super::ProgramRun>,
    /// Increases with every new state, so a client can tell fresh from repeated.
    pub sequence: u64,
}
