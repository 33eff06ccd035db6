//! Who may move the robot: the teacher's session, the student device that was handed control, viewers.

use serde::{Deserialize, Serialize};

/// What a client may do. Without a teacher PIN in the configuration every client is `demo` (may do anything).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// No teacher PIN is set: everyone may drive and set up the robot.
    Demo,
    /// Unlocked with the PIN: may do everything, hand control to a student device and take it back.
    Teacher,
    /// The one student device the teacher handed control to: may move the robot, not set it up.
    Driver,
    /// Sees everything live, may press the emergency stop, moves nothing.
    Viewer,
}

/// `GET /api/session`: this client's identity and rights, and who drives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SessionInfo {
    /// No teacher PIN is set (demo mode): everyone may drive.
    pub demo: bool,
    pub role: Role,
    /// This client may send motion commands now (demo, teacher or driver).
    pub may_drive: bool,
    /// This client's public id (what `POST /api/session/hand` takes).
    pub client: String,
    /// This client's display name, if it gave one.
    pub name: Option<String>,
    /// The student device that has control, if the teacher handed it to one.
    pub driver: Option<ClientInfo>,
}

/// A device that talked to the server lately (`GET /api/session/clients`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClientInfo {
    /// Public id, e.g. `c-4f9a1b2c`.
    pub id: String,
    pub name: Option<String>,
    /// The address it connects from.
    pub ip: String,
    pub role: Role,
    /// Seconds since its last request or event-stream message.
    pub last_seen_s: f64,
    /// It is the device that asked.
    pub you: bool,
}

/// `POST /api/session/unlock`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnlockRequest {
    pub pin: String,
}

/// `POST /api/session/hand`: the public id of the student device that gets control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandRequest {
    pub client: String,
}

/// `POST /api/session/name`: this device's display name (1 to 40 characters), shown to the teacher.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClientNameRequest {
    pub name: String,
}
