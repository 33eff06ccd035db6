//! "Go and record": move to a proposed pose, wait until the platform stands still, record every coil's motor
//! count. "Run all" does it for every proposed pose not yet recorded, one after the other.

use super::state::{Run, SelfCal};
use crate::client::{self, Failure};
use crate::i18n::*;
use crate::live::{Live, Notice};
use crate::wire::{MoveRequest, RecordRequest, RecordedPose, RobotState, Said, Started};
use leptos::prelude::*;

/// How long the platform is left to settle after the motors stop (a real one swings a little; the simulated
/// winches take up a slack cable within 20 ms).
const SETTLE_MS: u64 = 500;
/// How often the state is read while waiting for a move to end.
const POLL_MS: u64 = 150;
/// How far (m) the computed position may end from the pose and still be recorded. Not tight: with wrong
/// coil coordinates (the reason to calibrate) the winches take up a slack cable at rest, and near the coils
/// that moves the computed position by centimetres. A stopped motion is told by the stream's notice.
const ARRIVED_M: f64 = 0.25;

type I18n = leptos_i18n::I18nContext<Locale>;

/// Why a visit ended early. The page's notice already says what the server said.
#[derive(Debug, Clone, PartialEq)]
enum Interrupted {
    /// The server refused or failed; the notice says why.
    Refused,
    /// The motion ended away from the pose (the stop, a fault).
    Stopped,
}

/// Visits proposed pose `pose` (index in the proposal) and records it.
pub fn go_and_record(i18n: I18n, live: Live, selfcal: SelfCal, pose: usize) {
    let Some(target) = selfcal.proposed.with_untracked(|p| p.get(pose).map(|p| p.position)) else {
        return;
    };
    if selfcal.run.get_untracked().busy() {
        return;
    }
    selfcal.cancel.set(false);
    leptos::task::spawn_local(async move {
        let _ = visit(i18n, live, selfcal, pose, [target.x, target.y, target.z], 0, 1).await;
        selfcal.run.set(Run::Idle);
    });
}

/// Visits every proposed pose not yet recorded (but the home, which is recorded where it stands), in order.
pub fn run_all(i18n: I18n, live: Live, selfcal: SelfCal) {
    if selfcal.run.get_untracked().busy() {
        return;
    }
    let todo: Vec<(usize, [f64; 3])> = selfcal.proposed.with_untracked(|poses| {
        poses
            .iter()
            .enumerate()
            .filter(|(k, p)| !p.is_home && selfcal.recorded_for(*k).is_none())
            .map(|(k, p)| (k, [p.position.x, p.position.y, p.position.z]))
            .collect()
    });
    selfcal.cancel.set(false);
    leptos::task::spawn_local(async move {
        let total = todo.len();
        for (done, (pose, target)) in todo.into_iter().enumerate() {
            if selfcal.cancel.get_untracked() || visit(i18n, live, selfcal, pose, target, done, total).await.is_err() {
                break;
            }
        }
        selfcal.run.set(Run::Idle);
    });
}

/// Records the pose where the platform stands, with its known position if given.
pub fn record_here(live: Live, selfcal: SelfCal, known: Option<([f64; 3], Option<f64>)>) {
    if selfcal.run.get_untracked().busy() {
        return;
    }
    live.notice.set(None);
    leptos::task::spawn_local(async move {
        let request = RecordRequest {
            known_position: known.map(|(p, _)| p),
            sigma_m: known.and_then(|(_, sigma)| sigma),
        };
        if let Ok(pose) = record(live, &request).await {
            selfcal.add_pose(pose);
        }
    });
}

async fn visit(
    i18n: I18n,
    live: Live,
    selfcal: SelfCal,
    pose: usize,
    target: [f64; 3],
    done: usize,
    total: usize,
) -> Result<(), Interrupted> {
    live.notice.set(None);
    selfcal.run.set(Run::Moving { pose, done, total });
    let request = MoveRequest {
        target,
        relative: false,
    };
    if let Err(failure) = client::post::<_, Started>("/api/move", &request).await {
        live.notice.set(Some(Notice::from(failure)));
        return Err(Interrupted::Refused);
    }
    let state = wait_until_still().await.ok_or(Interrupted::Refused)?;
    // The stream's "stopped" event may come just after the state: let the platform settle first.
    pause(SETTLE_MS).await;
    if matches!(live.notice.get_untracked(), Some(Notice::Stopped { .. })) {
        return Err(Interrupted::Stopped);
    }
    let arrived = state.position.is_some_and(|p| {
        let d: f64 = p.iter().zip(target).map(|(a, b)| (a - b).powi(2)).sum();
        d.sqrt() <= ARRIVED_M
    });
    if !arrived {
        live.notice.set(Some(Notice::Stopped {
            said: t_string!(i18n, selfcal.not_arrived, target = crate::format::point(target))
                .to_string()
                .into(),
        }));
        return Err(Interrupted::Stopped);
    }
    selfcal.run.set(Run::Recording { pose, done, total });
    let recorded = record(live, &RecordRequest::default()).await?;
    selfcal.visited.update(|v| v.push((pose, recorded.number)));
    selfcal.add_pose(recorded);
    Ok(())
}

/// Records, trying again for a moment while a coil is still turning (the platform settling) or something holds
/// the motion lock for an instant (the simulator taking up slack after the move).
async fn record(live: Live, request: &RecordRequest) -> Result<RecordedPose, Interrupted> {
    let mut tries = 0;
    loop {
        match client::post::<_, RecordedPose>("/api/calibration/record", request).await {
            Ok(pose) => return Ok(pose),
            Err(Failure::Refused(body))
                if tries < 10 && (matches!(body.said, Said::RecordTurning { .. }) || body.error == "busy") =>
            {
                tries += 1;
                pause(SETTLE_MS).await;
            }
            Err(failure) => {
                live.notice.set(Some(Notice::from(failure)));
                return Err(Interrupted::Refused);
            }
        }
    }
}

/// Reads the state until no motion holds the lock and no coil turns; `None` if the server cannot be read.
async fn wait_until_still() -> Option<RobotState> {
    let mut seen_motion = false;
    let mut polls = 0u32;
    loop {
        pause(POLL_MS).await;
        polls += 1;
        let state = client::get::<RobotState>("/api/state").await.ok()?;
        if state.motion.is_some() || state.moving {
            seen_motion = true;
            continue;
        }
        // A move too short to be seen running has ended within the first second.
        if seen_motion || polls * POLL_MS as u32 >= 1000 {
            return Some(state);
        }
    }
}

/// Waits `ms` milliseconds without blocking the page.
async fn pause(ms: u64) {
    #[cfg(feature = "hydrate")]
    {
        let (done, wait) = futures::channel::oneshot::channel::<()>();
        set_timeout(
            move || {
                let _ = done.send(());
            },
            std::time::Duration::from_millis(ms),
        );
        let _ = wait.await;
    }
    #[cfg(not(feature = "hydrate"))]
    let _ = ms;
}
