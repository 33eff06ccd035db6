//! The tape measurements typed on the Setup page (six distances, four heights), remembered by this browser so
//! that the Calibration page can offer them as priors without typing them again.

use serde::{Deserialize, Serialize};

/// The pairs of coils in the order every distance list uses.
pub const PAIRS: [&str; 6] = ["AB", "AC", "AD", "BC", "BD", "CD"];

/// What was typed, as typed (a field may be blank or hold a decimal comma).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TapeMeasurements {
    /// One text per pair of [`PAIRS`].
    pub distances: Vec<String>,
    /// One text per coil, A first.
    pub heights: Vec<String>,
}

const KEY: &str = "cablebot.tape";

impl TapeMeasurements {
    /// The measurements this browser remembers, if any.
    pub fn recall() -> Option<Self> {
        #[cfg(feature = "hydrate")]
        {
            let storage = web_sys::window().and_then(|window| window.local_storage().ok().flatten())?;
            let text = storage.get_item(KEY).ok().flatten()?;
            crate::json::parse(&text).ok()
        }
        #[cfg(not(feature = "hydrate"))]
        {
            let _ = KEY;
            None
        }
    }

    /// Remembers these measurements (private browsing may refuse: then they are just not remembered).
    pub fn remember(&self) {
        #[cfg(feature = "hydrate")]
        if let (Some(storage), Ok(text)) = (
            web_sys::window().and_then(|window| window.local_storage().ok().flatten()),
            serde_json::to_string(self),
        ) {
            let _ = storage.set_item(KEY, &text);
        }
    }

    /// The typed distance of pair `k`, or "".
    pub fn distance(&self, k: usize) -> String {
        self.distances.get(k).cloned().unwrap_or_default()
    }

    /// The typed height of coil `i`, or "".
    pub fn height(&self, i: usize) -> String {
        self.heights.get(i).cloned().unwrap_or_default()
    }
}
