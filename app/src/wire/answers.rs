//! Answer bodies of the JSON API.

use cablebot_shared::{MotionLimits, Refusal, SuspendedConfig};
use serde::{Deserialize, Serialize};

/// A motion that was accepted and is now running.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Started {
    pub motion: String,
    /// Planned duration, seconds (0 for "until stopped").
    pub duration_s: f64,
}

/// `POST /api/coil/zero`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Zeroed {
    pub coil: String,
    pub status: String,
}

/// `POST /api/coil/restore`: the coils that got their last known length back, and those lengths (all coils).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Restored {
    pub restored: Vec<String>,
    pub lengths: Vec<f64>,
}

/// `POST /api/stop`: always `stopped`, with the coils that could not be told.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stopped {
    pub stopped: bool,
    /// Coils that could not be told (not detected, …); the others stopped.
    pub failures: Vec<StopFailure>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StopFailure {
    pub coil: String,
    pub reason: String,
    /// `reason` as a code, for the page.
    pub said: super::Said,
}

/// `POST /api/sim/fault`: the fault that was injected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimFaulted {
    pub coil: String,
    pub fault: super::SimFault,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay_ms: Option<u64>,
}

/// `POST /api/sim/reset`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimReset {
    pub reset: bool,
}

/// `POST /api/positions/delete`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Deleted {
    pub deleted: String,
}

/// `POST /api/kinematics/ik`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InverseAnswer {
    /// Cable lengths lᵢ = |p − aᵢ|, metres.
    pub lengths: Vec<f64>,
    /// Motor positions in counts, ρᵢ = (lᵢ − l₀)/(2πr)·N.
    pub steps: Vec<i64>,
    pub reachable: bool,
    /// Why not, when not reachable.
    pub reason: Option<String>,
    pub refusal: Option<Refusal>,
}

/// `POST /api/kinematics/fk`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForwardAnswer {
    pub position: [f64; 3],
    pub residual_mm: f64,
    /// σ_min of the Jacobian: 1 mm of length error moves the platform by up to ≈ 1/σ_min mm.
    pub sigma_min: f64,
    /// Cables that hang slack at the physically right position (the lowest point all cables allow).
    pub slack: Vec<String>,
}

/// `POST /api/trilaterate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrilaterateAnswer {
    pub coils: Vec<[f64; 3]>,
    /// fitted − measured per distance, AB AC AD BC BD CD, millimetres.
    pub residuals_mm: Vec<f64>,
    pub pairs: Vec<String>,
}

/// `GET /api/robot`: the geometry the browser needs for its own previews.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RobotInfo {
    pub robot: SuspendedConfig,
    pub motion: MotionLimits,
    /// `en` or `fr`: the language for a first visit.
    pub language: String,
}

/// Every 4xx/5xx answer: `{error, field, reason}`, plus the details of a refusal or of what is busy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErrorBody {
    /// A short code: `invalid`, `unreachable`, `busy`, `not_found`, `not_ready`, `drive`, `config`.
    pub error: String,
    /// The request field at fault (`target[2]`, `coil`, `name`), if one is.
    pub field: Option<String>,
    /// What is wrong, in words, with the numbers.
    pub reason: String,
    /// For a refused target: which rule, which cable, the numbers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refusal: Option<Refusal>,
    /// For `busy`: what is moving.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moving: Option<String>,
    /// `reason` as a code with its numbers, which the page shows in its language.
    pub said: super::Said,
}

/// What a page needs for its first paint: written into the HTML by the server, read back by the browser, so
/// the status shows without JavaScript and hydration starts from the same numbers.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    pub state: super::RobotState,
    pub robot: RobotInfo,
    pub positions: Vec<super::SavedPosition>,
}

/// `POST /api/jog/heartbeat`: the hold-to-jog goes on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Heartbeat {
    pub holding: bool,
    /// The running motion (`hold-to-jog x +`).
    pub motion: String,
}

/// `POST /api/jog/release`: whether a hold-to-jog was running (it now brakes to rest on its line).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Released {
    pub released: bool,
}
