//! The engine's hands on the drives: setpoints streamed to every drive along a line, the emergency stop told
//! to every drive at once, waiting for the coils to come to rest, and the end of a motion (lock released,
//! lengths remembered, clients told).

use super::coils::Coil;
use super::core::Core;
use super::lock::MotionGuard;
use super::supervisor::{Halt, LineEnd, Supervisor, Verdict};
use crate::config::ConfigError;
use crate::drive::DriveError;
use cablebot_app::wire::{DriveFault, MotionEvent, Said};
use cablebot_shared::{LinePlan, MotionLimits, RobotDesign, Vec3};
use std::future::Future;
use std::time::Duration;
use tokio::time::{interval, MissedTickBehavior};

/// Longest a drive may take to accept one order while a line streams (five setpoint periods at 50 Hz). A
/// drive slower than that cannot follow the line: the others would run ahead of it and pull the platform off
/// its path, so the motion ends, naming the coil, and every drive is told to stop.
pub const COMMAND_DEADLINE: Duration = Duration::from_millis(100);
/// Over how many setpoint periods a drive that is off the line closes the gap (0.5 s at 50 Hz): longer than a
/// drive's position reports lag, so a late report never makes the drive rush ahead and stop in every tick.
const CATCH_UP_TICKS: f64 = 25.0;
/// How long stopping waits for each drive to take its stop before it goes on (the order stays on its way).
pub const STOP_WAIT: Duration = Duration::from_millis(250);

/// One order to a drive during a line, refused as a fault if the drive does not take it within
/// [`COMMAND_DEADLINE`].
async fn order(coil: &Coil, command: impl Future<Output = Result<(), DriveError>>) -> Result<(), Halt> {
    match tokio::time::timeout(COMMAND_DEADLINE, command).await {
        Ok(Ok(())) => Ok(()),
        Ok(Err(error)) => Err(Halt::Fault(Said::CoilFault {
            coil: coil.name.clone(),
            fault: crate::drive::fault_of(&error),
        })),
        Err(_) => Err(Halt::Fault(Said::CoilFault {
            coil: coil.name.clone(),
            fault: DriveFault::NoAnswer {
                ms: COMMAND_DEADLINE.as_millis() as u64,
            },
        })),
    }
}

/// Engages a coil and sets its speed (counts/s) and the drive's acceleration cap for a move.
pub(super) async fn prepare(coil: &Coil, speed: f64, limits: &MotionLimits) -> Result<(), DriveError> {
    let caps = Coil::drive_limits(&coil.winch, limits);
    coil.drive.engage(true).await?;
    coil.drive
        .set_motion_limits(speed.min(caps.max_velocity), caps.max_acceleration)
        .await
}

/// Plans and streams one line with the current geometry (the caller holds the motion lock, so the geometry
/// cannot change meanwhile), under `supervisor`.
pub(super) async fn stream_line(
    core: &Core,
    from: Vec3,
    to: Vec3,
    stops: &mut tokio::sync::watch::Receiver<u64>,
    supervisor: Supervisor<'_>,
) -> Result<LineEnd, Halt> {
    let design = core.design();
    let plan =
        LinePlan::new(&*design, &from, &to, &core.limits).map_err(|error| Halt::Planner(Said::Geometry { error }))?;
    let outcome = stream_plan(core, plan, stops, supervisor).await;
    if outcome.is_err() {
        // However the line ended early (a fault, a refused setpoint, the emergency stop, a lost heartbeat), no
        // drive may go on to the setpoint it was last sent. After an emergency stop this tells them again: a
        // setpoint sent at the very moment of the stop may have crossed it.
        stop_drives(core).await;
        settle(core).await;
    }
    outcome
}

/// Longest wait for braking drives to come to rest after a motion ended early.
const SETTLE_LIMIT: Duration = Duration::from_secs(2);

/// Waits (holding the lock) until no drive turns any more, or [`SETTLE_LIMIT`]: the lengths a motion
/// remembers at its end must be where the cables came to rest, not where they were while braking.
pub(super) async fn settle(core: &Core) {
    let deadline = tokio::time::Instant::now() + SETTLE_LIMIT;
    let mut ticks = interval(Duration::from_millis(5));
    while tokio::time::Instant::now() < deadline {
        ticks.tick().await;
        if core.coils.iter().all(|coil| !coil.drive.status().moving) {
            return;
        }
    }
    tracing::warn!(
        "a drive still turns {} s after the motion ended",
        SETTLE_LIMIT.as_secs()
    );
}

async fn stream_plan(
    core: &Core,
    mut plan: LinePlan<'_>,
    stops: &mut tokio::sync::watch::Receiver<u64>,
    supervisor: Supervisor<'_>,
) -> Result<LineEnd, Halt> {
    let dt = 1.0 / core.limits.rate_hz;
    for coil in &core.coils {
        let caps = Coil::drive_limits(&coil.winch, &core.limits);
        order(coil, coil.drive.engage(true)).await?;
        order(
            coil,
            coil.drive.set_motion_limits(caps.max_velocity, caps.max_acceleration),
        )
        .await?;
    }
    let mut previous: Vec<f64> = core.coils.iter().map(|coil| coil.drive.status().position).collect();
    let mut ticks = interval(Duration::from_secs_f64(dt));
    ticks.set_missed_tick_behavior(MissedTickBehavior::Delay);
    // What the platform phone's plot and the align run compare with: amended where this line brakes or ends.
    let line = core.commanded().begin(plan.summary(), dt);
    let outcome = stream_setpoints(core, &mut plan, &mut previous, &mut ticks, stops, supervisor, line).await;
    if outcome.is_err() {
        core.commanded().cut(line);
    }
    outcome
}

async fn stream_setpoints(
    core: &Core,
    plan: &mut LinePlan<'_>,
    previous: &mut [f64],
    ticks: &mut tokio::time::Interval,
    stops: &mut tokio::sync::watch::Receiver<u64>,
    supervisor: Supervisor<'_>,
    line: u64,
) -> Result<LineEnd, Halt> {
    let Supervisor {
        verdict: supervise,
        mut woken,
    } = supervisor;
    let dt = 1.0 / core.limits.rate_hz;
    // The first setpoint is where the platform already is; each tick sends the next one.
    plan.next();
    let mut taken: u64 = 1;
    let mut end = LineEnd::Arrived;
    loop {
        tokio::select! {
            biased;
            _ = stops.changed() => return Err(Halt::Emergency),
            // An abort or a pause brakes the line now, not up to a tick later.
            () = told(&mut woken), if end == LineEnd::Arrived => {}
            _ = ticks.tick() => {}
        }
        if end == LineEnd::Arrived {
            match supervise() {
                Verdict::Go => {}
                Verdict::Brake => {
                    plan.stop();
                    core.commanded().brake(line, taken.saturating_sub(1) as f64 * dt);
                    end = LineEnd::Braked;
                }
                Verdict::Halt(halt) => {
                    stop_drives(core).await;
                    let all: Vec<usize> = (0..core.coils.len()).collect();
                    wait_until_still(core, &all, stops).await?;
                    return Err(halt);
                }
            }
        }
        let Some(setpoint) = plan.next() else { break };
        taken += 1;
        core.commanded().sent(line);
        let setpoint = setpoint.map_err(|error| Halt::Planner(Said::Geometry { error }))?;
        for ((coil, target), last) in core
            .coils
            .iter()
            .zip(setpoint.motor_steps.iter())
            .zip(previous.iter_mut())
        {
            let target = *target as f64;
            let caps = Coil::drive_limits(&coil.winch, &core.limits);
            // 10 % above the speed that covers this tick's step, so the drive never falls behind; or, for a
            // drive far from the line (a coil wound alone before), the speed that closes that gap over
            // CATCH_UP_TICKS, so it catches up during the line instead of crawling after its end. The gap is
            // spread over many ticks because a drive reports its position late (a Phidget every 100 ms).
            let gap = (target - coil.drive.status().position).abs() / CATCH_UP_TICKS;
            let speed = ((target - *last).abs().max(gap) / dt * 1.1).clamp(1.0, caps.max_velocity);
            order(coil, coil.drive.set_motion_limits(speed, caps.max_acceleration)).await?;
            order(coil, coil.drive.move_to(target)).await?;
            *last = target;
        }
    }
    let all: Vec<usize> = (0..core.coils.len()).collect();
    wait_until_still(core, &all, stops).await?;
    Ok(end)
}

/// Resolves when `woken` is told; never without one (or once its sender is gone).
async fn told(woken: &mut Option<tokio::sync::watch::Receiver<()>>) {
    if let Some(receiver) = woken {
        if receiver.changed().await.is_ok() {
            return;
        }
    }
    std::future::pending().await
}

/// Tells every drive to stop at once (their own deceleration), without waiting for the lock: all orders go
/// out together, so a slow drive delays no other. Waits at most [`STOP_WAIT`] in all; an order not taken by
/// then stays on its way. Returns the coils whose drive refused the stop or did not take it in time.
pub(super) async fn stop_drives(core: &Core) -> Vec<(String, DriveError)> {
    let orders: Vec<_> = core
        .coils
        .iter()
        .map(|coil| {
            let (drive, name) = (coil.drive.clone(), coil.name.clone());
            (name, tokio::spawn(async move { drive.stop().await }))
        })
        .collect();
    let deadline = tokio::time::Instant::now() + STOP_WAIT;
    let mut failures = Vec::new();
    for (name, order) in orders {
        let failure = match tokio::time::timeout_at(deadline, order).await {
            Ok(Ok(Ok(()))) => continue,
            Ok(Ok(Err(error))) => error,
            Ok(Err(join)) => DriveError::Communication(format!("the stop order failed: {join}")),
            Err(_) => DriveError::StopNotTaken {
                ms: STOP_WAIT.as_millis() as u64,
            },
        };
        tracing::warn!(coil = %name, "cannot stop: {failure}");
        failures.push((name, failure));
    }
    failures
}

pub(super) async fn wait_until_still(
    core: &Core,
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
        let statuses: Vec<_> = coils.iter().map(|&i| (i, core.coils[i].drive.status())).collect();
        if let Some((i, status)) = statuses
            .iter()
            .find(|(_, status)| !status.attached || status.error.is_some())
        {
            return Err(Halt::Fault(Said::CoilFault {
                coil: core.coils[*i].name.clone(),
                fault: crate::drive::status_fault(status.error.as_deref()),
            }));
        }
        if statuses.iter().all(|(_, status)| !status.moving) {
            return Ok(());
        }
    }
}

/// The end of every motion: lengths remembered, progress cleared, clients told, lock released (by drop).
pub(super) fn finish(core: &Core, guard: MotionGuard, what: String, outcome: Result<(), Halt>) {
    if let Err(error) = remember_lengths(core) {
        tracing::error!("cannot remember the cable lengths: {error}");
    }
    core.set_running(None);
    let event = match outcome {
        Ok(()) => MotionEvent::MotionFinished { motion: what },
        Err(halt) => {
            // Stopped: why the stop came (the STOP button, a bump…), not only that it came.
            let said = match halt {
                Halt::Emergency => core.stop_said(),
                halt => halt.said(),
            };
            let reason = said.to_string();
            tracing::warn!(motion = %what, %reason, "motion ended early");
            MotionEvent::MotionStopped {
                motion: Some(what),
                reason,
                said,
            }
        }
    };
    drop(guard);
    let _ = core.events.send(event);
}

/// Stores the current cable lengths, so a restart can offer to restore them.
pub(super) fn remember_lengths(core: &Core) -> Result<(), ConfigError> {
    let design = core.design();
    let lengths: Option<Vec<f64>> = core
        .coils
        .iter()
        .zip(design.winches())
        .map(|(coil, winch)| coil.length(winch))
        .collect();
    if let Some(lengths) = lengths {
        core.config
            .update(|config| config.last_lengths = Some(lengths.clone()))?;
        if let Ok(mut known) = core.last_lengths.lock() {
            *known = Some(lengths);
        }
    }
    Ok(())
}
