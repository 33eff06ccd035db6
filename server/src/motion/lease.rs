//! The lease: the running motion's hold on the drives, from [`MotionHandle::begin`] to its end. It holds the
//! one motion lock, watches the emergency stop, and offers the few verbs every kind of motion is made of —
//! check a line, stream a line under a supervisor, turn a coil, wait for the coils, pause — then ends the
//! motion with an outcome: lengths remembered, clients told, lock released. Dropped without
//! [`Lease::finish`], it ends as its lines went. A lease never announced ([`Lease::started`]) ends quietly:
//! the command was refused before anything moved.
//!
//! [`MotionHandle::begin`]: super::handle::MotionHandle::begin

use super::coils::Coil;
use super::core::{lock, Core, Running};
use super::lock::MotionGuard;
use super::stream;
use super::supervisor::{never, Halt, LineEnd, Supervisor};
use crate::drive::DriveError;
use cablebot_app::wire::{MotionEvent, MotionName, ProgramCause, Said, Started};
use cablebot_shared::{LinePlan, Refusal, RobotDesign, Vec3};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::sync::watch;

pub struct Lease {
    core: Arc<Core>,
    what: MotionName,
    /// Taken at the end: a lease ends once.
    guard: Mutex<Option<MotionGuard>>,
    /// Subscribed when the lock was taken and never marked seen: every copy sees any stop since then.
    stops: watch::Receiver<u64>,
    announced: AtomicBool,
    /// Why a [`Lease::line_to`] or a [`Lease::pause`] ended early: every later one is refused with it.
    halted: Mutex<Option<Halt>>,
}

impl Lease {
    pub(super) fn new(core: Arc<Core>, guard: MotionGuard, what: MotionName) -> Self {
        Self {
            stops: core.stops.subscribe(),
            core,
            what,
            guard: Mutex::new(Some(guard)),
            announced: AtomicBool::new(false),
            halted: Mutex::new(None),
        }
    }

    /// Announces the motion, its planned duration (0: until it ends) and its line, which every client's
    /// progress and preview show.
    pub fn started(&self, duration_s: f64, line: Option<(Vec3, Vec3)>) -> Started {
        self.core.set_running(Some(Running {
            started: Instant::now(),
            duration_s,
            line,
        }));
        self.announce(duration_s)
    }

    /// Announces a motion of unknown length (a program): no progress; each line shows itself
    /// while it runs ([`Lease::show_line`]).
    pub fn started_untimed(&self) -> Started {
        self.announce(0.0)
    }

    fn announce(&self, duration_s: f64) -> Started {
        self.announced.store(true, Ordering::SeqCst);
        let motion = self.what.to_string();
        let _ = self.core.events.send(MotionEvent::MotionStarted {
            motion: motion.clone(),
            duration_s,
        });
        Started { motion, duration_s }
    }

    /// The coil at `index`.
    pub fn coil(&self, index: usize) -> &Coil {
        &self.core.coils[index]
    }

    /// Where the platform is, from the drives now (not the last published state), or why it is unknown.
    pub fn position(&self) -> Result<Vec3, Said> {
        let design = self.core.design();
        let mut lengths = Vec::with_capacity(self.core.coils.len());
        for (coil, winch) in self.core.coils.iter().zip(design.winches()) {
            let status = coil.drive.status();
            if !status.attached || status.error.is_some() {
                return Err(Said::CoilFault {
                    coil: coil.name.clone(),
                    fault: crate::drive::status_fault(status.error.as_deref()),
                });
            }
            match coil.length(winch) {
                Some(length) => lengths.push(length),
                None => {
                    return Err(Said::CoilNotZeroed {
                        coil: coil.name.clone(),
                    })
                }
            }
        }
        let p = design
            .forward(&lengths)
            .map_err(|error| Said::PositionUnknownBecause { error })?
            .position;
        Ok(p)
    }

    /// The target and the whole line through the workspace check, a too-high tension told apart.
    pub fn check_line(&self, from: &Vec3, to: &Vec3) -> Result<(), (ProgramCause, Said)> {
        let design = self.core.design();
        let classify = |refusal: Refusal| match refusal {
            Refusal::TensionTooHigh { .. } => (ProgramCause::TensionLimit, Said::TensionLimit { refusal }),
            refusal => (ProgramCause::Workspace, Said::WorkspaceRefused { refusal }),
        };
        design.check(to).map_err(classify)?;
        match LinePlan::new(&*design, from, to, &self.core.limits) {
            Ok(_) => Ok(()),
            Err(cablebot_shared::GeometryError::Refused(refusal)) => Err(classify(refusal)),
            Err(error) => Err((ProgramCause::Workspace, Said::Geometry { error })),
        }
    }

    /// Shows the line about to stream as the running one (its progress and preview), until
    /// [`Lease::hide_line`].
    pub fn show_line(&self, from: Vec3, to: Vec3) {
        let duration_s = LinePlan::new(&*self.core.design(), &from, &to, &self.core.limits)
            .map(|plan| plan.summary().duration_s)
            .unwrap_or_default();
        self.core.set_running(Some(Running {
            started: Instant::now(),
            duration_s,
            line: Some((from, to)),
        }));
    }

    pub fn hide_line(&self) {
        self.core.set_running(None);
    }

    /// Streams the straight line from `from` to `to` under `supervisor`; however it ends early, no drive goes
    /// on to the setpoint it was last sent.
    pub(super) async fn stream_line(&self, from: Vec3, to: Vec3, supervisor: Supervisor<'_>) -> Result<LineEnd, Halt> {
        let mut stops = self.stops();
        stream::stream_line(&self.core, from, to, &mut stops, supervisor).await
    }

    /// Goes from where the platform is to `to` along a straight line, shown as the running line: refused
    /// (nothing moves) when the workspace check or the tension limit refuses it; the reason when it ended
    /// early (STOP, a fault), and every later line or pause is refused with that reason.
    pub async fn line_to(&self, to: Vec3) -> Result<(), Said> {
        self.go_on()?;
        let from = self.position().map_err(|said| self.halt(Halt::Other(said)))?;
        if let Err((_, said)) = self.check_line(&from, &to) {
            return Err(self.halt(Halt::Planner(said)));
        }
        self.show_line(from, to);
        let outcome = self.stream_line(from, to, Supervisor::at_ticks(&never)).await;
        self.hide_line();
        outcome.map(|_| ()).map_err(|halt| self.halt(halt))
    }

    /// Waits `duration` holding the lock (the platform at rest); the reason if STOP came meanwhile.
    pub async fn pause(&self, duration: Duration) -> Result<(), Said> {
        self.go_on()?;
        tokio::select! {
            biased;
            () = self.stopped() => Err(self.halt(Halt::Emergency)),
            () = tokio::time::sleep(duration) => Ok(()),
        }
    }

    /// Engages the coil at `index` and sends it to the count `target` at its own speed; the others hold.
    pub async fn turn_coil_to(&self, index: usize, target: f64) -> Result<(), DriveError> {
        let coil = self.coil(index);
        stream::prepare(coil, coil.single_speed(&self.core.limits), &self.core.limits).await?;
        coil.drive.move_to(target).await
    }

    /// Runs the coil at `index` at its own speed, winding or unwinding, until stopped.
    pub async fn run_coil(&self, index: usize, wind: bool) -> Result<(), DriveError> {
        let coil = self.coil(index);
        let speed = coil.single_speed(&self.core.limits);
        let velocity = if wind { -speed } else { speed } * coil.winch.direction.sign();
        stream::prepare(coil, speed, &self.core.limits).await?;
        coil.drive.run(velocity).await
    }

    /// Holds the lock while the given coils turn, until they stop by themselves, a fault or the emergency
    /// stop; after an early end, until every drive has come to rest.
    pub(super) async fn wait_for_coils(&self, coils: &[usize]) -> Result<(), Halt> {
        let mut stops = self.stops();
        let outcome = stream::wait_until_still(&self.core, coils, &mut stops).await;
        if outcome.is_err() {
            self.settle().await;
        }
        outcome
    }

    /// Waits (holding the lock) until no drive turns any more: the lengths remembered at the end must be where
    /// the cables came to rest.
    pub async fn settle(&self) {
        stream::settle(&self.core).await;
    }

    /// The emergency stop as a receiver: changed at every stop since the lock was taken.
    pub(super) fn stops(&self) -> watch::Receiver<u64> {
        self.stops.clone()
    }

    /// Resolves at the emergency stop (at once if one came since the lock was taken).
    pub async fn stopped(&self) {
        let mut stops = self.stops();
        // The sender lives as long as the core, which this lease holds.
        let _ = stops.changed().await;
    }

    /// Why the motion stopped, as it says it: the emergency stop's own reason (STOP, a bump…).
    pub(super) fn said(&self, halt: &Halt) -> Said {
        match halt {
            Halt::Emergency => self.core.stop_said(),
            halt => halt.said(),
        }
    }

    /// The emergency stop's reason (the STOP button, a bump on the platform…).
    pub fn stop_said(&self) -> Said {
        self.core.stop_said()
    }

    /// Ends the motion: `motion_finished`, or `motion_stopped` with the reason of `outcome`; the lengths
    /// remembered, the running line cleared, the lock released (before the event, so a client told may move
    /// at once). Only the first end counts.
    pub(super) fn finish(&self, outcome: Result<(), Halt>) {
        let Some(guard) = lock(&self.guard).take() else { return };
        if self.announced.load(Ordering::SeqCst) {
            stream::finish(&self.core, guard, self.what.to_string(), outcome);
        }
    }

    /// Ends the motion as its lines went: `motion_stopped` with the reason a line or a pause ended early,
    /// `motion_finished` otherwise.
    pub fn end(self) {}

    fn go_on(&self) -> Result<(), Said> {
        match &*lock(&self.halted) {
            Some(halt) => Err(self.said(halt)),
            None => Ok(()),
        }
    }

    fn halt(&self, halt: Halt) -> Said {
        let said = self.said(&halt);
        *lock(&self.halted) = Some(halt);
        said
    }
}

impl Drop for Lease {
    fn drop(&mut self) {
        let outcome = match lock(&self.halted).take() {
            Some(halt) => Err(halt),
            None => Ok(()),
        };
        self.finish(outcome);
    }
}
