//! What the four self-calibration blocks share on this page: the server's session, the proposed poses, the
//! last fit (kept after it is applied, for the picture's ellipses), the fit's refusal and the running "go and
//! record".

use crate::client::{self, Failure};
use crate::live::Live;
use crate::wire::{Applied, CalibrationSession, ErrorBody, RecordedPose};
use cablebot_shared::{CalibrationReport, ProposedPose, Vec3};
use leptos::prelude::*;

/// How far (m) a recorded pose may lie from a proposed one and still count as it, when this page did not
/// record it itself (after a reload): a miscalibrated robot's computed position ends centimetres from the
/// target, the proposed poses lie tens of centimetres apart.
const SAME_POSE_M: f64 = 0.1;

/// What "go and record" is doing.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Run {
    #[default]
    Idle,
    /// Moving to proposed pose `pose` (index in the proposal); `done` of `total` in a "run all".
    Moving { pose: usize, done: usize, total: usize },
    /// Waiting for the platform to settle, then recording.
    Recording { pose: usize, done: usize, total: usize },
}

impl Run {
    pub fn busy(&self) -> bool {
        *self != Run::Idle
    }

    /// The proposed pose being visited, if any.
    pub fn pose(&self) -> Option<usize> {
        match self {
            Run::Idle => None,
            Run::Moving { pose, .. } | Run::Recording { pose, .. } => Some(*pose),
        }
    }
}

/// The typed priors (step 2), shared with the fit (step 3), which sends them before fitting.
#[derive(Clone, Copy)]
pub struct PriorsForm {
    /// One text per pair AB, AC, AD, BC, BD, CD (m).
    pub distances: [RwSignal<String>; 6],
    /// One text per coil, A first (m above the floor).
    pub heights: [RwSignal<String>; 4],
    /// σ of a tape distance and of a height (mm).
    pub tape_sigma_mm: RwSignal<String>,
    pub height_sigma_mm: RwSignal<String>,
}

#[derive(Clone, Copy)]
pub struct SelfCal {
    /// The server's session as last read or changed from here.
    pub session: RwSignal<CalibrationSession>,
    /// The session has been read from the server.
    pub loaded: RwSignal<bool>,
    pub proposed: RwSignal<Vec<ProposedPose>>,
    /// Proposed poses recorded from this page: (index in the proposal, recorded pose number).
    pub visited: RwSignal<Vec<(usize, usize)>>,
    /// The last fit: the server's until the data change, and still shown after it is applied.
    pub report: RwSignal<Option<CalibrationReport>>,
    /// The coils in use when that fit was made: what its "change" is measured from, also after apply.
    pub fitted_from: RwSignal<Vec<Vec3>>,
    /// Why the last fit was refused (what to add).
    pub refusal: RwSignal<Option<ErrorBody>>,
    /// The last apply or undo: the saved positions it left unreachable.
    pub applied: RwSignal<Option<Applied>>,
    pub run: RwSignal<Run>,
    /// Set by "Stop the run": the run ends after the current pose.
    pub cancel: RwSignal<bool>,
    pub priors: PriorsForm,
}

impl SelfCal {
    /// Makes the context for this page and, in the browser, reads the server's session.
    pub fn provide(live: Live) -> Self {
        let text = || RwSignal::new(String::new());
        let selfcal = Self {
            session: RwSignal::new(CalibrationSession::default()),
            loaded: RwSignal::new(false),
            proposed: RwSignal::new(Vec::new()),
            visited: RwSignal::new(Vec::new()),
            report: RwSignal::new(None),
            fitted_from: RwSignal::new(Vec::new()),
            refusal: RwSignal::new(None),
            applied: RwSignal::new(None),
            run: RwSignal::new(Run::Idle),
            cancel: RwSignal::new(false),
            priors: PriorsForm {
                distances: [0; 6].map(|_| text()),
                heights: [0; 4].map(|_| text()),
                tape_sigma_mm: RwSignal::new("1".into()),
                height_sigma_mm: RwSignal::new("1".into()),
            },
        };
        provide_context(selfcal);
        Effect::new(move |_| selfcal.reload(live));
        selfcal
    }

    /// Reads the session again from the server.
    pub fn reload(self, live: Live) {
        leptos::task::spawn_local(async move {
            if let Ok(session) = client::get::<CalibrationSession>("/api/calibration").await {
                if session.report.is_some() {
                    // The server keeps a fit only until the calibration it was made for changes.
                    self.fitted_from
                        .set(live.robot.with_untracked(|info| info.robot.coils.clone()));
                    self.report.set(session.report.clone());
                }
                self.session.set(session);
                self.loaded.set(true);
            }
        });
    }

    /// A pose was recorded: the server dropped its fit (the data changed).
    pub fn add_pose(self, pose: RecordedPose) {
        self.session.update(|s| {
            s.poses.push(pose);
            s.report = None;
        });
        self.refusal.set(None);
        self.applied.set(None);
    }

    /// The recorded pose that stands for proposed pose `k`, if one does.
    pub fn recorded_for(self, k: usize) -> Option<usize> {
        let proposed = self.proposed.with(|p| p.get(k).copied())?;
        let visited = self
            .visited
            .with(|v| v.iter().find(|(pose, _)| *pose == k).map(|(_, number)| *number));
        self.session.with(|s| {
            s.poses
                .iter()
                .find(|pose| Some(pose.number) == visited || matches_proposed(pose, &proposed))
                .map(|pose| pose.number)
        })
    }
}

/// Whether a recorded pose is the proposed one: the home by its known position, the others by where the
/// platform was recorded.
fn matches_proposed(pose: &RecordedPose, proposed: &ProposedPose) -> bool {
    let near = |p: [f64; 3], tolerance: f64| (Vec3::new(p[0], p[1], p[2]) - proposed.position).norm() <= tolerance;
    if proposed.is_home {
        pose.known_position.is_some_and(|k| near(k, 0.001))
    } else {
        pose.known_position.is_none() && pose.position.is_some_and(|p| near(p, SAME_POSE_M))
    }
}

pub fn use_selfcal() -> SelfCal {
    expect_context::<SelfCal>()
}

/// A refusal worth showing inside a block rather than as the page's notice: the fit's "what to add".
pub fn refusal_body(failure: &Failure) -> Option<ErrorBody> {
    match failure {
        Failure::Refused(body)
            if body.error == "invalid" && matches!(body.field.as_deref(), Some("poses" | "priors")) =>
        {
            Some(ErrorBody::clone(body))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recorded(position: Option<[f64; 3]>, known: Option<[f64; 3]>) -> RecordedPose {
        RecordedPose {
            number: 1,
            counts: vec![0.0; 4],
            position,
            known_position: known,
            sigma_m: known.map(|_| 0.001),
        }
    }

    fn proposed(x: f64, y: f64, z: f64, is_home: bool) -> ProposedPose {
        ProposedPose {
            position: Vec3::new(x, y, z),
            sigma_min: 0.5,
            is_home,
        }
    }

    #[test]
    fn the_home_pose_is_the_one_recorded_with_its_known_position() {
        let home = proposed(1.5, 1.5, 1.0, true);
        assert!(matches_proposed(
            &recorded(Some([1.52, 1.49, 1.01]), Some([1.5, 1.5, 1.0])),
            &home
        ));
        // Recorded there without saying it was home: not the home pose.
        assert!(!matches_proposed(&recorded(Some([1.5, 1.5, 1.0]), None), &home));
        assert!(!matches_proposed(&recorded(None, Some([1.0, 1.5, 1.0])), &home));
    }

    #[test]
    fn another_pose_is_matched_by_where_the_platform_was_recorded() {
        let pose = proposed(2.7, 0.9, 1.625, false);
        // A miscalibrated robot's computed position ends centimetres from the target.
        assert!(matches_proposed(&recorded(Some([2.68, 0.91, 1.653]), None), &pose));
        assert!(!matches_proposed(&recorded(Some([2.5, 0.9, 1.625]), None), &pose));
        assert!(!matches_proposed(&recorded(None, None), &pose));
        // A known position belongs to the teacher's own pose.
        assert!(!matches_proposed(
            &recorded(Some([2.7, 0.9, 1.625]), Some([2.7, 0.9, 1.625])),
            &pose
        ));
    }
}
