//! What the platform phone's hub (`crate::platform`) needs of the motion service beyond its public commands:
//! what holds the lock, and the event stream. (Its stop is [`MotionService::stop_because`].)

use super::{MotionEvent, MotionService};
use cablebot_app::wire::MotionName;

impl MotionService {
    /// What holds the motion lock now, if anything (read at once, unlike the published state).
    pub fn running_motion(&self) -> Option<MotionName> {
        self.inner.lock.current()
    }

    /// Publishes an event to every event-stream client.
    pub fn publish(&self, event: MotionEvent) {
        let _ = self.inner.events.send(event);
    }
}
