//! The one global motion lock: taken without waiting, refused with the name of what is moving.

use cablebot_app::wire::MotionName;
use std::sync::{Arc, Mutex};

/// Held by the running motion; a second motion gets [`Busy`] at once instead of waiting in a queue.
#[derive(Debug, Clone, Default)]
pub struct MotionLock {
    running: Arc<Mutex<Option<MotionName>>>,
}

/// The refusal: what is moving now.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("busy: {moving} is running; press Stop or wait for it to finish")]
pub struct Busy {
    pub moving: MotionName,
}

/// Proof of holding the lock; dropping it frees the lock, whatever way the motion ended.
#[derive(Debug)]
pub struct MotionGuard {
    running: Arc<Mutex<Option<MotionName>>>,
}

impl MotionLock {
    /// Takes the lock for the motion `what` (`move to (1.500, 1.500, 1.000)`).
    pub fn try_acquire(&self, what: MotionName) -> Result<MotionGuard, Busy> {
        let mut running = self.running.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(moving) = running.as_ref() {
            return Err(Busy { moving: moving.clone() });
        }
        *running = Some(what);
        Ok(MotionGuard {
            running: self.running.clone(),
        })
    }

    /// What is moving, if anything (reading never waits for a motion).
    pub fn current(&self) -> Option<MotionName> {
        self.running
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clone()
    }
}

impl Drop for MotionGuard {
    fn drop(&mut self) {
        *self.running.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_motion_is_refused_with_the_name_of_the_first_until_it_ends() {
        let lock = MotionLock::default();
        let first = MotionName::GoToPosition { name: "A".into() };
        let second = MotionName::RestoreLengths;
        let guard = lock.try_acquire(first.clone()).unwrap();
        assert_eq!(
            lock.try_acquire(second.clone()).unwrap_err(),
            Busy { moving: first.clone() }
        );
        assert_eq!(lock.current(), Some(first));
        drop(guard);
        assert_eq!(lock.current(), None);
        assert!(lock.try_acquire(second).is_ok());
    }
}
