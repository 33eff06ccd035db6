//! Where a browser on the school's network reaches the robot.

use serde::{Deserialize, Serialize};

/// `GET /api/addresses`: the URLs a phone may open, e.g. `["http://192.168.1.23:8080", "http://robot:8080"]`
/// (each address the server listens on, then the machine's host name).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Addresses {
    pub urls: Vec<String>,
}
