//! The Pythagoras challenge (server side): a target, a radius and a mode; a timer; the live distance in the
//! state; success detected — by a watcher of the published state, one per round — when the platform stands still within the radius with no motion
//! running, or pressed by the teacher who judged a real target by eye; back to the round's start for the next
//! student. Results are kept in memory for the server's session. Which commands a student may send during a
//! challenge is the access layer's business (`session::access`), which asks [`Challenge::mode`].

use super::error::{invalid, not_ready, MotionError};
use super::handle::MotionHandle;
use super::panel::{Panel, Shown};
use cablebot_app::wire::{
    ChallengeMode, ChallengeResult, ChallengeStartRequest, ChallengeState, ChallengeTarget, MotionEvent, MotionName,
    RobotState, Said, Started,
};
use cablebot_shared::{RobotDesign, Vec3};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Instant;
use tokio::sync::watch;

/// Radius bounds, metres.
const MIN_RADIUS_M: f64 = 0.001;
const MAX_RADIUS_M: f64 = 1.0;

/// The running challenge.
#[derive(Debug, Clone)]
struct Active {
    target: Vec3,
    target_name: Option<String>,
    radius_m: f64,
    mode: ChallengeMode,
    student: Option<String>,
    /// Where the platform was at the start.
    start: Vec3,
    started: Instant,
}

impl Active {
    fn state(&self, position: Option<[f64; 3]>) -> ChallengeState {
        ChallengeState {
            target: [self.target.x, self.target.y, self.target.z],
            target_name: self.target_name.clone(),
            radius_m: self.radius_m,
            mode: self.mode,
            student: self.student.clone(),
            elapsed_s: self.started.elapsed().as_secs_f64(),
            distance_m: position.map(|p| (Vec3::new(p[0], p[1], p[2]) - self.target).norm()),
        }
    }

    fn result(&self, state: &ChallengeState, success: bool, judged: bool) -> ChallengeResult {
        ChallengeResult {
            student: self.student.clone(),
            mode: self.mode,
            time_s: state.elapsed_s,
            success,
            target: state.target,
            radius_m: self.radius_m,
            distance_m: state.distance_m,
            judged,
            start: Some(self.start.into()),
        }
    }
}

/// The challenge: the running round, if one runs, and every round of this server session.
#[derive(Clone)]
pub struct Challenge {
    handle: MotionHandle,
    rounds: Arc<Rounds>,
}

#[derive(Default)]
struct Rounds {
    active: Mutex<Option<Active>>,
    results: Mutex<Vec<ChallengeResult>>,
}

impl Rounds {
    fn active(&self) -> MutexGuard<'_, Option<Active>> {
        self.active.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Keeps the result and tells every client.
    fn record(&self, handle: &MotionHandle, result: ChallengeResult) {
        tracing::info!(
            success = result.success,
            time_s = result.time_s,
            mode = result.mode.as_str(),
            "challenge ended"
        );
        self.results
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .push(result.clone());
        handle.publish(MotionEvent::ChallengeEnded { result });
    }
}

/// A running challenge's timer and distance change all the time: its clients get every state.
impl Panel for Rounds {
    fn show(&self, state: &mut RobotState) -> Shown {
        state.challenge = self.active().as_ref().map(|active| active.state(state.position));
        if state.challenge.is_some() {
            Shown::Ticking
        } else {
            Shown::Steady
        }
    }
}

impl Challenge {
    pub(super) fn new(handle: MotionHandle) -> Self {
        Self {
            handle,
            rounds: Arc::default(),
        }
    }

    /// What the published state shows of the running round.
    pub(super) fn panel(&self) -> Arc<dyn Panel> {
        self.rounds.clone()
    }

    /// Starts a challenge: refused when one runs, when the target is not reachable, or when the platform is
    /// already within the radius.
    pub fn start(&self, request: ChallengeStartRequest) -> Result<ChallengeState, MotionError> {
        if !request.radius_m.is_finite() || !(MIN_RADIUS_M..=MAX_RADIUS_M).contains(&request.radius_m) {
            return Err(invalid(
                "radius_m",
                Said::RadiusRange {
                    value: request.radius_m,
                    min: MIN_RADIUS_M,
                    max: MAX_RADIUS_M,
                },
            ));
        }
        let student = match request.student.as_deref().map(str::trim) {
            Some("") | None => None,
            Some(name) if name.chars().count() > 60 || name.chars().any(char::is_control) => {
                return Err(invalid("student", Said::StudentName));
            }
            Some(name) => Some(name.to_string()),
        };
        let (target, target_name) = match request.target {
            ChallengeTarget::Point(p) => {
                if let Some(i) = p.iter().position(|v| !v.is_finite()) {
                    return Err(invalid(&format!("target[{i}]"), Said::NotFiniteMetres));
                }
                (Vec3::new(p[0], p[1], p[2]), None)
            }
            ChallengeTarget::Saved(name) => {
                let saved = self
                    .handle
                    .positions()
                    .into_iter()
                    .find(|p| p.name == name)
                    .ok_or_else(|| MotionError::NotFound {
                        field: "target".into(),
                        said: Said::NoSavedPosition { name: name.clone() },
                    })?;
                (saved.point(), Some(saved.name))
            }
        };
        if let Err(refusal) = self.handle.design().check(&target) {
            return Err(MotionError::Unreachable {
                field: "target".into(),
                refusal,
            });
        }
        let here = self.handle.position()?;
        let distance = (here - target).norm();
        if distance <= request.radius_m {
            return Err(not_ready(
                "target",
                Said::TargetWithinRadius {
                    distance_m: distance,
                    radius_m: request.radius_m,
                },
            ));
        }
        let mut active = self.rounds.active();
        if active.is_some() {
            return Err(not_ready("challenge", Said::ChallengeRunning));
        }
        let challenge = Active {
            target,
            target_name,
            radius_m: request.radius_m,
            mode: request.mode,
            student,
            start: here,
            started: Instant::now(),
        };
        let state = challenge.state(Some([here.x, here.y, here.z]));
        let round = challenge.started;
        *active = Some(challenge);
        drop(active);
        tokio::spawn(watch_for_success(self.clone(), self.handle.watch_state(), round));
        tracing::info!(
            mode = request.mode.as_str(),
            ?target,
            radius = request.radius_m,
            "challenge started"
        );
        self.handle.publish_state();
        Ok(state)
    }

    /// Ends the running challenge as a failure (the teacher stopped it); returns its result.
    pub fn stop(&self) -> Result<ChallengeResult, MotionError> {
        self.end(false)
    }

    /// Ends the running challenge as a success the teacher judged by eye (a real target shown by hand, which
    /// the robot cannot see); the distance recorded is the one the cable lengths give at that moment.
    pub fn judge_success(&self) -> Result<ChallengeResult, MotionError> {
        self.end(true)
    }

    fn end(&self, judged_success: bool) -> Result<ChallengeResult, MotionError> {
        let position = self.handle.state().position;
        let Some(active) = self.rounds.active().take() else {
            return Err(not_ready("challenge", Said::ChallengeNotRunning));
        };
        let result = active.result(&active.state(position), judged_success, judged_success);
        self.rounds.record(&self.handle, result.clone());
        self.handle.publish_state();
        Ok(result)
    }

    /// Takes the platform back, along a straight line under the motion lock, to where the last round started,
    /// so the next student starts from the same place. Refused while a round runs (it would move the robot
    /// under the student's hands) and before any round was played.
    pub async fn back_to_start(&self) -> Result<Started, MotionError> {
        if self.rounds.active().is_some() {
            return Err(not_ready("challenge", Said::ChallengeRunning));
        }
        let start = self
            .results()
            .last()
            .and_then(|round| round.start)
            .ok_or_else(|| not_ready("challenge", Said::NoChallengeRound))?;
        let from = self.handle.position()?;
        self.handle
            .line(from, Vec3::new(start[0], start[1], start[2]), MotionName::BackToStart)
    }

    /// The mode of the running challenge, if one runs.
    pub fn mode(&self) -> Option<ChallengeMode> {
        self.rounds.active().as_ref().map(|active| active.mode)
    }

    /// Every round of this server session, oldest first.
    pub fn results(&self) -> Vec<ChallengeResult> {
        self.rounds
            .results
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clone()
    }
}

/// Watches every published state of the round that started at `round` until it ends: success when the
/// platform stands still within the radius and no motion runs.
async fn watch_for_success(challenge: Challenge, mut states: watch::Receiver<RobotState>, round: Instant) {
    while states.changed().await.is_ok() {
        let state = states.borrow_and_update().clone();
        match detect(&challenge, &state, round) {
            Some(true) => {
                challenge.handle.publish_state();
                return;
            }
            Some(false) => {}
            // Ended otherwise (stopped, judged): nothing more to watch.
            None => return,
        }
    }
}

/// Whether this state wins the round that started at `round`: `None` once that round is over.
fn detect(challenge: &Challenge, state: &RobotState, round: Instant) -> Option<bool> {
    let mut active = challenge.rounds.active();
    let this = active.as_ref().filter(|this| this.started == round)?;
    let now = this.state(state.position);
    let arrived = now.distance_m.is_some_and(|d| d <= this.radius_m);
    if !arrived || state.moving || state.motion.is_some() {
        return Some(false);
    }
    let result = this.result(&now, true, false);
    *active = None;
    drop(active);
    challenge.rounds.record(&challenge.handle, result);
    Some(true)
}

/// Results as CSV: a header, then one line per round. Text fields are quoted when needed, and a field a
/// spreadsheet would take for a formula is prefixed with `'`.
pub fn results_csv(results: &[ChallengeResult]) -> String {
    let mut csv =
        String::from("student,mode,time_s,success,judged_by_eye,distance_m,radius_m,target_x,target_y,target_z\n");
    for r in results {
        let distance = r.distance_m.map(|d| format!("{d:.4}")).unwrap_or_default();
        csv.push_str(&format!(
            "{},{},{:.2},{},{},{distance},{:.4},{:.4},{:.4},{:.4}\n",
            csv_text(r.student.as_deref().unwrap_or("")),
            r.mode.as_str(),
            r.time_s,
            r.success,
            r.judged,
            r.radius_m,
            r.target[0],
            r.target[1],
            r.target[2],
        ));
    }
    csv
}

fn csv_text(text: &str) -> String {
    let text = if text.starts_with(['=', '+', '-', '@']) {
        format!("'{text}")
    } else {
        text.to_string()
    };
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_what_needs_it_and_defuses_formulas() {
        let result = ChallengeResult {
            student: Some("Smith, \"Jo\"".into()),
            mode: ChallengeMode::Coils,
            time_s: 12.345,
            success: true,
            target: [1.0, 1.5, 0.8],
            radius_m: 0.05,
            distance_m: Some(0.0312),
            judged: false,
            start: None,
        };
        let formula = ChallengeResult {
            student: Some("=HYPERLINK(1)".into()),
            success: false,
            distance_m: None,
            ..result.clone()
        };
        let csv = results_csv(&[result, formula]);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "student,mode,time_s,success,judged_by_eye,distance_m,radius_m,target_x,target_y,target_z"
        );
        assert_eq!(
            lines[1],
            "\"Smith, \"\"Jo\"\"\",coils,12.35,true,false,0.0312,0.0500,1.0000,1.5000,0.8000"
        );
        assert_eq!(
            lines[2],
            "'=HYPERLINK(1),coils,12.35,false,false,,0.0500,1.0000,1.5000,0.8000"
        );
    }
}
