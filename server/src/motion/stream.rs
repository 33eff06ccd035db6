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

/// Streams the straight line from `from` to `to`: at every tick each drive gets the next setpoint's
/// count as target, with a speed that reaches it in one tick, so all cables move in step and the
/// platform stays on the line.
pub(super) async fn run_line(inner: Arc<Inner>, guard: MotionGuard, from: Vec3, to: Vec3, what: String) {
    let mut stops = inner.stops.subscribe();
    // The motion lock is held: the geometry cannot change until this motion ends.
    let design = inner.design();
    let outcome = match LinePlan::new(&*design, &from, &to, &inner.limits) {
        Ok(plan) => stream_plan(&inner, plan, &mut stops).await,
        Err(error) => Err(error.to_string()),
    };
    finish(&inner, guard, what, outcome);
}

async fn stream_plan(
    inner: &Inner,
    plan: LinePlan<'_>,
    stops: &mut tokio::sync::watch::Receiver<u64>,
) -> Result<(), String> {
    let dt = 1.0 / inner.limits.rate_hz;
    for coil in &inner.coils {
        let caps = Coil::drive_limits(&coil.winch, &inner.limits);
        coil.drive
            .engage(true)
            .await
            .map_err(|error| format!("coil {}: {error}", coil.name))?;
        coil.drive
            .set_motion_limits(caps.max_velocity, caps.max_acceleration)
            .await
            .map_err(|error| format!("coil {}: {error}", coil.name))?;
    }
    let mut previous: Vec<f64> = inner.coils.iter().map(|coil| coil.drive.status().position).collect();
    let mut ticks = interval(Duration::from_secs_f64(dt));
    ticks.set_missed_tick_behavior(MissedTickBehavior::Delay);
    // The first setpoint is where the platform already is; each tick sends the next one.
    for setpoint in plan.skip(1) {
        let setpoint = setpoint.map_err(|error| error.to_string())?;
        tokio::select! {
            biased;
            _ = stops.changed() => return Err("emergency stop".into()),
            _ = ticks.tick() => {}
        }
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
                .map_err(|error| format!("coil {}: {error}", coil.name))?;
            coil.drive
                .move_to(target)
                .await
                .map_err(|error| format!("coil {}: {error}", coil.name))?;
            *last = target;
        }
    }
    let all: Vec<usize> = (0..inner.coils.len()).collect();
    wait_until_still(inner, &all, stops).await
}

/// Holds the lock while the given coils turn, until they stop by themselves or the emergency stop.
pub(super) async fn wait_for_coils(inner: Arc<Inner>, guard: MotionGuard, what: String, coils: Vec<usize>) {
    let mut stops = inner.stops.subscribe();
    let outcome = wait_until_still(&inner, &coils, &mut stops).await;
    finish(&inner, guard, what, outcome);
}

async fn wait_until_still(
    inner: &Inner,
    coils: &[usize],
    stops: &mut tokio::sync::watch::Receiver<u64>,
) -> Result<(), String> {
    let mut ticks = interval(Duration::from_millis(10));
    loop {
        tokio::select! {
            biased;
            _ = stops.changed() => return Err("emergency stop".into()),
            _ = ticks.tick() => {}
        }
        let statuses: Vec<_> = coils.iter().map(|&i| (i, inner.coils[i].drive.status())).collect();
        if let Some((i, status)) = statuses
            .iter()
            .find(|(_, status)| !status.attached || status.error.is_some())
        {
            let message = status.error.clone().unwrap_or_else(|| "motor not detected".into());
            return Err(format!("coil {}: {message}", inner.coils[*i].name));
        }
        if statuses.iter().all(|(_, status)| !status.moving) {
            return Ok(());
        }
    }
}

/// The end of every motion: lengths remembered, progress cleared, clients told, lock released (by drop).
fn finish(inner: &Inner, guard: MotionGuard, what: String, outcome: Result<(), String>) {
    if let Err(error) = remember_lengths(inner) {
        tracing::error!("cannot remember the cable lengths: {error}");
    }
    if let Ok(mut running) = inner.running.lock() {
        *running = None;
    }
    let event = match outcome {
        Ok(()) => MotionEvent::MotionFinished { motion: what },
        Err(reason) => {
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
