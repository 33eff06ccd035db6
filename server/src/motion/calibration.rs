//! The self-calibration session (issue 7): record poses (the motor counts of every coil), set the measured
//! priors, fit with the geometry layer's `calibrate`, apply the result atomically (keeping the previous
//! calibration in the configuration's history) and undo it.
//!
//! The session lives in memory. The fit works in the calibration frame (A at the origin horizontally, B on
//! +x); the configured coils may sit elsewhere, so inputs are moved into that frame and results back into
//! the configuration's (a turn about the vertical and a horizontal shift: A's x, y and B's direction are
//! what the configuration says, the fit cannot see them).

use super::error::{invalid, not_ready, ready_status, turning, MotionError};
use super::handle::MotionHandle;
use super::lock::MotionGuard;
use crate::config::{CalibrationHistoryEntry, MAX_CALIBRATION_HISTORY};
use cablebot_app::wire::{
    FitRequest, HeightPriorEntry, MotionName, Priors, PriorsRequest, RecordRequest, RecordedPose, Said, TapePrior,
    UnreachablePosition,
};
use cablebot_shared::calibration::{DEFAULT_MIN_SIGMA, MIN_POSES};
use cablebot_shared::point::COORD_LIMIT_M;
use cablebot_shared::{
    calibrate, coil_name, propose_poses, CalibrationData, CalibrationOptions, CalibrationPose, CalibrationReport,
    GeometryError, HeightPrior, KnownPosition, ProposedPose, RobotDesign, SuspendedDesign, TapeDistance, Vec3,
    WinchModel,
};
use nalgebra::Matrix3;
use std::sync::{Arc, Mutex, MutexGuard};

/// Default σ of a tape distance and of a coil height (m).
pub const DEFAULT_PRIOR_SIGMA_M: f64 = 0.001;
/// Default σ of each coordinate of a known position (m). At 2 mm the cable zeros' 95 % bound came to ±3.2 mm,
/// over the verdict's 3 mm, so a session with the default could never pass; 1 mm is what a tape gives.
pub const DEFAULT_KNOWN_SIGMA_M: f64 = 0.001;
/// Most poses a session records, and most a proposal returns.
pub const MAX_POSES: usize = 60;

/// What the session holds.
#[derive(Debug, Default)]
struct Session {
    pub poses: Vec<RecordedPose>,
    pub priors: Priors,
    /// The last fit and the coils and winches it started from (apply refuses a fit of another robot).
    pub fit: Option<(CalibrationReport, Vec<Vec3>, Vec<WinchModel>)>,
}

/// The self-calibration session of this server run.
#[derive(Clone)]
pub struct Calibration {
    handle: MotionHandle,
    session: Arc<Mutex<Session>>,
}

impl Calibration {
    pub(super) fn new(handle: MotionHandle) -> Self {
        Self {
            handle,
            session: Arc::default(),
        }
    }

    fn session(&self) -> MutexGuard<'_, Session> {
        self.session.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// The recorded poses, the priors, the last fit and how many calibrations the history keeps.
    pub fn summary(&self) -> cablebot_app::wire::CalibrationSession {
        let session = self.session();
        cablebot_app::wire::CalibrationSession {
            poses: session.poses.clone(),
            priors: session.priors.clone(),
            report: session.fit.as_ref().map(|(report, _, _)| report.clone()),
            history: self.handle.config().get().calibration_history.len(),
        }
    }

    /// `count` poses over the reachable workspace, well conditioned, home first.
    pub fn propose_poses(&self, count: usize, min_sigma: Option<f64>) -> Result<Vec<ProposedPose>, MotionError> {
        if count == 0 || count > MAX_POSES {
            return Err(invalid("count", format!("{count} is not between 1 and {MAX_POSES}")));
        }
        let min_sigma = min_sigma.unwrap_or(DEFAULT_MIN_SIGMA);
        if !min_sigma.is_finite() || min_sigma <= 0.0 || min_sigma > 1.0 {
            return Err(invalid("min_sigma", format!("{min_sigma} is not between 0 and 1")));
        }
        propose_poses(&*self.handle.design(), count, min_sigma).map_err(|error| match error {
            GeometryError::WrongCount { got, .. } => MotionError::Invalid {
                field: "count".into(),
                said: Said::FewGoodPoses {
                    available: got,
                    min_sigma,
                },
            },
            other => invalid("body", other.to_string()),
        })
    }

    /// Records the motor counts of every coil as one pose. Refused while a motion runs, or naming the coil
    /// that is turning, not detected or not zeroed.
    pub fn record_pose(&self, request: &RecordRequest) -> Result<RecordedPose, MotionError> {
        let known = match request.known_position {
            Some(p) => {
                for (i, v) in p.iter().enumerate() {
                    if !v.is_finite() || v.abs() > COORD_LIMIT_M {
                        return Err(invalid(
                            &format!("known_position[{i}]"),
                            format!("{v} is not a number of metres within ±{COORD_LIMIT_M}"),
                        ));
                    }
                }
                Some(p)
            }
            None => None,
        };
        let sigma = match (known, request.sigma_m) {
            (None, Some(_)) => {
                return Err(invalid(
                    "sigma_m",
                    "belongs to a known_position; give one or leave it out",
                ))
            }
            (Some(_), sigma) => Some(check_sigma("sigma_m", sigma.unwrap_or(DEFAULT_KNOWN_SIGMA_M))?),
            (None, None) => None,
        };
        let _held = self.handle.exclusive(MotionName::RecordPose)?;
        let mut counts = Vec::with_capacity(self.handle.coil_count());
        for coil in self.handle.coils() {
            let status = ready_status(coil)?;
            if status.moving {
                return Err(not_ready(
                    &coil.name,
                    Said::RecordTurning {
                        coil: coil.name.clone(),
                    },
                ));
            }
            counts.push(status.position);
        }
        let mut session = self.session();
        if session.poses.len() >= MAX_POSES {
            return Err(invalid(
                "poses",
                format!("at most {MAX_POSES} poses: clear the session first"),
            ));
        }
        let pose = RecordedPose {
            number: session.poses.len() + 1,
            counts,
            position: self.handle.state().position,
            known_position: known,
            sigma_m: sigma,
        };
        session.poses.push(pose.clone());
        session.fit = None;
        Ok(pose)
    }

    /// Replaces the measured priors (tape distances between coils, coil heights).
    pub fn set_priors(&self, request: &PriorsRequest) -> Result<Priors, MotionError> {
        let n = self.handle.coil_count();
        let mut priors = Priors::default();
        let mut seen = Vec::new();
        for (k, tape) in request.tape.iter().enumerate() {
            let field = format!("tape[{k}]");
            let (from, to) = pair_indices(&tape.pair, n).ok_or_else(|| {
                invalid(
                    &format!("{field}.pair"),
                    format!("{:?} is not two different coils of this robot, e.g. \"AC\"", tape.pair),
                )
            })?;
            if seen.contains(&(from, to)) {
                return Err(invalid(
                    &format!("{field}.pair"),
                    format!("{} is given twice", tape.pair),
                ));
            }
            seen.push((from, to));
            check_distance(&format!("{field}.distance_m"), tape.distance_m)?;
            let sigma = check_sigma(
                &format!("{field}.sigma_m"),
                tape.sigma_m.unwrap_or(DEFAULT_PRIOR_SIGMA_M),
            )?;
            priors.tape.push(TapePrior {
                pair: [coil_name(from), coil_name(to)].iter().collect(),
                distance_m: tape.distance_m,
                sigma_m: Some(sigma),
            });
        }
        for (k, height) in request.heights.iter().enumerate() {
            let field = format!("heights[{k}]");
            let coil = coil_index(&height.coil, n).ok_or_else(|| {
                invalid(
                    &format!("{field}.coil"),
                    format!("{:?} is not a coil of this robot", height.coil),
                )
            })?;
            if priors.heights.iter().any(|h| h.coil == coil_name(coil).to_string()) {
                return Err(invalid(
                    &format!("{field}.coil"),
                    format!("coil {} is given twice", coil_name(coil)),
                ));
            }
            if !height.height_m.is_finite() || height.height_m.abs() > COORD_LIMIT_M {
                return Err(invalid(
                    &format!("{field}.height_m"),
                    format!("{} is not a number of metres within ±{COORD_LIMIT_M}", height.height_m),
                ));
            }
            let sigma = check_sigma(
                &format!("{field}.sigma_m"),
                height.sigma_m.unwrap_or(DEFAULT_PRIOR_SIGMA_M),
            )?;
            priors.heights.push(HeightPriorEntry {
                coil: coil_name(coil).to_string(),
                height_m: height.height_m,
                sigma_m: Some(sigma),
            });
        }
        let mut session = self.session();
        session.priors = priors.clone();
        session.fit = None;
        Ok(priors)
    }

    /// Forgets the recorded poses, the priors and the fit.
    pub fn clear(&self) {
        *self.session() = Session::default();
    }

    /// Fits the coils and cable zero offsets (optionally drum radii) to the session; the report is kept for
    /// apply. Data that cannot determine the robot are refused with what to add.
    pub fn fit(&self, request: &FitRequest) -> Result<CalibrationReport, MotionError> {
        let design = self.handle.design();
        let mut options = CalibrationOptions::default();
        if let Some(fit) = request.drum_radius {
            options.drum_radius = fit;
        }
        if let Some(sigma) = request.length_sigma_m {
            options.length_sigma_m = check_sigma("length_sigma_m", sigma)?;
        }
        let frame = Frame::of(design.coils());
        let data = to_data(&self.session(), &frame)?;
        if data.poses.is_empty() {
            return Err(MotionError::Unfit {
                field: "poses".into(),
                said: Said::NoPoses { min: MIN_POSES },
            });
        }
        let start: Vec<Vec3> = design.coils().iter().map(|c| frame.calibration_point(c)).collect();
        let mut report = calibrate(&start, design.winches(), &data, &options).map_err(|error| {
            let field = match error {
                GeometryError::TooFewPoses { .. } | GeometryError::PosesBunched { .. } => "poses",
                GeometryError::PoorlyDetermined { .. } => "priors",
                _ => "body",
            };
            MotionError::Unfit {
                field: field.into(),
                said: Said::Geometry { error },
            }
        })?;
        frame.report_to_world(&mut report);
        self.session().fit = Some((report.clone(), design.coils().to_vec(), design.winches().to_vec()));
        Ok(report)
    }

    /// Writes the last fit's coils and winches to the configuration (the previous ones go to the history),
    /// swaps the geometry, and returns the saved positions the new geometry no longer reaches.
    pub fn apply(&self) -> Result<Vec<UnreachablePosition>, MotionError> {
        let held = self.handle.exclusive(MotionName::ApplyCalibration)?;
        self.refuse_turning()?;
        let design = self.handle.design();
        let (report, coils, winches) = self
            .session()
            .fit
            .clone()
            .ok_or_else(|| not_ready("report", Said::NoFit))?;
        if coils != design.coils() || winches != design.winches() {
            return Err(not_ready("report", Said::FitOutdated));
        }
        let new = self.replace_calibration(&held, report.coils.clone(), report.winches.clone(), true)?;
        self.session().fit = None;
        tracing::info!(coils = ?report.coils, "calibration applied");
        Ok(unreachable_positions(&new, &self.handle.positions()))
    }

    /// Restores the calibration the last apply replaced (and drops it from the history).
    pub fn undo(&self) -> Result<Vec<UnreachablePosition>, MotionError> {
        let held = self.handle.exclusive(MotionName::UndoCalibration)?;
        self.refuse_turning()?;
        let Some(previous) = self.handle.config().get().calibration_history.last().cloned() else {
            return Err(not_ready("calibration_history", Said::NoCalibrationHistory));
        };
        let new = self.replace_calibration(&held, previous.coils, previous.winches, false)?;
        self.session().fit = None;
        tracing::info!(sequence = previous.sequence, "calibration undone");
        Ok(unreachable_positions(&new, &self.handle.positions()))
    }

    fn refuse_turning(&self) -> Result<(), MotionError> {
        match self.handle.coils().iter().find(|coil| coil.drive.status().moving) {
            Some(coil) => Err(turning(coil)),
            None => Ok(()),
        }
    }

    /// One atomic configuration write: new coils and winches, and the history pushed (apply) or popped
    /// (undo). Then the geometry is swapped and the state published, under the motion lock.
    fn replace_calibration(
        &self,
        held: &MotionGuard,
        coils: Vec<Vec3>,
        winches: Vec<WinchModel>,
        push: bool,
    ) -> Result<SuspendedDesign, MotionError> {
        let mut robot = self.handle.config().get().robot;
        let previous = (robot.coils.clone(), robot.winches.clone());
        robot.coils = coils;
        robot.winches = winches;
        let design = SuspendedDesign::new(robot.clone()).map_err(|error| invalid("report", error.to_string()))?;
        self.handle.config().update(|config| {
            config.robot = robot;
            let history = &mut config.calibration_history;
            if push {
                let sequence = history.last().map_or(1, |entry| entry.sequence + 1);
                history.push(CalibrationHistoryEntry {
                    sequence,
                    coils: previous.0,
                    winches: previous.1,
                });
                let excess = history.len().saturating_sub(MAX_CALIBRATION_HISTORY);
                history.drain(..excess);
            } else {
                history.pop();
            }
        })?;
        self.handle.replace_design(held, design.clone());
        self.handle.publish_state();
        self.handle.remember_lengths()?;
        Ok(design)
    }
}

/// The saved positions that `design` refuses, with the reason.
fn unreachable_positions(
    design: &SuspendedDesign,
    positions: &[cablebot_app::wire::SavedPosition],
) -> Vec<UnreachablePosition> {
    positions
        .iter()
        .filter_map(|saved| {
            let [x, y, z] = saved.position;
            design
                .check(&Vec3::new(x, y, z))
                .err()
                .map(|refusal| UnreachablePosition {
                    name: saved.name.clone(),
                    position: saved.position,
                    reason: refusal.to_string(),
                    refusal,
                })
        })
        .collect()
}

/// The session as the geometry layer's data, known positions moved into the calibration frame.
fn to_data(session: &Session, frame: &Frame) -> Result<CalibrationData, MotionError> {
    let n = session.poses.first().map_or(0, |p| p.counts.len());
    let poses = session
        .poses
        .iter()
        .map(|pose| CalibrationPose {
            counts: pose.counts.clone(),
            known_position: pose.known_position.map(|[x, y, z]| KnownPosition {
                position: frame.calibration_point(&Vec3::new(x, y, z)),
                sigma_m: pose.sigma_m.unwrap_or(DEFAULT_KNOWN_SIGMA_M),
            }),
        })
        .collect();
    let coils = n.max(MAX_COIL_NAMES);
    let tape = session
        .priors
        .tape
        .iter()
        .map(|t| {
            let (from, to) = pair_indices(&t.pair, coils).ok_or_else(|| invalid("tape", "bad pair"))?;
            Ok(TapeDistance {
                from,
                to,
                distance_m: t.distance_m,
                sigma_m: t.sigma_m.unwrap_or(DEFAULT_PRIOR_SIGMA_M),
            })
        })
        .collect::<Result<_, MotionError>>()?;
    let heights = session
        .priors
        .heights
        .iter()
        .map(|h| {
            let coil = coil_index(&h.coil, coils).ok_or_else(|| invalid("heights", "bad coil"))?;
            Ok(HeightPrior {
                coil,
                height_m: h.height_m,
                sigma_m: h.sigma_m.unwrap_or(DEFAULT_PRIOR_SIGMA_M),
            })
        })
        .collect::<Result<_, MotionError>>()?;
    Ok(CalibrationData { poses, tape, heights })
}

const MAX_COIL_NAMES: usize = cablebot_shared::MAX_COILS;

fn coil_index(name: &str, n: usize) -> Option<usize> {
    let mut chars = name.trim().chars();
    let letter = chars.next()?.to_ascii_uppercase();
    if chars.next().is_some() || !letter.is_ascii_uppercase() {
        return None;
    }
    let i = letter as usize - 'A' as usize;
    (i < n).then_some(i)
}

/// `"AC"` → (0, 2), in increasing order.
fn pair_indices(pair: &str, n: usize) -> Option<(usize, usize)> {
    let letters: Vec<char> = pair.trim().chars().collect();
    let [a, b] = letters[..] else {
        return None;
    };
    let (i, j) = (coil_index(&a.to_string(), n)?, coil_index(&b.to_string(), n)?);
    (i != j).then_some((i.min(j), i.max(j)))
}

/// A tape distance: positive, and no farther than the geometry's coordinates reach.
fn check_distance(field: &str, value: f64) -> Result<f64, MotionError> {
    if !value.is_finite() || value <= 0.0 || value > COORD_LIMIT_M {
        return Err(invalid(
            field,
            format!("{value} is not a positive number of metres up to {COORD_LIMIT_M}"),
        ));
    }
    Ok(value)
}

/// A standard deviation: positive, at most 1 m.
fn check_sigma(field: &str, value: f64) -> Result<f64, MotionError> {
    if !value.is_finite() || value <= 0.0 || value > 1.0 {
        return Err(invalid(
            field,
            format!("{value} is not a standard deviation between 0 and 1 m"),
        ));
    }
    Ok(value)
}

/// The calibration frame of a configured layout: A at the horizontal origin, B on +x (z unchanged).
#[derive(Debug, Clone, Copy)]
struct Frame {
    origin: Vec3,
    cos: f64,
    sin: f64,
}

impl Frame {
    fn of(coils: &[Vec3]) -> Self {
        let (a, b) = (coils[0], coils.get(1).copied().unwrap_or(coils[0] + Vec3::x()));
        let angle = (b.y - a.y).atan2(b.x - a.x);
        Self {
            origin: Vec3::new(a.x, a.y, 0.0),
            cos: angle.cos(),
            sin: angle.sin(),
        }
    }

    /// Rotation from the calibration frame to the configuration's.
    fn rotation(&self) -> Matrix3<f64> {
        Matrix3::new(self.cos, -self.sin, 0.0, self.sin, self.cos, 0.0, 0.0, 0.0, 1.0)
    }

    fn calibration_point(&self, p: &Vec3) -> Vec3 {
        self.rotation().transpose() * (p - self.origin)
    }

    fn world_point(&self, q: &Vec3) -> Vec3 {
        self.rotation() * q + self.origin
    }

    /// Moves the report's coils, poses, covariances and ellipsoid axes into the configuration's frame.
    fn report_to_world(&self, report: &mut CalibrationReport) {
        let r = self.rotation();
        for coil in &mut report.coils {
            *coil = self.world_point(coil);
        }
        for pose in &mut report.poses {
            pose.position = self.world_point(&pose.position);
        }
        for u in &mut report.coil_uncertainty {
            let c = Matrix3::from_fn(|i, j| u.covariance_m2[i][j]);
            let w = r * c * r.transpose();
            u.covariance_m2 = [0, 1, 2].map(|i| [w[(i, 0)], w[(i, 1)], w[(i, 2)]]);
            for axis in &mut u.axes {
                *axis = r * *axis;
            }
        }
        report.frame = format!(
            "the configuration's: coil A's x and y and the direction A -> B are kept as configured (the fit \
             cannot see them); {}",
            report.frame
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_round_trips_and_puts_a_at_the_origin_and_b_on_x() {
        let coils = [
            Vec3::new(1.0, 2.0, 2.0),
            Vec3::new(3.0, 4.0, 2.1),
            Vec3::new(0.0, 5.0, 2.0),
        ];
        let frame = Frame::of(&coils);
        let a = frame.calibration_point(&coils[0]);
        let b = frame.calibration_point(&coils[1]);
        assert!(a.x.abs() < 1e-12 && a.y.abs() < 1e-12 && (a.z - 2.0).abs() < 1e-12);
        assert!(b.y.abs() < 1e-12 && b.x > 0.0);
        for c in &coils {
            assert!((frame.world_point(&frame.calibration_point(c)) - c).norm() < 1e-12);
        }
    }

    #[test]
    fn pairs_and_coils_are_read_by_name() {
        assert_eq!(pair_indices("AC", 4), Some((0, 2)));
        assert_eq!(pair_indices("db", 4), Some((1, 3)));
        assert_eq!(pair_indices("AA", 4), None);
        assert_eq!(pair_indices("AE", 4), None);
        assert_eq!(pair_indices("ABC", 4), None);
        assert_eq!(coil_index("c", 4), Some(2));
        assert_eq!(coil_index("", 4), None);
    }
}
