//! The handle: what every kind of motion may ask of the motion service without moving anything — the state,
//! the events, the geometry, the configuration, the emergency stop, where the platform is, the saved points,
//! the commanded log — and [`MotionHandle::begin`], the one way to move: it takes the motion lock and hands
//! back a [`Lease`]. Reading never waits for the lock; the emergency stop waits for nothing.

use super::coils::Coil;
use super::commanded_log::CommandedLine;
use super::core::{lock, Core};
use super::error::{geometry_error, not_ready, ready_status, MotionError};
use super::lease::Lease;
use super::lock::MotionGuard;
use super::monitor;
use super::panel::Panel;
use super::stream;
use super::supervisor::{never, Supervisor};
use crate::config::{ConfigError, ConfigStore, SavedPosition};
use crate::drive::DriveError;
use cablebot_app::wire::{MotionEvent, MotionName, RobotState, Said, Started};
use cablebot_shared::{LinePlan, MotionLimits, RobotDesign, SuspendedDesign, Vec3};
use std::sync::Arc;
use std::time::Instant;
use tokio::sync::{broadcast, watch};

#[derive(Clone)]
pub struct MotionHandle {
    core: Arc<Core>,
}

impl MotionHandle {
    /// Takes ownership of the drives (one per coil, in config order) and starts the state monitor.
    pub(super) fn start(coils: Vec<Coil>, design: SuspendedDesign, limits: MotionLimits, config: ConfigStore) -> Self {
        let core = Arc::new(Core::new(coils, design, limits, config));
        // The first state is read now, so the very first request already knows where the platform is.
        core.state.send_replace(monitor::read(&core));
        monitor::spawn(core.clone());
        Self { core }
    }

    /// Adds a kind's part to every state published from now on.
    pub(super) fn show(&self, panel: Arc<dyn Panel>) {
        self.core
            .panels
            .write()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .push(panel);
    }

    /// The latest state (never waits for a motion).
    pub fn state(&self) -> RobotState {
        self.core.state.borrow().clone()
    }

    pub fn watch_state(&self) -> watch::Receiver<RobotState> {
        self.core.state.subscribe()
    }

    pub fn events(&self) -> broadcast::Receiver<MotionEvent> {
        self.core.events.subscribe()
    }

    /// Publishes an event to every event-stream client.
    pub fn publish(&self, event: MotionEvent) {
        let _ = self.core.events.send(event);
    }

    /// Reads and publishes the state at once (after a command that changes it), so that the next request
    /// already sees the change.
    pub fn publish_state(&self) {
        monitor::publish_now(&self.core);
    }

    /// Publishes the state now (after a change behind the service's back, such as a simulator reset) and
    /// remembers the cable lengths.
    pub fn refresh_state(&self) -> Result<(), MotionError> {
        self.publish_state();
        Ok(self.remember_lengths()?)
    }

    /// Stores the current cable lengths, so a restart can offer to restore them.
    pub fn remember_lengths(&self) -> Result<(), ConfigError> {
        stream::remember_lengths(&self.core)
    }

    /// The current geometry (it changes when the coil coordinates are edited).
    pub fn design(&self) -> Arc<SuspendedDesign> {
        self.core.design()
    }

    /// Replaces the geometry of every later motion and of the monitor; only while holding the motion lock.
    pub fn replace_design(&self, _held: &MotionGuard, design: SuspendedDesign) {
        self.core.set_design(design);
    }

    pub fn config(&self) -> &ConfigStore {
        &self.core.config
    }

    pub fn limits(&self) -> &MotionLimits {
        &self.core.limits
    }

    /// The coils, in config order (their status is read from the drives, never waiting).
    pub fn coils(&self) -> &[Coil] {
        &self.core.coils
    }

    /// Number of coils.
    pub fn coil_count(&self) -> usize {
        self.core.coils.len()
    }

    /// What holds the motion lock now, if anything (read at once, unlike the published state).
    pub fn running_motion(&self) -> Option<MotionName> {
        self.core.lock.current()
    }

    /// Holds the motion lock for a change that is not a motion (zeroing, a new layout, resetting the
    /// simulator): refused with `busy` while a motion runs, and no motion starts until the guard is dropped.
    pub fn exclusive(&self, what: MotionName) -> Result<MotionGuard, MotionError> {
        Ok(self.core.lock.try_acquire(what)?)
    }

    /// Takes the motion lock for the motion `what` without waiting (refused with `busy` naming what moves).
    /// The emergency stop ends it from now on; it is announced by [`Lease::started`].
    pub fn begin(&self, what: MotionName) -> Result<Lease, MotionError> {
        let guard = self.core.lock.try_acquire(what.clone())?;
        Ok(Lease::new(self.core.clone(), guard, what))
    }

    /// Emergency stop: tells every drive to stop at once and ends the running motion. Never waits for
    /// the motion lock; returns when every drive has taken the stop, or after [`stream::STOP_WAIT`] naming
    /// the drives that did not (a hung link cannot hold the answer back).
    pub async fn stop(&self) -> Vec<(String, DriveError)> {
        self.stop_because(Said::EmergencyStop).await
    }

    /// The emergency stop for another reason than the STOP button (a bump on the platform, a phone gone
    /// silent): the same stop, and every motion it ends says `said`.
    pub async fn stop_because(&self, said: Said) -> Vec<(String, DriveError)> {
        *lock(&self.core.stop_reason) = said.clone();
        self.core.stops.send_modify(|generation| *generation += 1);
        let failures = stream::stop_drives(&self.core).await;
        self.publish(MotionEvent::MotionStopped {
            motion: self.core.lock.current().map(|motion| motion.to_string()),
            reason: said.to_string(),
            said,
        });
        failures
    }

    /// The platform's position, or why it is unknown, naming the first coil at fault.
    pub fn position(&self) -> Result<Vec3, MotionError> {
        if let Some([x, y, z]) = self.state().position {
            return Ok(Vec3::new(x, y, z));
        }
        for coil in &self.core.coils {
            ready_status(coil)?;
        }
        Err(not_ready("position", Said::PositionUnknown))
    }

    pub fn positions(&self) -> Vec<SavedPosition> {
        self.core.config.get().positions
    }

    /// The saved position `name`.
    pub fn saved(&self, name: &str) -> Result<SavedPosition, MotionError> {
        self.positions()
            .into_iter()
            .find(|p| p.name == name)
            .ok_or_else(|| MotionError::NotFound {
                field: "name".into(),
                said: Said::NoSavedPosition { name: name.into() },
            })
    }

    /// Where a saved position is now, or that it was deleted since the motion that names it started.
    pub fn saved_point(&self, name: &str) -> Result<Vec3, Said> {
        self.saved(name)
            .map(|saved| saved.point())
            .map_err(|_| Said::SavedPositionGone { name: name.into() })
    }

    /// The lines still moving at or after `since`, oldest first.
    pub fn commanded_lines(&self, since: Instant) -> Vec<CommandedLine> {
        self.core.commanded().lines_since(since)
    }

    /// What the planner commanded at `at` (robot frame, m/s²): zero when no line ran.
    pub fn commanded_at(&self, at: Instant) -> Vec3 {
        self.core.commanded().at(at)
    }

    /// One straight line as a motion of its own: planned (which checks the workspace), then the lock, then
    /// streamed in its own task to its end.
    pub fn line(&self, from: Vec3, to: Vec3, what: MotionName) -> Result<Started, MotionError> {
        let duration = {
            let design = self.design();
            // A start outside the workspace is not the target's fault: usually a coil was zeroed away from its
            // mark. Say so, and how to get out (one coil at a time, or zero again).
            if let Err(refusal) = design.check(&from) {
                return Err(not_ready(
                    "position",
                    Said::OutsideWorkspace {
                        position: from.into(),
                        refusal,
                    },
                ));
            }
            let plan = LinePlan::new(&*design, &from, &to, self.limits()).map_err(geometry_error)?;
            plan.summary().duration_s
        };
        let lease = self.begin(what)?;
        let started = lease.started(duration, Some((from, to)));
        tokio::spawn(async move {
            let outcome = lease.stream_line(from, to, Supervisor::at_ticks(&never)).await;
            lease.finish(outcome.map(|_| ()));
        });
        Ok(started)
    }
}
