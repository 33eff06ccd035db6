//! Request bodies of the JSON API. Unknown fields are refused, so a typo is reported, not ignored.

use cablebot_shared::TetraDistances;
use serde::{Deserialize, Serialize};

/// `POST /api/move`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoveRequest {
    pub target: [f64; 3],
    /// Shift by `target` instead of going to it.
    #[serde(default)]
    pub relative: bool,
}

/// `POST /api/jog`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JogRequest {
    /// `x`, `y` or `z`.
    pub axis: String,
    /// Metres; the UI's default step is 5 cm.
    #[serde(default = "default_jog")]
    pub delta: f64,
}

fn default_jog() -> f64 {
    0.05
}

/// `POST /api/coil/step`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilStepRequest {
    pub coil: String,
    /// Drum turns; positive winds (shorter cable), negative unwinds. A half-turn by default.
    #[serde(default = "default_turns")]
    pub turns: f64,
}

fn default_turns() -> f64 {
    0.5
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunDirection {
    /// Shortens the cable.
    Wind,
    /// Pays cable out.
    Unwind,
}

/// `POST /api/coil/run`: runs until `POST /api/stop`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilRunRequest {
    pub coil: String,
    pub direction: RunDirection,
}

/// `POST /api/coil/zero`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilRequest {
    pub coil: String,
}

/// `POST /api/positions/save`, `/delete`, `/go`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NameRequest {
    pub name: String,
}

/// `POST /api/kinematics/ik`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InverseRequest {
    pub point: [f64; 3],
}

/// `POST /api/kinematics/fk`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForwardRequest {
    pub lengths: Vec<f64>,
}

/// `POST /api/trilaterate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrilaterateRequest {
    pub distances: TetraDistances,
    /// Heights of A, B, C, D above the floor (m): recommended, they make the answer robust.
    #[serde(default)]
    pub heights: Option<Vec<f64>>,
}

/// `POST /api/robot/coils`: new coil coordinates, one `[x, y, z]` per coil (metres), A first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilsRequest {
    pub coils: Vec<[f64; 3]>,
}

/// `POST /api/robot/drum`: the drum radius of every winch (metres).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrumRequest {
    pub drum_radius_m: f64,
}

/// A fault the simulator can inject into one coil (`POST /api/sim/fault`, `--backend sim` only).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SimFault {
    /// Unplug the coil's board: it stops dead, turns red ("motor not detected"), every command fails.
    Detach,
    /// Plug it back in: the channel is reset, so the coil is not zeroed (orange) until zeroed again.
    Attach,
    /// The coil's next command fails (with `message`) and changes nothing.
    FailNext,
    /// Every command of the coil waits `delay_ms` before it is taken (a slow link); 0 ends it.
    Slow,
}

/// `POST /api/sim/fault`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimFaultRequest {
    pub coil: String,
    pub fault: SimFault,
    /// For `slow`: the delay of every command, milliseconds (at most 10 000).
    #[serde(default)]
    pub delay_ms: Option<u64>,
    /// For `fail_next`: what the failure says (default "injected failure").
    #[serde(default)]
    pub message: Option<String>,
}

/// `POST /api/coil/restore`: no fields (`{}` or an empty body).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestoreRequest {}

/// `POST /api/jog/hold`: move along `axis` while the button is held (heartbeats at least every 200 ms).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JogHoldRequest {
    /// `x`, `y` or `z`.
    pub axis: String,
    /// 1 (towards +axis) or -1.
    pub direction: i64,
}

/// `POST /api/trilaterate/report`: the six tape distances and the four coil heights, with the tape error the
/// sensitivities are computed for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrilaterationReportRequest {
    pub distances: TetraDistances,
    /// Heights of A, B, C, D above the floor (m).
    pub heights: Vec<f64>,
    /// The tape error (m) the sensitivities are computed for; default ±5 mm.
    #[serde(default)]
    pub tape_error_m: Option<f64>,
}
