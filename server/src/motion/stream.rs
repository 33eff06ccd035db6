//! Running motions: setpoints streamed to every drive, and the end of a motion (lock released, lengths
//! remembered, clients told).

use super::lock::MotionGuard;
use super::service::Inner;
use super::{Coil, MotionEvent};
use crate::config::ConfigError;
use crate::drive::DriveError;
use cablebot_shared::{LinePlan, MotionLimits, RobotDesign, Vec3};
use std::sync::Arc;
use std::time::Duration;
use tokio::time::{interval, MissedTickBehavior};

/// Engages a coil and sets its speed (counts/s) and the drive's acceleration cap for a move.
pub(super) async fn prepare(coil: &Coil, speed: f64, limits: &MotionLimits) -> Result<(), DriveError> {
    let caps = Coil::drive_limits(&coil.winch, limits);
    coil.drive.engage(true).await?;
    coil.drive
        .set_motion_limits(speed.min(caps.max_velocity), caps.max_acceleration)
        .await
}

/// Why a motion ended before its end.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Halt {
    /// The emergency stop.
    Emergency,
    /// A coil fault or a drive that did not answer ("coil A: motor not detected").
    Fault(String),
    /// The planner refused a setpoint (it checks every one).
    Planner(String),
    /// Anything else, in words (a lost heartbeat, the workspace boundary, an abort).
    Other(String),
}

impl std::fmt::Display for Halt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Halt::Emergency => f.write_str("emergency stop"),
            Halt::Fault(reason) | Halt::Planner(reason) | Halt::Other(reason) => f.write_str(reason),
        }
    }
}

/// What a running line's supervisor says at every tick.
pub(super) enum Verdict {
    /// Keep going.
    Go,
    /// Brake smoothly on the line and end there (a released jog button, a pause, an abort).
    Brake,
    /// Stop every drive now and end with this reason (a lost heartbeat).
    Halt(Halt),
}

/// How a line ended without a fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum LineEnd {
    /// At its end point.
    Arrived,
    /// Braked on the line when the supervisor asked.
    Braked,
}

/// Streams the straight line from `from` to `to`: at every tick each drive gets the next setpoint's
/// count as target, with a speed that reaches it in one tick, so all cables move in step and the
/// platform stays on the line.
pub(super) async fn run_line(inner: Arc<Inner>, guard: MotionGuard, from: Vec3, to: Vec3, what: String) {
    let mut stops = inner.stops.subscribe();
    let outcome = stream_line(&inner, from, to, &mut stops, &|| Verdict::Go)
        .await
        .map(|_| ());
    finish(&inner, guard, what, outcome);
}

/// Plans and streams one line with the current geometry (the caller holds the motion lock, so the geometry
/// cannot change meanwhile), asking `supervise` at every tick.
pub(super) async fn stream_line(
    inner: &Inner,
    from: Vec3,
    to: Vec3,
    stops: &mut tokio::sync::watch::Receiver<u64>,
    supervise: &(dyn Fn() -> Verdict + Sync),
) -> Result<LineEnd, Halt> {
    let design = inner.design();
    let plan = LinePlan::new(&*design, &from, &to, &inner.limits).map_err(|error| Halt::Planner(error.to_string()))?;
    stream_plan(inner, plan, stops, supervise).await
}

async fn stream_plan(
    inner: &Inner,
    mut plan: LinePlan<'_>,
    stops: &mut tokio::sync::watch::Receiver<u64>,
    supervise: &(dyn Fn() -> Verdict + Sync),
) -> Result<LineEnd, Halt> {
    let dt = 1.0 / inner.limits.rate_hz;
    let fault = |coil: &Coil, error: DriveError| Halt::Fault(format!("coil {}: {error}", coil.name));
    for coil in &inner.coils {
        let caps = Coil::drive_limits(&coil.winch, &inner.limits);
        coil.drive.engage(true).await.map_err(|error| fault(coil, error))?;
        coil.drive
            .set_motion_limits(caps.max_velocity, caps.max_acceleration)
            .await
            .map_err(|error| fault(coil, error))?;
    }
    let mut previous: Vec<f64> = inner.coils.iter().map(|coil| coil.drive.status().position).collect();
    let mut ticks = interval(Duration::from_secs_f64(dt));
    ticks.set_missed_tick_behavior(MissedTickBehavior::Delay);
    // The first setpoint is where the platform already is; each tick sends the next one.
    plan.next();
    let mut end = LineEnd::Arrived;
    loop {
        tokio::select! {
            biased;
            _ = stops.changed() => return Err(Halt::Emergency),
            _ = ticks.tick() => {}
        }
        if end == LineEnd::Arrived {
            match supervise() {
                Verdict::Go => {}
                Verdict::Brake => {
                    plan.stop();
                    end = LineEnd::Braked;
                }
                Verdict::Halt(halt) => {
                    stop_drives(inner).await;
                    let all: Vec<usize> = (0..inner.coils.len()).collect();
                    wait_until_still(inner, &all, stops).await?;
                    return Err(halt);
                }
            }
        }
        let Some(setpoint) = plan.next() else { break };
        let setpoint = setpoint.map_err(|error| Halt::Planner(error.to_string()))?;
        for ((coil, target), last) in inner
            .coils
            .iter()
            .zip(setpoint.motor_steps.iter())
            .zip(previous.iter_mut())
        {
            let target = *target as f64;
            let caps = Coil::drive_limits(&coil.winch, &inner.limits);
            // 10 % above the speed that covers this tick's step, so the drive never falls behind.
            let speed = ((target - *last).abs() / dt * 1.1).clamp(1.0, caps.max_velocity);
            coil.drive
                .set_motion_limits(speed, caps.max_acceleration)
                .await
                .map_err(|error| fault(coil, error))?;
            coil.drive.move_to(target).await.map_err(|error| fault(coil, error))?;
            *last = target;
        }
    }
    let all: Vec<usize> = (0..inner.coils.len()).collect();
    wait_until_still(inner, &all, stops).await?;
    Ok(end)
}

/// Tells every drive to stop at once (their own deceleration), without waiting for the lock.
pub(super) async fn stop_drives(inner: &Inner) {
    for coil in &inner.coils {
        if let Err(error) = coil.drive.stop().await {
            tracing::warn!(coil = %coil.name, "cannot stop: {error}");
        }
    }
}

/// Holds the lock while the given coils turn, until they stop by themselves or the emergency stop.
pub(super) async fn wait_for_coils(inner: Arc<Inner>, guard: MotionGuard, what: String, coils: Vec<usize>) {
    let mut stops = inner.stops.subscribe();
    let outcome = wait_until_still(&inner, &coils, &mut stops).await;
    finish(&inner, guard, what, outcome);
}

pub(super) async fn wait_until_still(
    inner: &Inner,
    coils: &[usize],
    stops: &mut tokio::sync::watch::Receiver<u64>,
) -> Result<(), Halt> {
    let mut ticks = interval(Duration::from_millis(10));
    loop {
        tokio::select! {
            biased;
            _ = stops.changed() => return Err(Halt::Emergency),
            _ = ticks.tick() => {}
        }
        let statuses: Vec<_> = coils.iter().map(|&i| (i, inner.coils[i].drive.status())).collect();
        if let Some((i, status)) = statuses
            .iter()
            .find(|(_, status)| !status.attached || status.error.is_some())
        {
            let message = status.error.clone().unwrap_or_else(|| "motor not detected".into());
            return Err(Halt::Fault(format!("coil {}: {message}", inner.coils[*i].name)));
        }
        if statuses.iter().all(|(_, status)| !status.moving) {
            return Ok(());
        }
    }
}

/// The end of every motion: lengths remembered, progress cleared, clients told, lock released (by drop).
pub(super) fn finish(inner: &Inner, guard: MotionGuard, what: String, outcome: Result<(), Halt>) {
    if let Err(error) = remember_lengths(inner) {
        tracing::error!("cannot remember the cable lengths: {error}");
    }
    if let Ok(mut running) = inner.running.lock() {
        *running = None;
    }
    let event = match outcome {
        Ok(()) => MotionEvent::MotionFinished { motion: what },
        Err(halt) => {
            let reason = halt.to_string();
            tracing::warn!(motion = %what, %reason, "motion ended early");
            MotionEvent::MotionStopped {
                motion: Some(what),
                reason,
            }
        }
    };
    drop(guard);
    let _ = inner.events.send(event);
}

/// Stores the current cable lengths, so a restart can offer to restore them.
pub(super) fn remember_lengths(inner: &Inner) -> Result<(), ConfigError> {
    let design = inner.design();
    let lengths: Option<Vec<f64>> = inner
        .coils
        .iter()
        .zip(design.winches())
        .map(|(coil, winch)| coil.length(winch))
        .collect();
    if let Some(lengths) = lengths {
        inner
            .config
            .update(|config| config.last_lengths = Some(lengths.clone()))?;
        if let Ok(mut known) = inner.last_lengths.lock() {
            *known = Some(lengths);
        }
    }
    Ok(())
}
