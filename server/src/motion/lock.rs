//! The one global motion lock: taken without waiting, refused with the name of what is moving.

use std::sync::{Arc, Mutex};

/// Held by the running motion; a second motion gets [`Busy`] at once instead of waiting in a queue.
#[derive(Debug, Clone, Default)]
pub struct MotionLock {
    running: Arc<Mutex<Option<String>>>,
}

/// The refusal: what is moving now.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("busy: {moving} is running; press Stop or wait for it to finish")]
pub struct Busy {
    pub moving: String,
}

/// Proof of holding the lock; dropping it frees the lock, whatever way the motion ended.
#[derive(Debug)]
pub struct MotionGuard {
    running: Arc<Mutex<Option<String>>>,
}

impl MotionLock {
    /// Takes the lock for a motion described as `what` ("move to (1.500, 1.500, 1.000)").
    pub fn try_acquire(&self, what: &str) -> Result<MotionGuard, Busy> {
        let mut running = self.running.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(moving) = running.as_ref() {
            return Err(Busy { moving: moving.clone() });
        }
        *running = Some(what.to_string());
        Ok(MotionGuard {
            running: self.running.clone(),
        })
    }

    /// What is moving, if anything (reading never waits for a motion).
    pub fn current(&self) -> Option<String> {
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
        let guard = lock.try_acquire("move to A").unwrap();
        assert_eq!(
            lock.try_acquire("jog x").unwrap_err(),
            Busy {
                moving: "move to A".into()
            }
        );
        assert_eq!(lock.current().as_deref(), Some("move to A"));
        drop(guard);
        assert_eq!(lock.current(), None);
        assert!(lock.try_acquire("jog x").is_ok());
    }
}
