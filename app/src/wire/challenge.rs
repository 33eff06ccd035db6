//! The Pythagoras challenge: drive the platform to a target within a radius, with the coil buttons only or
//! with the Cartesian controls only; the server times it and detects success.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChallengeMode {
    /// Only `POST /api/coil/step` and `/api/coil/run` are accepted from students.
    Coils,
    /// Only `POST /api/move`, `/api/jog` and hold-to-jog are accepted from students.
    Cartesian,
}

impl ChallengeMode {
    pub fn as_str(self) -> &'static str {
        match self {
            ChallengeMode::Coils => "coils",
            ChallengeMode::Cartesian => "cartesian",
        }
    }
}

/// A point `[x, y, z]` (metres) or the name of a saved position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ChallengeTarget {
    Point([f64; 3]),
    Saved(String),
}

/// `POST /api/challenge/start`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChallengeStartRequest {
    pub target: ChallengeTarget,
    /// Success when the platform stands still within this distance of the target (0.001 to 1 m).
    pub radius_m: f64,
    pub mode: ChallengeMode,
    /// Who drives, for the results table.
    #[serde(default)]
    pub student: Option<String>,
}

/// The running challenge, in `RobotState.challenge` (`null` when none runs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChallengeState {
    pub target: [f64; 3],
    /// The saved position's name, when the target is one.
    pub target_name: Option<String>,
    pub radius_m: f64,
    pub mode: ChallengeMode,
    pub student: Option<String>,
    /// Seconds since the start.
    pub elapsed_s: f64,
    /// Distance from the platform to the target now, metres (`null` when the position is unknown).
    pub distance_m: Option<f64>,
}

/// One round, kept in memory for the server's session (`GET /api/challenge/results`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChallengeResult {
    pub student: Option<String>,
    pub mode: ChallengeMode,
    /// From the start to success, or to the stop.
    pub time_s: f64,
    pub success: bool,
    pub target: [f64; 3],
    pub radius_m: f64,
    /// Distance to the target at the end, metres: the one the cable lengths give, also when the teacher
    /// judged the round.
    pub distance_m: Option<f64>,
    /// Success pressed by the teacher, who judged it by eye (a real target shown by hand), not detected.
    #[serde(default)]
    pub judged: bool,
    /// Where the platform was when the round started: "back to the start" returns there.
    #[serde(default)]
    pub start: Option<[f64; 3]>,
}
