//! The guided align run, `POST /api/platform/align` (docs/PLATFORM_PHONE.md, "Frame alignment"): small checked
//! moves out and back along the robot's x, then along its y, from where the platform is; the phone's samples
//! during them paired with what the planner commanded at their instant; the rotation phone → robot found by
//! `align` with the detector's gravity at rest, and kept by the hub until the phone leaves.
//!
//! A motion like any other: it holds the one motion lock (a second motion is `busy`, and it is `busy` while
//! another runs), every move is checked against the workspace, and STOP or a bump ends it. It runs in its own
//! task, so a client that hangs up does not cut a move short; the request waits for its end and answers what
//! it found, or why not as a code with its numbers.

use super::hub::{Hub, RunSamples};
use crate::json::ApiError;
use crate::motion::MotionError;
use axum::extract::State;
use axum::http::StatusCode;
use axum::Json;
use cablebot_app::wire::{MotionEvent, MotionName, PlatformAlignment, Said};
use cablebot_shared::sensors::{align, align_moves, AlignmentPair, DEFAULT_ALIGN_DISTANCE_M};
use cablebot_shared::{GeometryError, Vec3};
use std::time::{Duration, Instant};

/// At rest before the first move: the detector learns the gravity at rest (0.5 s) if it did not yet.
const REST_BEFORE: Duration = Duration::from_millis(700);
/// At rest after each move: the platform settles, and the last samples reach the server.
const REST_AFTER: Duration = Duration::from_millis(300);
/// Both sides of every pair are averaged over this long around it (ms). The drives take a setpoint every 20 ms
/// and run a little ahead of it, so the platform moves in small jerks at 50 Hz, larger when a loaded server
/// sends a setpoint late: a phone feels them (the simulator's too, ±0.5 m/s² against steps of 0.2), and
/// sampling at 60 Hz folds them to 10 Hz. Averaged over 0.3 s (three of those periods) they shrink about
/// fourfold; the plan's steps (0.5 s at the default limits) stay, and both sides are averaged alike. Measured
/// with the simulator on a machine loaded six times over: a relative residual of 0.25–0.37 (0.54–0.61 over
/// 0.2 s), the heading within 0.5°.
const AVERAGE_MS: f64 = 300.0;

/// `POST /api/platform/align`: the run; its alignment, or why there is none.
pub async fn align_route(State(hub): State<Hub>) -> Result<Json<PlatformAlignment>, ApiError> {
    let run = tokio::spawn(run(hub.clone()));
    let outcome = match run.await {
        Ok(outcome) => outcome.map_err(|error| *error),
        Err(join) => Err(ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            "internal",
            None,
            Said::Detail {
                text: format!("the align run failed: {join}"),
            },
        )),
    };
    if let Err(error) = &outcome {
        // Refused before it moved (busy, no phone…) is said by the answer alone; after, every client hears it.
        if error.error == "align_refused" || error.error == "stopped" || error.error == "phone_changed" {
            hub.service().handle().publish(MotionEvent::PlatformAlignRefused {
                said: error.said.clone(),
            });
        }
    }
    outcome.map(Json)
}

/// The run; a refusal boxed (it is large, and rare).
async fn run(hub: Hub) -> Result<PlatformAlignment, Box<ApiError>> {
    let Some(connection) = hub.phone_connection() else {
        return Err(Box::new(ApiError::new(
            StatusCode::CONFLICT,
            "not_ready",
            Some("platform"),
            Said::NoPlatformPhone,
        )));
    };
    let service = hub.service().clone();
    // Planned before the lock is taken, so a refused run moves nothing and announces nothing; every line is
    // checked again as it starts.
    let moves = match service.handle().state().position {
        Some([x, y, z]) => Some(
            align_moves(
                &*service.handle().design(),
                &Vec3::new(x, y, z),
                DEFAULT_ALIGN_DISTANCE_M,
            )
            .map_err(|error| match error {
                GeometryError::Refused(refusal) => Box::new(ApiError::from(MotionError::Unreachable {
                    field: "position".into(),
                    refusal,
                })),
                other => Box::new(ApiError::from(other)),
            })?,
        ),
        None => None,
    };
    // Refused when anything moves, or when the position is unknown; STOP (or a bump) ends it from then on.
    let motion = service
        .handle()
        .position()
        .and_then(|_| service.handle().begin(MotionName::AlignPlatform))
        .map_err(|error| Box::new(ApiError::from(error)))?;
    motion.started_untimed();
    let Some(moves) = moves else {
        motion.end();
        return Err(Box::new(ApiError::new(
            StatusCode::CONFLICT,
            "not_ready",
            Some("position"),
            Said::PositionUnknown,
        )));
    };
    let started = Instant::now();
    let mut moved = motion.pause(REST_BEFORE).await;
    for step in &moves {
        if moved.is_err() {
            break;
        }
        moved = motion.line_to(step.target).await;
        if moved.is_ok() {
            moved = motion.pause(REST_AFTER).await;
        }
    }
    motion.end();
    if let Err(said) = moved {
        return Err(Box::new(ApiError::new(StatusCode::CONFLICT, "stopped", None, said)));
    }
    let phone_changed = || {
        Box::new(ApiError::new(
            StatusCode::CONFLICT,
            "phone_changed",
            Some("platform"),
            Said::AlignPhoneChanged,
        ))
    };
    let RunSamples { samples, gravity } = hub
        .samples_between(connection, hub.ms_of(started), hub.now_ms())
        .ok_or_else(phone_changed)?;
    let lines = service.handle().commanded_lines(started);
    let timed: Vec<(f64, AlignmentPair)> = samples
        .iter()
        .map(|&(at_ms, measured)| {
            let at = hub.instant_of(at_ms);
            let pair = AlignmentPair {
                commanded_robot_m_s2: lines.iter().map(|line| line.at(at)).sum(),
                measured_phone_m_s2: measured,
            };
            (at_ms, pair)
        })
        .collect();
    let pairs = averaged(&timed, AVERAGE_MS);
    let alignment = align(&pairs, gravity.as_ref(), &hub.config().align).map_err(|refusal| {
        Box::new(ApiError::new(
            StatusCode::UNPROCESSABLE_ENTITY,
            "align_refused",
            Some("samples"),
            Said::AlignRefused { refusal },
        ))
    })?;
    hub.set_alignment(connection, alignment).ok_or_else(phone_changed)
}

/// Each pair replaced by the mean of the pairs within `window_ms` centred on it (both sides alike); the pairs
/// are in time order.
fn averaged(timed: &[(f64, AlignmentPair)], window_ms: f64) -> Vec<AlignmentPair> {
    let half = window_ms / 2.0;
    let (mut first, mut last) = (0, 0);
    let mut sum = (Vec3::zeros(), Vec3::zeros());
    let mut out = Vec::with_capacity(timed.len());
    for &(t, _) in timed {
        while last < timed.len() && timed[last].0 <= t + half {
            sum.0 += timed[last].1.commanded_robot_m_s2;
            sum.1 += timed[last].1.measured_phone_m_s2;
            last += 1;
        }
        while timed[first].0 < t - half {
            sum.0 -= timed[first].1.commanded_robot_m_s2;
            sum.1 -= timed[first].1.measured_phone_m_s2;
            first += 1;
        }
        let n = (last - first) as f64;
        out.push(AlignmentPair {
            commanded_robot_m_s2: sum.0 / n,
            measured_phone_m_s2: sum.1 / n,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn averaging_keeps_a_step_and_shrinks_a_jerk_at_50_hz() {
        // 2 s at 60 Hz: a commanded step of 0.2 m/s² from 0.5 s to 1.5 s, measured with a ±0.5 m/s² square
        // wave at 50 Hz on top.
        let timed: Vec<(f64, AlignmentPair)> = (0..120)
            .map(|k| {
                let t = k as f64 * 1000.0 / 60.0;
                let c = if (500.0..1500.0).contains(&t) { 0.2 } else { 0.0 };
                let jerk = if (t / 10.0).floor() as i64 % 2 == 0 { 0.5 } else { -0.5 };
                let pair = AlignmentPair {
                    commanded_robot_m_s2: Vec3::new(c, 0.0, 0.0),
                    measured_phone_m_s2: Vec3::new(c + jerk, 0.0, 0.0),
                };
                (t, pair)
            })
            .collect();
        let out = averaged(&timed, AVERAGE_MS);
        assert_eq!(out.len(), timed.len());
        let worst = out
            .iter()
            .map(|p| (p.measured_phone_m_s2 - p.commanded_robot_m_s2).norm())
            .fold(0.0, f64::max);
        // Sampled at 60 Hz the 50 Hz jerk folds to 10 Hz: 0.3 s holds three of its periods in 18 or 19 samples,
        // and one sample too many leaves a little of it.
        assert!(worst < 0.11, "{worst}");
        let before = (timed
            .iter()
            .map(|(_, p)| (p.measured_phone_m_s2 - p.commanded_robot_m_s2).norm_squared())
            .sum::<f64>()
            / timed.len() as f64)
            .sqrt();
        let after = (out
            .iter()
            .map(|p| (p.measured_phone_m_s2 - p.commanded_robot_m_s2).norm_squared())
            .sum::<f64>()
            / out.len() as f64)
            .sqrt();
        assert!(after < before / 5.0, "{before} → {after}");
        // Mid-step the average is the step; far from it, zero.
        assert!((out[60].commanded_robot_m_s2.x - 0.2).abs() < 1e-12);
        assert_eq!(out[5].commanded_robot_m_s2.x, 0.0);
        assert!(averaged(&[], AVERAGE_MS).is_empty());
    }
}
