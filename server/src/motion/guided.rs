//! A motion made of straight lines that another part of the server chooses (the platform phone's align run,
//! `crate::platform::align`): it holds the one motion lock from [`MotionService::begin_guided`] to
//! [`GuidedMotion::finish`], every line checked against the workspace and the tension limit and streamed like
//! a move, and the emergency stop (STOP, a bump) ends it. The motion events are the usual ones.

use super::follow::{check_line, position_now};
use super::lock::MotionGuard;
use super::service::{Inner, Running};
use super::stream;
use super::supervisor::{Halt, Supervisor, Verdict};
use super::{MotionError, MotionEvent, MotionService};
use cablebot_app::wire::{MotionName, Said};
use cablebot_shared::{LinePlan, SuspendedDesign, Vec3};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tokio::sync::watch;

/// The running guided motion. Dropping it without [`GuidedMotion::finish`] ends it as finished.
pub struct GuidedMotion {
    inner: Arc<Inner>,
    guard: Option<MotionGuard>,
    what: String,
    stops: watch::Receiver<u64>,
    /// Why it ended early, once it did: every later line is refused with the same reason.
    halted: Option<Halt>,
}

impl MotionService {
    /// Takes the motion lock for `what` (refused with `busy` while anything moves, or when the position is
    /// unknown) and announces it; STOP from now on ends it.
    pub fn begin_guided(&self, what: MotionName) -> Result<GuidedMotion, MotionError> {
        self.current_position()?;
        let guard = self.inner.lock.try_acquire(what.clone())?;
        let stops = self.inner.stops.subscribe();
        let _ = self.inner.events.send(MotionEvent::MotionStarted {
            motion: what.to_string(),
            duration_s: 0.0,
        });
        Ok(GuidedMotion {
            inner: self.inner.clone(),
            guard: Some(guard),
            what: what.to_string(),
            stops,
            halted: None,
        })
    }
}

impl GuidedMotion {
    /// Where the platform is, from the drives now.
    pub fn position(&self) -> Result<Vec3, Said> {
        position_now(&self.inner)
    }

    /// The geometry the lines are checked with.
    pub fn design(&self) -> Arc<SuspendedDesign> {
        self.inner.design()
    }

    /// Goes from where the platform is to `to` along a straight line: refused (nothing moves) when the
    /// workspace check or the tension limit refuses it; the reason when it ended early (STOP, a fault).
    pub async fn line_to(&mut self, to: Vec3) -> Result<(), Said> {
        self.go_on()?;
        let from = self.position().map_err(|said| self.halt(Halt::Other(said)))?;
        let design = self.inner.design();
        if let Err((_, said)) = check_line(&*design, &from, &to, &self.inner) {
            return Err(self.halt(Halt::Planner(said)));
        }
        let duration_s = LinePlan::new(&*design, &from, &to, &self.inner.limits)
            .map(|plan| plan.summary().duration_s)
            .unwrap_or_default();
        self.set_running(Some(Running {
            started: Instant::now(),
            duration_s,
            line: Some((from, to)),
        }));
        let outcome = stream::stream_line(
            &self.inner,
            from,
            to,
            &mut self.stops,
            Supervisor::at_ticks(&|| Verdict::Go),
        )
        .await;
        self.set_running(None);
        outcome.map(|_| ()).map_err(|halt| self.halt(halt))
    }

    /// Waits `duration` holding the lock (the platform at rest); the reason if STOP came meanwhile.
    pub async fn pause(&mut self, duration: Duration) -> Result<(), Said> {
        self.go_on()?;
        tokio::select! {
            biased;
            _ = self.stops.changed() => Err(self.halt(Halt::Emergency)),
            () = tokio::time::sleep(duration) => Ok(()),
        }
    }

    /// Ends the motion: the lock released, `motion_finished` or, if a line ended early, `motion_stopped`
    /// with its reason.
    pub fn finish(mut self) {
        self.end();
    }

    fn go_on(&self) -> Result<(), Said> {
        match &self.halted {
            Some(halt) => Err(self.said(halt)),
            None => Ok(()),
        }
    }

    fn halt(&mut self, halt: Halt) -> Said {
        let said = self.said(&halt);
        self.halted = Some(halt);
        said
    }

    /// As the stopped motion says it: the emergency stop's own reason (STOP, a bump…).
    fn said(&self, halt: &Halt) -> Said {
        match halt {
            Halt::Emergency => self.inner.stop_said(),
            halt => halt.said(),
        }
    }

    fn set_running(&self, running: Option<Running>) {
        *self
            .inner
            .running
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner()) = running;
    }

    fn end(&mut self) {
        let Some(guard) = self.guard.take() else { return };
        let outcome = match self.halted.take() {
            Some(halt) => Err(halt),
            None => Ok(()),
        };
        stream::finish(&self.inner, guard, std::mem::take(&mut self.what), outcome);
    }
}

impl Drop for GuidedMotion {
    fn drop(&mut self) {
        self.end();
    }
}
