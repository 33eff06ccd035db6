//! The self-calibration session's requests and answers (`/api/calibration/...`, docs/API.md).
//!
//! The fit's report and the proposed poses are the geometry layer's own types
//! ([`cablebot_shared::CalibrationReport`], [`cablebot_shared::ProposedPose`]).

use cablebot_shared::{CalibrationReport, DrumRadiusFit, ProposedPose};
use serde::{Deserialize, Serialize};

/// `POST /api/calibration/propose`: how many poses to propose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProposeRequest {
    /// How many poses (1 to 60); about 12 is enough with tape distances, heights and the home point.
    pub count: usize,
    /// Least σ_min(J) of a proposed pose (default 0.4: 1 mm of cable moves the platform at most 2.5 mm).
    #[serde(default)]
    pub min_sigma: Option<f64>,
}

/// `POST /api/calibration/propose`: poses over the reachable workspace, home first (`is_home`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Proposed {
    pub poses: Vec<ProposedPose>,
}

/// `POST /api/calibration/record`: record the motor counts of every coil now, as one pose.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordRequest {
    /// Where the platform is, when known independently of the cables (the home mark, a measured point), m.
    #[serde(default)]
    pub known_position: Option<[f64; 3]>,
    /// Standard deviation of each coordinate of `known_position` (m, default 0.002).
    #[serde(default)]
    pub sigma_m: Option<f64>,
}

/// One recorded pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordedPose {
    /// 1 for the first pose recorded.
    pub number: usize,
    /// Motor position of each coil in counts, A first.
    pub counts: Vec<f64>,
    /// Where the current calibration puts the platform (forward kinematics), when it can.
    pub position: Option<[f64; 3]>,
    /// The known position given when recording, if any.
    pub known_position: Option<[f64; 3]>,
    /// Its σ (m), with `known_position`.
    pub sigma_m: Option<f64>,
}

/// A tape-measured distance between two coils.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TapePrior {
    /// The two coils, e.g. `"AC"`.
    pub pair: String,
    pub distance_m: f64,
    /// Its standard deviation (m, default 0.001).
    #[serde(default)]
    pub sigma_m: Option<f64>,
}

/// A measured coil height above the floor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeightPriorEntry {
    /// The coil, e.g. `"C"`.
    pub coil: String,
    pub height_m: f64,
    /// Its standard deviation (m, default 0.001).
    #[serde(default)]
    pub sigma_m: Option<f64>,
}

/// `POST /api/calibration/priors`: replaces the measured priors (empty lists clear them).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriorsRequest {
    #[serde(default)]
    pub tape: Vec<TapePrior>,
    #[serde(default)]
    pub heights: Vec<HeightPriorEntry>,
}

/// The priors as the session holds them (every σ filled in).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Priors {
    pub tape: Vec<TapePrior>,
    pub heights: Vec<HeightPriorEntry>,
}

/// `GET /api/calibration`: the session (kept in the server's memory until cleared or restarted).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CalibrationSession {
    pub poses: Vec<RecordedPose>,
    pub priors: Priors,
    /// The last fit, until the data change (then `null`).
    pub report: Option<CalibrationReport>,
    /// How many earlier calibrations the configuration keeps (`POST /api/calibration/undo` restores the last).
    pub history: usize,
}

/// `POST /api/calibration/fit`: options of the fit (all optional).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitRequest {
    /// Which drum radii to fit: `fixed` (default), `shared` or `per_winch`.
    #[serde(default)]
    pub drum_radius: Option<DrumRadiusFit>,
    /// Standard deviation of a cable length read from the motor counts (m, default 0.001).
    #[serde(default)]
    pub length_sigma_m: Option<f64>,
}

/// A saved position that the new calibration no longer reaches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnreachablePosition {
    pub name: String,
    pub position: [f64; 3],
    /// The workspace check's refusal, in words.
    pub reason: String,
    /// The refusal itself, which the page says in its language.
    pub refusal: cablebot_shared::Refusal,
}

/// `POST /api/calibration/apply` and `/undo`: the robot as it is now, and the saved positions it no longer
/// reaches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Applied {
    pub robot: super::RobotInfo,
    pub unreachable: Vec<UnreachablePosition>,
    /// How many earlier calibrations the configuration keeps now.
    pub history: usize,
}

/// `POST /api/calibration/clear`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cleared {
    pub cleared: bool,
}

/// `GET /api/sim/truth` (`--backend sim` only): where the simulated robot's coils and platform really are.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimTruth {
    pub coils: Vec<[f64; 3]>,
    /// Where the platform hangs: the lowest point the true coils and the simulated cables allow; `null` if
    /// they cannot meet.
    pub platform: Option<[f64; 3]>,
    /// Each cable's slack there (mm, A first; 0 when taut). With `--sim-coil-error-m` the winches take it up
    /// within 20 ms once the motors are at rest.
    pub slack_mm: Vec<f64>,
}
