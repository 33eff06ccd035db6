//! The one global motion lock: taken without waiting, refused with the name of what is moving.

use cablebot_app::wire::MotionName;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// The longest a request waits behind a momentary hold ([`is_momentary`]) before it is told `busy`.
/// Such holds last microseconds; the margin is for a loaded machine.
const MOMENTARY_WAIT: Duration = Duration::from_millis(200);

/// Held by the running motion; a second motion gets [`Busy`] at once instead of waiting in a queue.
#[derive(Debug, Clone, Default)]
pub struct MotionLock {
    shared: Arc<Shared>,
}

#[derive(Debug, Default)]
struct Shared {
    running: Mutex<Option<MotionName>>,
    released: Condvar,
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
    shared: Arc<Shared>,
}

/// Housekeeping the server does on its own between motions (the simulator winding a slack cable taut):
/// a person's request waits for it to end instead of being refused for something they never started.
fn is_momentary(name: &MotionName) -> bool {
    matches!(name, MotionName::TakeUpSlack)
}

impl Shared {
    fn running(&self) -> MutexGuard<'_, Option<MotionName>> {
        self.running.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

impl MotionLock {
    /// Takes the lock for the motion `what` (`move to (1.500, 1.500, 1.000)`).
    pub fn try_acquire(&self, what: MotionName) -> Result<MotionGuard, Busy> {
        let deadline = Instant::now() + MOMENTARY_WAIT;
        let mut running = self.shared.running();
        while let Some(moving) = running.as_ref() {
            let now = Instant::now();
            if !is_momentary(moving) || now >= deadline {
                return Err(Busy { moving: moving.clone() });
            }
            running = self
                .shared
                .released
                .wait_timeout(running, deadline - now)
                .unwrap_or_else(|poisoned| poisoned.into_inner())
                .0;
        }
        *running = Some(what);
        Ok(MotionGuard {
            shared: self.shared.clone(),
        })
    }

    /// What is moving, if anything (reading never waits for a motion).
    pub fn current(&self) -> Option<MotionName> {
        self.shared.running().clone()
    }
}

impl Drop for MotionGuard {
    fn drop(&mut self) {
        *self.shared.running() = None;
        self.shared.released.notify_all();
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

    #[test]
    fn a_request_waits_behind_housekeeping_that_ends_and_is_refused_behind_housekeeping_that_does_not() {
        let lock = MotionLock::default();
        let keeper = lock.try_acquire(MotionName::TakeUpSlack).unwrap();
        let releaser = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(20));
            drop(keeper);
        });
        assert!(lock.try_acquire(MotionName::RestoreLengths).is_ok());
        releaser.join().unwrap();

        let _stuck = lock.try_acquire(MotionName::TakeUpSlack).unwrap();
        assert_eq!(
            lock.try_acquire(MotionName::RestoreLengths).unwrap_err(),
            Busy {
                moving: MotionName::TakeUpSlack
            }
        );
    }
}
