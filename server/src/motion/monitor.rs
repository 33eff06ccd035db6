//! The state monitor: every tick, reads the drives (cached, never waiting), computes the position from
//! the cable lengths, lets every kind's panel add its part, and publishes it. It knows no kind of motion.

use super::core::Core;
use super::panel::Shown;
use cablebot_app::wire::{CoilState, CoilStatus, MotionEvent, MotionName, Progress, RobotState, Said};
use cablebot_shared::RobotDesign;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// 50 Hz: the planner's rate, and more than the 20 state updates per second promised during motion.
const TICK: Duration = Duration::from_millis(20);
/// When nothing changes, clients still get the state this often.
const IDLE_REFRESH: Duration = Duration::from_millis(500);

pub(super) fn spawn(core: Arc<Core>) {
    tokio::spawn(async move {
        let mut ticks = tokio::time::interval(TICK);
        let mut last_sent = Instant::now();
        loop {
            ticks.tick().await;
            if publish(&core, last_sent.elapsed() >= IDLE_REFRESH) {
                last_sent = Instant::now();
            }
        }
    });
}

/// Reads and publishes the state at once (after a command that changes it), so that the next request
/// already sees the change.
pub(super) fn publish_now(core: &Core) {
    publish(core, true);
}

/// Reads the state and publishes it if it changed, if a coil moves, or if `force`; tells clients of every
/// coil whose status changed. Reading and publishing happen under the state's lock, so a state read before
/// a change (the monitor's) can never replace one read after it (a command's). Returns whether it published.
fn publish(core: &Core, force: bool) -> bool {
    let mut changes = Vec::new();
    let sent = core.state.send_if_modified(|state| {
        let mut next = read(core);
        for (before, after) in state.coils.iter().zip(&next.coils) {
            if before.status != after.status || before.message != after.message {
                changes.push(MotionEvent::CoilStatusChanged {
                    coil: after.name.clone(),
                    status: after.status,
                    message: after.message.clone(),
                });
            }
        }
        next.sequence = state.sequence;
        // A panel that ticks (a running challenge's timer and distance) changes all the time: its clients get
        // every state.
        let mut ticking = false;
        for panel in core.panels() {
            ticking |= panel.show(&mut next) == Shown::Ticking;
        }
        if force || next.moving || ticking || next != *state {
            next.sequence = state.sequence + 1;
            *state = next;
            true
        } else {
            false
        }
    });
    for change in changes {
        let _ = core.events.send(change);
    }
    sent
}

pub(super) fn read(core: &Core) -> RobotState {
    let design = core.design();
    let coils: Vec<CoilState> = core
        .coils
        .iter()
        .zip(design.coils())
        .zip(design.winches())
        .map(|((coil, anchor), winch)| {
            let status = coil.drive.status();
            let (state, said) = if !status.attached || status.error.is_some() {
                (
                    CoilStatus::Error,
                    Some(Said::Fault {
                        fault: crate::drive::status_fault(status.error.as_deref()),
                    }),
                )
            } else if !status.zeroed {
                (CoilStatus::NotZeroed, Some(Said::ZeroLost))
            } else {
                (CoilStatus::Zeroed, None)
            };
            CoilState {
                name: coil.name.clone(),
                anchor: [anchor.x, anchor.y, anchor.z],
                length: coil.length(winch),
                steps: status.position,
                status: state,
                message: said.as_ref().map(Said::to_string),
                said,
                moving: status.moving,
            }
        })
        .collect();
    let lengths: Vec<Option<f64>> = coils.iter().map(|coil| coil.length).collect();
    let solution = lengths
        .iter()
        .copied()
        .collect::<Option<Vec<f64>>>()
        .and_then(|l| design.forward(&l).ok());
    let running = core.running.lock().ok().and_then(|running| *running);
    let progress = running.map(|running| {
        let elapsed = running.started.elapsed().as_secs_f64();
        let duration = running.duration_s;
        // The line's own time: 0 until its first setpoint goes out (the drives are engaged first).
        let plan_s = running.line.map(|_| {
            core.commanded().plan_time_since(running.started).map_or(0.0, |t| {
                if duration > 0.0 {
                    t.clamp(0.0, duration)
                } else {
                    t.max(0.0)
                }
            })
        });
        if duration > 0.0 {
            Progress {
                fraction: (elapsed / duration).min(1.0),
                remaining_s: (duration - elapsed).max(0.0),
                plan_s,
            }
        } else {
            Progress {
                fraction: 0.0,
                remaining_s: 0.0,
                plan_s,
            }
        }
    });
    let line = running.and_then(|running| running.line);
    let restorable = if coils.iter().any(|coil| coil.status == CoilStatus::NotZeroed) {
        core.last_lengths.lock().ok().and_then(|lengths| lengths.clone())
    } else {
        None
    };
    let position = solution.as_ref().map(|s| [s.position.x, s.position.y, s.position.z]);
    let motion_name = core.lock.current();
    RobotState {
        position,
        residual_mm: solution.as_ref().map(|s| s.residual_mm),
        // While a line streams the platform is moving, even in the instant a drive has reached one setpoint
        // before the next arrives (clients would see it flicker to false otherwise).
        moving: line.is_some() || coils.iter().any(|coil| coil.moving),
        motion: motion_name.as_ref().map(MotionName::to_string),
        motion_name,
        progress,
        start: line.map(|(from, _)| [from.x, from.y, from.z]),
        target: line.map(|(_, to)| [to.x, to.y, to.z]),
        lengths,
        coils,
        restorable,
        sequence: 0,
        // The kinds' parts: their panels fill them in.
        ..RobotState::default()
    }
}
