//! The phone on the platform: `GET /api/platform`, its commands, and the messages of the phone's WebSocket
//! (`/api/platform/ws`). Times named `at_ms` are the server's clock (ms since it started); `t_ms` is the
//! phone's own clock, as it sent it.

use cablebot_shared::sensors::{Axes, SampleCounts, SampleRefusal};
use cablebot_shared::tagged::{Error, Value};
use serde::{Deserialize, Serialize};

/// `GET /api/platform`: what the Control block shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlatformState {
    /// The server's clock now (ms): pass the last sample's `at_ms` back as `?since_ms=` for the next ones.
    pub now_ms: f64,
    /// The platform phone, if one is connected.
    pub phone: Option<PlatformPhone>,
    /// With a teacher PIN, the device the teacher designated as the platform phone (`null`: none, or demo mode).
    pub designated: Option<String>,
    /// "Stop the robot on a bump" is on.
    pub obstacle_stop: bool,
    /// Samples accepted and refused by reason, of the phone connected now (zeros when none is).
    pub counts: PlatformCounts,
    /// The platform's tilt from its attitude at rest (°), once the phone has been at rest long enough to know it.
    pub tilt_deg: Option<f64>,
    /// The high-passed acceleration's magnitude of the latest sample (m/s²), compared with `bump_threshold_m_s2`.
    pub high_pass_m_s2: Option<f64>,
    /// The shake RMS over its window (m/s²).
    pub shake_rms_m_s2: Option<f64>,
    /// The detector's thresholds, for the plot's lines.
    pub thresholds: PlatformThresholds,
    /// The last bumps (at most 20), oldest first, kept when the phone leaves.
    pub bumps: Vec<PlatformBump>,
    /// The phone's accepted samples after `since_ms` (default: the last 5 s), oldest first, at most 1500, in
    /// `frame`.
    pub samples: Vec<PlatformSample>,
    /// The axes of the samples: the phone's until an alignment exists, then the robot's.
    pub frame: PlatformFrame,
    /// How the connected phone lies on the platform, once the align run found it (forgotten when it leaves).
    pub alignment: Option<PlatformAlignment>,
    /// The planner's commanded acceleration of the lines that moved in the samples' span (robot frame),
    /// oldest first.
    pub commanded: Vec<PlatformCommandedLine>,
    /// The recording for the CSV export.
    pub recording: PlatformRecording,
}

/// Which axes the samples are given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlatformFrame {
    /// The phone's (x right of the screen, y up it, z out of it): no alignment yet.
    #[default]
    Phone,
    /// The robot's, turned by the alignment.
    Robot,
}

/// What the align run found (`POST /api/platform/align`'s answer, and the hub's state).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlatformAlignment {
    /// The phone's heading: the angle from the robot's x to the phone's x, seen from above (°).
    pub yaw_deg: f64,
    /// The angle between the phone's z and the vertical (°).
    pub tilt_deg: f64,
    /// √(mean |R·measured − commanded|²) over the run's pairs (m/s²).
    pub rms_residual_m_s2: f64,
    /// The residual over the commanded RMS.
    pub relative_residual: f64,
    /// Pairs with a usable commanded acceleration.
    pub pairs_used: usize,
    /// The rotation phone → robot, rows of the matrix.
    pub phone_to_robot: [[f64; 3]; 3],
    /// When it was found (server clock, ms).
    pub at_ms: f64,
}

/// One streamed line's commanded acceleration: its steps from `start_at_ms` (server clock).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlatformCommandedLine {
    pub start_at_ms: f64,
    /// Time since `start_at_ms` (s) and the acceleration vector, robot frame.
    pub steps: Vec<cablebot_shared::sensors::AccelStep>,
}

/// The recording: on or not, and what it holds.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlatformRecording {
    pub on: bool,
    /// Rows recorded (one per accepted sample).
    pub rows: usize,
    /// From its first row to its last (s).
    pub duration_s: f64,
    /// The axes of its measured columns (those of the alignment when it started).
    pub frame: PlatformFrame,
    /// It stopped by itself at its largest size.
    pub full: bool,
}

/// `POST /api/platform/record`: start (a new recording, the old one dropped) or stop recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformRecordRequest {
    pub on: bool,
}

/// The connected platform phone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlatformPhone {
    /// Its client id (`c-…`), or `simulated` for the simulator's virtual phone.
    pub client: String,
    /// The simulator's virtual phone (no WebSocket).
    pub simulated: bool,
    /// Samples accepted in the last second of the phone's clock.
    pub rate_hz: f64,
    /// Seconds since its last accepted sample (since it connected, before the first).
    pub silent_s: f64,
}

/// Accepted and refused samples, by reason; `second_phone` and `malformed` count over the server's life.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PlatformCounts {
    #[serde(flatten)]
    pub samples: SampleCounts,
    /// Messages that were not samples (not JSON, a misspelt field, a batch too long).
    pub malformed: u64,
    /// Phones refused because another one was the platform phone, or not designated by the teacher.
    pub second_phone: u64,
}

/// Read by hand: serde's derive of a `flatten` buffers the object first (`cablebot_shared::tagged`).
impl<'de> Deserialize<'de> for PlatformCounts {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        fn decode(value: Value) -> Result<PlatformCounts, Error> {
            #[derive(Deserialize)]
            struct Own {
                malformed: u64,
                second_phone: u64,
            }
            let Own {
                malformed,
                second_phone,
            } = Own::deserialize(&value)?;
            Ok(PlatformCounts {
                samples: SampleCounts::deserialize(value)?,
                malformed,
                second_phone,
            })
        }
        cablebot_shared::tagged::through_value(deserializer, decode)
    }
}

/// The detector's thresholds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlatformThresholds {
    pub bump_threshold_m_s2: f64,
    pub tilt_threshold_deg: f64,
    pub shake_rms_m_s2: f64,
}

/// One bump, as the detector reported it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlatformBump {
    /// When its first sample arrived (server clock, ms).
    pub at_ms: f64,
    /// The high-passed magnitude of that first sample (m/s²).
    pub magnitude_m_s2: f64,
    /// The largest magnitude during the knock, once it ended (m/s²).
    pub peak_m_s2: Option<f64>,
    /// Whether it stopped a motion (the obstacle stop).
    pub stopped_motion: bool,
    /// When it did: ms from its sample's arrival to every drive having taken the stop.
    pub stop_ms: Option<f64>,
}

/// One accepted sample for the plot (phone frame until an alignment exists).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlatformSample {
    /// On the server's clock (ms): the phone's time shifted by the smallest delay seen.
    pub at_ms: f64,
    /// The phone's own time (ms).
    pub t_ms: f64,
    pub acceleration_including_gravity: Axes,
    pub acceleration: Option<Axes>,
}

/// `POST /api/platform/designate`: the device that may be the platform phone (`null`: none).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformDesignateRequest {
    pub client: Option<String>,
}

/// `POST /api/platform/obstacle`: the switch "stop the robot on a bump".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformObstacleRequest {
    pub on: bool,
}

/// What the server sends the phone over its WebSocket, tagged by `kind`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PlatformMessage {
    /// The phone is the platform phone now.
    Welcome {
        client: String,
        max_samples_per_s: u32,
        max_batch: usize,
    },
    /// After each message of samples: how many of it were accepted, why the others were refused (at most
    /// the first 10), and the totals since the phone connected.
    Ack {
        accepted: usize,
        refused: Vec<SampleRefusal>,
        counts: PlatformCounts,
    },
    /// The message was not one sample nor a list of samples; nothing of it was used.
    Malformed { reason: String, counts: PlatformCounts },
    /// This device may not be (or no longer is) the platform phone; a close frame with the same reason follows.
    Refused {
        error: String,
        reason: String,
        said: super::Said,
    },
}
