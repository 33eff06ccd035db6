//! The silence watch: while the obstacle stop is on and a motion runs, a platform phone that sent nothing for
//! more than [`MAX_SILENCE_S`] stops the motion ("platform phone lost"): a safety that silently disappears
//! is worse than none. Also when the phone left: the switch stays on until someone switches it off.

use super::hub::Hub;
use super::reaction::motion_runs;
use cablebot_app::wire::Said;
use std::time::Duration;

/// Longest silence of the platform phone during a motion with the obstacle stop on (s).
pub const MAX_SILENCE_S: f64 = 0.5;
/// How often the watch looks: one motion tick.
const TICK: Duration = Duration::from_millis(20);

/// Watches for as long as the server runs.
pub fn spawn(hub: Hub) {
    tokio::spawn(async move {
        let mut tick = tokio::time::interval(TICK);
        tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        // One stop per motion: the motion keeps the lock while it brakes.
        let mut stopped = false;
        loop {
            tick.tick().await;
            let (obstacle, silent_s) = hub.watch();
            if !motion_runs(hub.service()) {
                stopped = false;
                continue;
            }
            if obstacle && !stopped && silent_s > MAX_SILENCE_S {
                stopped = true;
                let said = Said::PlatformPhoneLost {
                    silent_s,
                    max_s: MAX_SILENCE_S,
                };
                tracing::warn!(reason = %said, "obstacle stop");
                hub.service().handle().stop_because(said).await;
            }
        }
    });
}
