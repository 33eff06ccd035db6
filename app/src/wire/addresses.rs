//! Where a browser on the school's network reaches the robot.

use serde::{Deserialize, Serialize};

/// `GET /api/addresses`: the URLs a phone may open, e.g. `["http://192.168.1.23:8080", "http://robot:8080"]`
/// (each address the server listens on, then the machine's host name).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Addresses {
    pub urls: Vec<String>,
    /// The same addresses over HTTPS when the server serves TLS (`--tls`), e.g.
    /// `["https://192.168.1.23:8443"]`; empty when it does not. The platform phone's page needs one of them:
    /// phones give motion sensors only to secure pages.
    #[serde(default)]
    pub https_urls: Vec<String>,
}
