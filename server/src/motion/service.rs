//! The motion service's commands. Each motion checks its input and the workspace, then takes the one
//! motion lock without waiting, then runs in its own task; reading state and stopping never take the lock.

use super::error::{drive_error, finite_point, geometry_error, invalid, not_ready, ready_status, turning, MotionError};
use super::lock::MotionGuard;
use super::{monitor, stream, Coil, MotionEvent, MotionLock, RobotState, Started};
use crate::config::{ConfigError, ConfigStore, SavedPosition};
use crate::drive::DriveError;
use cablebot_app::wire::{MotionName, Said};
use cablebot_shared::{coil_name, LinePlan, MotionLimits, RobotDesign, SuspendedDesign, Vec3};
use std::sync::{Arc, Mutex, RwLock};
use std::time::Instant;
use tokio::sync::{broadcast, watch};

#[derive(Clone)]
pub struct MotionService {
    pub(super) inner: Arc<Inner>,
}

/// What the state tells every client about the running motion.
#[derive(Debug, Clone, Copy)]
pub(super) struct Running {
    pub started: Instant,
    /// Planned duration, seconds (0 for "until stopped").
    pub duration_s: f64,
    /// Start and target of a straight-line motion.
    pub line: Option<(Vec3, Vec3)>,
}

pub(super) struct Inner {
    pub coils: Vec<Coil>,
    /// The geometry every motion and the monitor use; replaced (under the motion lock) when the coil
    /// coordinates change. Readers clone the `Arc` and never hold the lock across an await.
    pub design: RwLock<Arc<SuspendedDesign>>,
    pub limits: MotionLimits,
    pub config: ConfigStore,
    pub lock: MotionLock,
    /// Bumped by every emergency stop; running motions watch it.
    pub stops: watch::Sender<u64>,
    /// Why the last emergency stop came (the STOP button, a bump on the platform…): what a stopped motion says.
    pub stop_reason: Mutex<Said>,
    pub state: watch::Sender<RobotState>,
    pub events: broadcast::Sender<MotionEvent>,
    /// The running motion's start, planned duration and line, for its progress and every client's preview.
    pub running: Mutex<Option<Running>>,
    /// The self-calibration session (recorded poses, priors, last fit), in memory only.
    pub calibration: Mutex<super::calibration::Session>,
    /// The configuration's `last_lengths`, kept here too so the monitor never waits for a file write.
    pub last_lengths: Mutex<Option<Vec<f64>>>,
    /// The running hold-to-jog's heartbeat and release, if one runs.
    pub hold: Mutex<Option<Arc<super::hold::Hold>>>,
    /// The running sequence's pause and abort, if one runs.
    pub sequence: Mutex<Option<Arc<super::brakes::Brakes>>>,
    /// The running sequence's progress, or how the last one ended (the state shows it).
    pub sequence_run: Mutex<Option<cablebot_app::wire::SequenceRun>>,
    /// The running challenge, if one runs.
    pub challenge: Mutex<Option<super::challenge::Active>>,
    /// Every challenge round of this server session.
    pub challenge_results: Mutex<Vec<cablebot_app::wire::ChallengeResult>>,
    /// The running reactive program's inputs and abort, if one runs.
    pub program: Mutex<Option<Arc<super::program::ProgramControl>>>,
    /// The running program's instant, or how the last one ended (the state shows it).
    pub program_run: Mutex<Option<cablebot_app::wire::ProgramRun>>,
    /// The commanded acceleration of the recent lines (the platform phone compares with it).
    pub commanded: Mutex<super::commanded_log::CommandedLog>,
}

impl Inner {
    /// Why the last emergency stop came, as every motion it ended says it.
    pub fn stop_said(&self) -> Said {
        self.stop_reason
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clone()
    }

    pub fn design(&self) -> Arc<SuspendedDesign> {
        self.design
            .read()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clone()
    }

    /// Replaces the geometry (the caller holds the motion lock).
    pub fn set_design(&self, design: SuspendedDesign) {
        *self.design.write().unwrap_or_else(|poisoned| poisoned.into_inner()) = Arc::new(design);
    }
}

impl MotionService {
    /// Takes ownership of the drives (one per coil, in config order) and starts the state monitor.
    pub fn start(coils: Vec<Coil>, design: SuspendedDesign, limits: MotionLimits, config: ConfigStore) -> Self {
        let last_lengths = config.get().last_lengths;
        let inner = Arc::new(Inner {
            coils,
            design: RwLock::new(Arc::new(design)),
            limits,
            config,
            lock: MotionLock::default(),
            stops: watch::channel(0).0,
            stop_reason: Mutex::new(Said::EmergencyStop),
            state: watch::channel(RobotState::default()).0,
            events: broadcast::channel(256).0,
            running: Mutex::new(None),
            calibration: Mutex::new(super::calibration::Session::default()),
            last_lengths: Mutex::new(last_lengths),
            hold: Mutex::new(None),
            sequence: Mutex::new(None),
            sequence_run: Mutex::new(None),
            challenge: Mutex::new(None),
            challenge_results: Mutex::new(Vec::new()),
            program: Mutex::new(None),
            program_run: Mutex::new(None),
            commanded: Mutex::new(Default::default()),
        });
        // The first state is read now, so the very first request already knows where the platform is.
        inner.state.send_replace(monitor::read(&inner));
        monitor::spawn(inner.clone());
        Self { inner }
    }

    /// The latest state (never waits for a motion).
    pub fn state(&self) -> RobotState {
        self.inner.state.borrow().clone()
    }

    pub fn watch_state(&self) -> watch::Receiver<RobotState> {
        self.inner.state.subscribe()
    }

    pub fn events(&self) -> broadcast::Receiver<MotionEvent> {
        self.inner.events.subscribe()
    }

    /// The current geometry (it changes when the coil coordinates are edited).
    pub fn design(&self) -> Arc<SuspendedDesign> {
        self.inner.design()
    }

    pub fn config(&self) -> &ConfigStore {
        &self.inner.config
    }

    /// Number of coils.
    pub fn coil_count(&self) -> usize {
        self.inner.coils.len()
    }

    /// Holds the motion lock for a change that is not a motion (resetting the simulator): refused with
    /// `busy` while a motion runs, and no motion starts until the guard is dropped.
    pub fn exclusive(&self, what: MotionName) -> Result<MotionGuard, MotionError> {
        Ok(self.inner.lock.try_acquire(what)?)
    }

    /// Publishes the state now (after a change behind the service's back, such as a simulator reset) and
    /// remembers the cable lengths.
    pub fn refresh_state(&self) -> Result<(), MotionError> {
        monitor::publish_now(&self.inner);
        Ok(self.remember_lengths()?)
    }

    /// Emergency stop: tells every drive to stop at once and ends the running motion. Never waits for
    /// the motion lock; returns when every drive has taken the stop, or after [`stream::STOP_WAIT`] naming
    /// the drives that did not (a hung link cannot hold the answer back).
    pub async fn stop(&self) -> Vec<(String, DriveError)> {
        self.stop_because(Said::EmergencyStop).await
    }

    /// The emergency stop for another reason than the STOP button (a bump on the platform, a phone gone
    /// silent): the same stop, and every motion it ends says `said`.
    pub async fn stop_because(&self, said: Said) -> Vec<(String, DriveError)> {
        *self
            .inner
            .stop_reason
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner()) = said.clone();
        self.inner.stops.send_modify(|generation| *generation += 1);
        let failures = stream::stop_drives(&self.inner).await;
        let _ = self.inner.events.send(MotionEvent::MotionStopped {
            motion: self.inner.lock.current().map(|motion| motion.to_string()),
            reason: said.to_string(),
            said,
        });
        failures
    }

    /// Goes to `target` (absolute), or shifts by it (`relative`), along a straight line.
    pub async fn move_to(&self, target: [f64; 3], relative: bool) -> Result<Started, MotionError> {
        let target = finite_point("target", target)?;
        let from = self.current_position()?;
        let to = if relative { from + target } else { target };
        self.line(from, to, MotionName::MoveTo { target: to.into() }).await
    }

    /// Moves along one axis by `delta` metres.
    pub async fn jog(&self, axis: &str, delta: f64) -> Result<Started, MotionError> {
        let index = super::hold::axis_index(axis)?;
        if !delta.is_finite() || delta == 0.0 {
            return Err(invalid("delta", Said::JogDelta));
        }
        let from = self.current_position()?;
        let mut to = from;
        to[index] += delta;
        // The target is the request's delta: a refusal names it.
        let what = MotionName::Jog {
            axis: axis.to_ascii_lowercase(),
            delta_m: delta,
        };
        self.line(from, to, what).await.map_err(|error| match error {
            MotionError::Unreachable { refusal, .. } => MotionError::Unreachable {
                field: "delta".into(),
                refusal,
            },
            MotionError::Invalid { said, .. } => invalid("delta", said),
            other => other,
        })
    }

    /// Goes to a saved position, by name.
    pub async fn go_to_saved(&self, name: &str) -> Result<Started, MotionError> {
        let saved = self.find_saved(name)?;
        let from = self.current_position()?;
        self.line(from, saved.point(), MotionName::GoToPosition { name: saved.name })
            .await
    }

    /// Winds (`turns` > 0) or unwinds (`turns` < 0) one coil by a number of drum turns; the others hold.
    pub async fn step_coil(&self, coil: &str, turns: f64) -> Result<Started, MotionError> {
        if !turns.is_finite() || turns == 0.0 || turns.abs() > 1000.0 {
            return Err(invalid("turns", Said::Turns));
        }
        let (index, coil, status) = self.attached_coil(coil)?;
        let counts = coil.counts_for_turns(turns);
        let target = status.position + counts;
        let speed = self.coil_speed(coil);
        let what = MotionName::StepCoil {
            coil: coil.name.clone(),
            turns,
        };
        let guard = self.inner.lock.try_acquire(what.clone())?;
        let duration = counts.abs() / speed;
        stream::prepare(coil, speed, &self.inner.limits)
            .await
            .map_err(|error| drive_error(coil, error))?;
        coil.drive
            .move_to(target)
            .await
            .map_err(|error| drive_error(coil, error))?;
        Ok(self.spawn_wait(guard, what, duration, vec![index]))
    }

    /// Runs one coil continuously (calibration) until [`MotionService::stop`].
    pub async fn run_coil(&self, coil: &str, wind: bool) -> Result<Started, MotionError> {
        let (index, coil, _) = self.attached_coil(coil)?;
        let speed = self.coil_speed(coil);
        let velocity = if wind { -speed } else { speed } * coil.winch.direction.sign();
        let what = MotionName::RunCoil {
            coil: coil.name.clone(),
            wind,
        };
        let guard = self.inner.lock.try_acquire(what.clone())?;
        stream::prepare(coil, speed, &self.inner.limits)
            .await
            .map_err(|error| drive_error(coil, error))?;
        coil.drive
            .run(velocity)
            .await
            .map_err(|error| drive_error(coil, error))?;
        Ok(self.spawn_wait(guard, what, 0.0, vec![index]))
    }

    /// Zeroes a coil: its cable mark is at the exit, so its length is the winch's home length l₀.
    pub async fn zero_coil(&self, coil: &str) -> Result<(), MotionError> {
        let index = self.coil_index(coil)?;
        let coil = &self.inner.coils[index];
        let _guard = self.inner.lock.try_acquire(MotionName::ZeroCoil {
            coil: coil.name.clone(),
        })?;
        let status = coil.drive.status();
        if status.moving {
            return Err(turning(coil));
        }
        let count = coil
            .winch
            .length_to_steps(coil.winch.home_length_m)
            .map_err(|error| invalid(&format!("winch {}", coil.name), error.to_string()))?;
        coil.drive.zero(count).await.map_err(|error| drive_error(coil, error))?;
        self.remember_lengths()?;
        Ok(())
    }

    /// Gives every attached coil that lost its zero its last known cable length (as zeroing does with the
    /// mark's length): after a restart or a re-plug, when the drums did not turn meanwhile, no re-zero is
    /// needed. Returns the names of the restored coils and the lengths used.
    pub async fn restore_lengths(&self) -> Result<(Vec<String>, Vec<f64>), MotionError> {
        let _guard = self.inner.lock.try_acquire(MotionName::RestoreLengths)?;
        let Some(lengths) = self.inner.config.get().last_lengths else {
            return Err(not_ready("last_lengths", Said::LastLengthsUnknown));
        };
        let design = self.inner.design();
        let mut orders = Vec::new();
        for ((coil, &length), winch) in self.inner.coils.iter().zip(&lengths).zip(design.winches()) {
            let status = coil.drive.status();
            if !status.attached || status.zeroed {
                continue;
            }
            if status.moving {
                return Err(turning(coil));
            }
            let count = winch
                .length_to_steps(length)
                .map_err(|error| invalid("last_lengths", error.to_string()))?;
            orders.push((coil, count));
        }
        if orders.is_empty() {
            return Err(not_ready("coils", Said::NothingToRestore));
        }
        let mut restored = Vec::new();
        for (coil, count) in orders {
            coil.drive.zero(count).await.map_err(|error| drive_error(coil, error))?;
            restored.push(coil.name.clone());
        }
        tracing::info!(coils = ?restored, ?lengths, "last cable lengths restored");
        monitor::publish_now(&self.inner);
        self.remember_lengths()?;
        Ok((restored, lengths))
    }

    /// Saves the current position under `name` (replacing one of the same name).
    pub fn save_position(&self, name: &str) -> Result<SavedPosition, MotionError> {
        let name = valid_name(name)?;
        let state = self.state();
        let (Some(position), Some(lengths)) = (
            state.position,
            state.lengths.iter().copied().collect::<Option<Vec<_>>>(),
        ) else {
            return Err(not_ready("position", Said::PositionUnknown));
        };
        let saved = SavedPosition {
            name: name.clone(),
            position,
            lengths,
        };
        self.inner.config.update(|config| {
            config.positions.retain(|p| p.name != name);
            config.positions.push(saved.clone());
        })?;
        Ok(saved)
    }

    pub fn delete_position(&self, name: &str) -> Result<(), MotionError> {
        self.find_saved(name)?;
        self.inner
            .config
            .update(|config| config.positions.retain(|p| p.name != name))?;
        Ok(())
    }

    pub fn positions(&self) -> Vec<SavedPosition> {
        self.inner.config.get().positions
    }

    fn find_saved(&self, name: &str) -> Result<SavedPosition, MotionError> {
        self.positions()
            .into_iter()
            .find(|p| p.name == name)
            .ok_or_else(|| MotionError::NotFound {
                field: "name".into(),
                said: Said::NoSavedPosition { name: name.into() },
            })
    }

    fn coil_index(&self, coil: &str) -> Result<usize, MotionError> {
        self.inner
            .coils
            .iter()
            .position(|c| c.name.eq_ignore_ascii_case(coil))
            .ok_or_else(|| {
                let names: Vec<_> = (0..self.inner.coils.len()).map(|i| coil_name(i).to_string()).collect();
                MotionError::NotFound {
                    field: "coil".into(),
                    said: Said::NoCoil {
                        coil: coil.into(),
                        coils: names.join(", "),
                    },
                }
            })
    }

    /// The coil named `coil`, if its board answers, with its index and status.
    fn attached_coil(&self, coil: &str) -> Result<(usize, &Coil, crate::drive::DriveStatus), MotionError> {
        let index = self.coil_index(coil)?;
        let coil = &self.inner.coils[index];
        let status = coil.drive.status();
        if !status.attached {
            return Err(not_ready(
                &coil.name,
                Said::CoilNotReady {
                    coil: coil.name.clone(),
                    fault: crate::drive::status_fault(status.error.as_deref()),
                },
            ));
        }
        Ok((index, coil, status))
    }

    /// Speed of a single-coil motion, counts/s: the cable speed limit.
    fn coil_speed(&self, coil: &Coil) -> f64 {
        coil.single_speed(&self.inner.limits)
    }

    /// The platform's position, or why it is unknown, naming the first coil at fault.
    pub(super) fn current_position(&self) -> Result<Vec3, MotionError> {
        let state = self.state();
        if let Some([x, y, z]) = state.position {
            return Ok(Vec3::new(x, y, z));
        }
        for coil in &self.inner.coils {
            ready_status(coil)?;
        }
        Err(not_ready("position", Said::PositionUnknown))
    }

    /// Plans the line (which checks the workspace), takes the lock and starts streaming.
    pub(super) async fn line(&self, from: Vec3, to: Vec3, what: MotionName) -> Result<Started, MotionError> {
        let duration = {
            let design = self.inner.design();
            // A start outside the workspace is not the target's fault: usually a coil was zeroed away from its
            // mark. Say so, and how to get out (one coil at a time, or zero again).
            if let Err(refusal) = design.check(&from) {
                return Err(not_ready(
                    "position",
                    Said::OutsideWorkspace {
                        position: from.into(),
                        refusal,
                    },
                ));
            }
            let plan = LinePlan::new(&*design, &from, &to, &self.inner.limits).map_err(geometry_error)?;
            plan.summary().duration_s
        };
        let guard = self.inner.lock.try_acquire(what.clone())?;
        let inner = self.inner.clone();
        let started = self.started(&what, duration, Some((from, to)));
        tokio::spawn(stream::run_line(inner, guard, from, to, what.to_string()));
        Ok(started)
    }

    /// Holds the lock until the given coils stop (or an emergency stop), then releases it.
    fn spawn_wait(&self, guard: MotionGuard, what: MotionName, duration: f64, coils: Vec<usize>) -> Started {
        let started = self.started(&what, duration, None);
        tokio::spawn(stream::wait_for_coils(
            self.inner.clone(),
            guard,
            what.to_string(),
            coils,
        ));
        started
    }

    pub(super) fn started(&self, what: &MotionName, duration: f64, line: Option<(Vec3, Vec3)>) -> Started {
        if let Ok(mut running) = self.inner.running.lock() {
            *running = Some(Running {
                started: Instant::now(),
                duration_s: duration,
                line,
            });
        }
        let _ = self.inner.events.send(MotionEvent::MotionStarted {
            motion: what.to_string(),
            duration_s: duration,
        });
        Started {
            motion: what.to_string(),
            duration_s: duration,
        }
    }

    fn remember_lengths(&self) -> Result<(), ConfigError> {
        stream::remember_lengths(&self.inner)
    }
}

fn valid_name(name: &str) -> Result<String, MotionError> {
    let name = name.trim();
    if name.is_empty() || name.chars().count() > 60 {
        return Err(invalid("name", Said::SavedName));
    }
    Ok(name.to_string())
}
