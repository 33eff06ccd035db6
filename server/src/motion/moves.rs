//! Going somewhere along a straight line: to a point, by a shift, along one axis, to a saved position — and
//! the saved positions themselves.

use super::error::{axis_index, finite_point, invalid, not_ready, MotionError};
use super::handle::MotionHandle;
use crate::config::SavedPosition;
use cablebot_app::wire::{MotionName, Said, Started};

#[derive(Clone)]
pub struct Moves {
    handle: MotionHandle,
}

impl Moves {
    pub(super) fn new(handle: MotionHandle) -> Self {
        Self { handle }
    }

    /// Goes to `target` (absolute), or shifts by it (`relative`), along a straight line.
    pub async fn move_to(&self, target: [f64; 3], relative: bool) -> Result<Started, MotionError> {
        let target = finite_point("target", target)?;
        let from = self.handle.position()?;
        let to = if relative { from + target } else { target };
        self.handle.line(from, to, MotionName::MoveTo { target: to.into() })
    }

    /// Moves along one axis by `delta` metres.
    pub async fn jog(&self, axis: &str, delta: f64) -> Result<Started, MotionError> {
        let index = axis_index(axis)?;
        if !delta.is_finite() || delta == 0.0 {
            return Err(invalid("delta", Said::JogDelta));
        }
        let from = self.handle.position()?;
        let mut to = from;
        to[index] += delta;
        // The target is the request's delta: a refusal names it.
        let what = MotionName::Jog {
            axis: axis.to_ascii_lowercase(),
            delta_m: delta,
        };
        self.handle.line(from, to, what).map_err(|error| match error {
            MotionError::Unreachable { refusal, .. } => MotionError::Unreachable {
                field: "delta".into(),
                refusal,
            },
            MotionError::Invalid { said, .. } => invalid("delta", said),
            other => other,
        })
    }

    /// Goes to a saved position, by name.
    pub async fn go_to_saved(&self, name: &str) -> Result<Started, MotionError> {
        let saved = self.handle.saved(name)?;
        let from = self.handle.position()?;
        self.handle
            .line(from, saved.point(), MotionName::GoToPosition { name: saved.name })
    }

    /// Saves the current position under `name` (replacing one of the same name).
    pub fn save_position(&self, name: &str) -> Result<SavedPosition, MotionError> {
        let name = valid_name(name)?;
        let state = self.handle.state();
        let (Some(position), Some(lengths)) = (
            state.position,
            state.lengths.iter().copied().collect::<Option<Vec<_>>>(),
        ) else {
            return Err(not_ready("position", Said::PositionUnknown));
        };
        let saved = SavedPosition {
            name: name.clone(),
            position,
            lengths,
        };
        self.handle.config().update(|config| {
            config.positions.retain(|p| p.name != name);
            config.positions.push(saved.clone());
        })?;
        Ok(saved)
    }

    pub fn delete_position(&self, name: &str) -> Result<(), MotionError> {
        self.handle.saved(name)?;
        self.handle
            .config()
            .update(|config| config.positions.retain(|p| p.name != name))?;
        Ok(())
    }

    pub fn positions(&self) -> Vec<SavedPosition> {
        self.handle.positions()
    }
}

fn valid_name(name: &str) -> Result<String, MotionError> {
    let name = name.trim();
    if name.is_empty() || name.chars().count() > 60 {
        return Err(invalid("name", Said::SavedName));
    }
    Ok(name.to_string())
}
