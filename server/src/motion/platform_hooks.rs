//! What the platform phone's hub (`crate::platform`) needs of the motion service beyond its public commands:
//! the emergency stop with another reason than the STOP button's, what holds the lock, and the event stream.

use super::{stream, MotionEvent, MotionService};
use crate::drive::DriveError;
use cablebot_app::wire::{MotionName, Said};
use std::time::{Duration, Instant};

/// How long the reason of a stop waits for the stopped motion to end before it goes out anyway.
const REASON_WAIT: Duration = Duration::from_secs(5);

impl MotionService {
    /// The emergency stop exactly as [`MotionService::stop`] does it (every drive told at once, the running
    /// motion ended, never waiting for the lock); returns once every drive has taken it. `said` goes on the
    /// event stream as a `motion_stopped` once the stopped motion has ended: that motion only knows the stop
    /// counter moved and says "emergency stop", so the reason comes after it, as the last word every page shows.
    pub async fn stop_because(&self, said: Said) -> Vec<(String, DriveError)> {
        let stopped = self.inner.lock.current();
        self.inner.stops.send_modify(|generation| *generation += 1);
        let failures = stream::stop_drives(&self.inner).await;
        let service = self.clone();
        tokio::spawn(async move {
            let deadline = Instant::now() + REASON_WAIT;
            while stopped.is_some() && service.inner.lock.current().is_some() && Instant::now() < deadline {
                tokio::time::sleep(Duration::from_millis(5)).await;
            }
            // The motion frees the lock, then publishes its end.
            tokio::time::sleep(Duration::from_millis(20)).await;
            let _ = service.inner.events.send(MotionEvent::MotionStopped {
                motion: stopped.map(|motion| motion.to_string()),
                reason: said.to_string(),
                said,
            });
        });
        failures
    }

    /// What holds the motion lock now, if anything (read at once, unlike the published state).
    pub fn running_motion(&self) -> Option<MotionName> {
        self.inner.lock.current()
    }

    /// Publishes an event to every event-stream client.
    pub fn publish(&self, event: MotionEvent) {
        let _ = self.inner.events.send(event);
    }
}
