//! Which block a move's plots belong to ("Go to" or "Jog"): known to the placeholder in the page's first download
//! (`move_curves_slot.rs`) and to the plots' chunk (`move_curves/`), so it lives below both.

use crate::wire::MotionName;

/// Which block's moves the plots follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurvesOwner {
    /// "Go to": moves to a point.
    GoTo,
    /// "Jog": steps along an axis, and hold-to-jog.
    Jog,
}

impl CurvesOwner {
    /// Whether a running motion is one of this block's.
    pub fn owns(self, name: &MotionName) -> bool {
        match self {
            CurvesOwner::GoTo => matches!(name, MotionName::MoveTo { .. }),
            CurvesOwner::Jog => matches!(name, MotionName::Jog { .. } | MotionName::HoldJog { .. }),
        }
    }

    /// The plots' id in the page.
    pub fn id(self) -> &'static str {
        match self {
            CurvesOwner::GoTo => "goto-curves",
            CurvesOwner::Jog => "jog-curves",
        }
    }
}
