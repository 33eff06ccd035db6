//! Programmed sequences: stored in the configuration, run step by step under the one motion lock (so a move
//! meanwhile is `409 busy` naming the sequence), paused, resumed, aborted. A sequence is preempted — it stops
//! and says why, in the state and in a `motion_stopped` event — by the emergency stop, by a step the workspace
//! check refuses, by a step whose target needs more tension than the design allows, and by a coil fault.

use super::lock::MotionGuard;
use super::service::{invalid, not_ready, Inner, MotionService, Running};
use super::stream::{self, Halt, LineEnd, Verdict};
use super::{MotionError, Started};
use cablebot_app::wire::{
    MotionName, RepeatProgress, Said, Sequence, SequenceCause, SequenceEnd, SequenceRun, SequenceStep, StepLabel,
};
use cablebot_shared::{LinePlan, Refusal, RobotDesign, Vec3};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How often a paused or waiting sequence looks at its controls.
const POLL: Duration = Duration::from_millis(20);

/// Pause and abort, set by the API, read by the running sequence at every tick.
#[derive(Debug, Default)]
pub(super) struct SequenceControl {
    paused: AtomicBool,
    aborted: AtomicBool,
}

impl SequenceControl {
    fn verdict(&self) -> Verdict {
        if self.paused.load(Ordering::SeqCst) || self.aborted.load(Ordering::SeqCst) {
            Verdict::Brake
        } else {
            Verdict::Go
        }
    }
}

/// One plain step of a run, with where it sits in the sequence.
struct Planned {
    step: SequenceStep,
    top: usize,
    repeat: Option<RepeatProgress>,
}

/// The end of a run: why, as the state and the event say it.
struct Ended {
    cause: SequenceCause,
    said: Said,
}

impl Ended {
    fn new(cause: SequenceCause, said: Said) -> Self {
        Self { cause, said }
    }

    /// Something said about `step`.
    fn in_step(cause: SequenceCause, step: &StepLabel, said: Said) -> Self {
        Self::new(
            cause,
            Said::InStep {
                step: step.clone(),
                said: Box::new(said),
            },
        )
    }
}

impl MotionService {
    pub fn sequences(&self) -> Vec<Sequence> {
        self.inner.config.get().sequences
    }

    /// Saves a sequence (replacing one of the same name) after checking it: structure and numbers, that the
    /// saved positions it names exist, and that its absolute targets pass the workspace check.
    pub fn save_sequence(&self, sequence: Sequence) -> Result<Sequence, MotionError> {
        sequence
            .validate()
            .map_err(|error| invalid(&error.field, error.reason))?;
        let positions = self.positions();
        let design = self.design();
        for (field, step) in plain_steps(&sequence.steps, "steps") {
            match step {
                SequenceStep::GoToPosition { name } if !positions.iter().any(|p| &p.name == name) => {
                    return Err(invalid(
                        &format!("{field}.name"),
                        Said::NoSavedPosition { name: name.clone() },
                    ));
                }
                SequenceStep::GoTo { target: [x, y, z] } => {
                    if let Err(refusal) = design.check(&Vec3::new(*x, *y, *z)) {
                        return Err(MotionError::Unreachable {
                            field: format!("{field}.target"),
                            refusal,
                        });
                    }
                }
                _ => {}
            }
        }
        self.inner.config.update(
            |config| match config.sequences.iter_mut().find(|s| s.name == sequence.name) {
                Some(old) => *old = sequence.clone(),
                None => config.sequences.push(sequence.clone()),
            },
        )?;
        Ok(sequence)
    }

    pub fn delete_sequence(&self, name: &str) -> Result<(), MotionError> {
        self.find_sequence(name)?;
        self.inner
            .config
            .update(|config| config.sequences.retain(|s| s.name != name))?;
        Ok(())
    }

    /// Starts the sequence `name`; it holds the motion lock until it ends.
    pub fn run_sequence(&self, name: &str) -> Result<Started, MotionError> {
        let sequence = self.find_sequence(name)?;
        self.current_position()?;
        let what = MotionName::Sequence {
            name: sequence.name.clone(),
        };
        let guard = self.inner.lock.try_acquire(what.clone())?;
        let what = what.to_string();
        let control = Arc::new(SequenceControl::default());
        *lock(&self.inner.sequence) = Some(control.clone());
        let planned = plan(&sequence);
        *lock(&self.inner.sequence_run) = Some(SequenceRun {
            name: sequence.name.clone(),
            step: 0,
            steps: sequence.steps.len(),
            repeat: None,
            doing: planned.first().map(|p| p.step.describe()).unwrap_or_default(),
            doing_step: planned.first().map(|p| p.step.clone()),
            paused: false,
            running: true,
            ended: None,
        });
        let _ = self.inner.events.send(super::MotionEvent::MotionStarted {
            motion: what.clone(),
            duration_s: 0.0,
        });
        super::monitor::publish_now(&self.inner);
        tokio::spawn(run(self.inner.clone(), guard, control, planned, what.clone()));
        Ok(Started {
            motion: what,
            duration_s: 0.0,
        })
    }

    /// Pauses the running sequence: a line brakes smoothly on itself, a wait stops counting.
    pub fn pause_sequence(&self) -> Result<SequenceRun, MotionError> {
        self.control_sequence(|control| control.paused.store(true, Ordering::SeqCst))
    }

    /// Resumes a paused sequence: the interrupted step is taken up again (a line to the same target).
    pub fn resume_sequence(&self) -> Result<SequenceRun, MotionError> {
        self.control_sequence(|control| control.paused.store(false, Ordering::SeqCst))
    }

    /// Aborts the running sequence: a line brakes smoothly, then the sequence ends.
    pub fn abort_sequence(&self) -> Result<SequenceRun, MotionError> {
        self.control_sequence(|control| control.aborted.store(true, Ordering::SeqCst))
    }

    fn control_sequence(&self, change: impl Fn(&SequenceControl)) -> Result<SequenceRun, MotionError> {
        let Some(control) = lock(&self.inner.sequence).clone() else {
            return Err(not_ready("sequence", Said::SequenceNotRunning));
        };
        change(&control);
        let paused = control.paused.load(Ordering::SeqCst);
        let mut run = lock(&self.inner.sequence_run);
        let Some(run) = run.as_mut() else {
            return Err(not_ready("sequence", Said::SequenceNotRunning));
        };
        run.paused = paused;
        Ok(run.clone())
    }

    fn find_sequence(&self, name: &str) -> Result<Sequence, MotionError> {
        self.sequences()
            .into_iter()
            .find(|s| s.name == name)
            .ok_or_else(|| MotionError::NotFound {
                field: "name".into(),
                said: Said::NoSequence { name: name.into() },
            })
    }
}

fn lock<T>(mutex: &std::sync::Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Every plain step with its field path (`steps[1].steps[0]`), repeat blocks opened once.
fn plain_steps<'a>(steps: &'a [SequenceStep], field: &str) -> Vec<(String, &'a SequenceStep)> {
    let mut out = Vec::new();
    for (i, step) in steps.iter().enumerate() {
        let here = format!("{field}[{i}]");
        match step {
            SequenceStep::Repeat { steps, .. } => out.extend(plain_steps(steps, &format!("{here}.steps"))),
            step => out.push((here, step)),
        }
    }
    out
}

/// The run's plain steps in order, repetitions unrolled (validation bounds their number).
fn plan(sequence: &Sequence) -> Vec<Planned> {
    let mut planned = Vec::new();
    for (top, step) in sequence.steps.iter().enumerate() {
        match step {
            SequenceStep::Repeat { times, steps } => {
                for iteration in 1..=*times {
                    for (i, step) in steps.iter().enumerate() {
                        planned.push(Planned {
                            step: step.clone(),
                            top,
                            repeat: Some(RepeatProgress {
                                iteration,
                                times: *times,
                                step: i,
                                steps: steps.len(),
                            }),
                        });
                    }
                }
            }
            step => planned.push(Planned {
                step: step.clone(),
                top,
                repeat: None,
            }),
        }
    }
    planned
}

async fn run(
    inner: Arc<Inner>,
    guard: MotionGuard,
    control: Arc<SequenceControl>,
    planned: Vec<Planned>,
    what: String,
) {
    let mut stops = inner.stops.subscribe();
    let mut ended = Ended::new(SequenceCause::Finished, Said::SequenceFinished);
    for planned in &planned {
        if let Some(run) = lock(&inner.sequence_run).as_mut() {
            run.step = planned.top;
            run.repeat = planned.repeat.clone();
            run.doing = planned.step.describe();
            run.doing_step = Some(planned.step.clone());
        }
        if let Err(end) = run_step(&inner, &control, planned, &mut stops).await {
            ended = end;
            break;
        }
    }
    *lock(&inner.sequence) = None;
    *lock(&inner.running) = None;
    let outcome = match ended.cause {
        SequenceCause::Finished => Ok(()),
        SequenceCause::EmergencyStop => Err(Halt::Emergency),
        _ => Err(Halt::Other(ended.said.clone())),
    };
    if let Some(run) = lock(&inner.sequence_run).as_mut() {
        run.running = false;
        run.paused = false;
        run.ended = Some(SequenceEnd {
            cause: ended.cause,
            reason: ended.said.to_string(),
            said: ended.said,
        });
    }
    stream::finish(&inner, guard, what, outcome);
    super::monitor::publish_now(&inner);
}

/// Runs one plain step to its end, through pauses; `Err` ends the sequence.
async fn run_step(
    inner: &Inner,
    control: &SequenceControl,
    planned: &Planned,
    stops: &mut tokio::sync::watch::Receiver<u64>,
) -> Result<(), Ended> {
    let label = StepLabel {
        number: planned.top + 1,
        repeat: planned.repeat.as_ref().map(|r| (r.iteration, r.times, r.step + 1)),
        step: planned.step.clone(),
    };
    if let SequenceStep::Wait { seconds } = planned.step {
        return wait(control, seconds, stops).await;
    }
    let mut target: Option<Vec3> = None;
    loop {
        wait_while_paused(control, stops).await?;
        let from = position_now(inner).map_err(|said| Ended::in_step(SequenceCause::CoilFault, &label, said))?;
        // The target is fixed when the step first starts: a relative move resumed after a pause does not add up.
        let to = match target {
            Some(to) => to,
            None => {
                let to = step_target(inner, &planned.step, from)
                    .map_err(|said| Ended::in_step(SequenceCause::Invalid, &label, said))?;
                target = Some(to);
                to
            }
        };
        let design = inner.design();
        check_line(&*design, &from, &to, inner).map_err(|(cause, said)| Ended::in_step(cause, &label, said))?;
        let duration = LinePlan::new(&*design, &from, &to, &inner.limits)
            .map(|plan| plan.summary().duration_s)
            .unwrap_or_default();
        *lock(&inner.running) = Some(Running {
            started: Instant::now(),
            duration_s: duration,
            line: Some((from, to)),
        });
        let outcome = stream::stream_line(inner, from, to, stops, &|| control.verdict()).await;
        *lock(&inner.running) = None;
        match outcome {
            Ok(LineEnd::Arrived) => return Ok(()),
            Ok(LineEnd::Braked) if control.aborted.load(Ordering::SeqCst) => {
                return Err(Ended::new(SequenceCause::Aborted, Said::AbortedDuring { step: label }))
            }
            // Paused: braked on the line; the loop waits for resume and takes the step up again.
            Ok(LineEnd::Braked) => continue,
            Err(Halt::Emergency) => return Err(Ended::new(SequenceCause::EmergencyStop, Said::EmergencyStop)),
            Err(Halt::Fault(said)) => {
                return Err(Ended::new(
                    SequenceCause::CoilFault,
                    Said::CoilFaultDuring {
                        step: label,
                        said: Box::new(said),
                    },
                ))
            }
            Err(halt) => return Err(Ended::in_step(SequenceCause::Workspace, &label, halt.said())),
        }
    }
}

/// The target and the whole line through the workspace check, a too-high tension told apart.
pub(super) fn check_line(
    design: &dyn RobotDesign,
    from: &Vec3,
    to: &Vec3,
    inner: &Inner,
) -> Result<(), (SequenceCause, Said)> {
    let classify = |refusal: Refusal| match refusal {
        Refusal::TensionTooHigh { .. } => (SequenceCause::TensionLimit, Said::TensionLimit { refusal }),
        refusal => (SequenceCause::Workspace, Said::WorkspaceRefused { refusal }),
    };
    design.check(to).map_err(classify)?;
    match LinePlan::new(design, from, to, &inner.limits) {
        Ok(_) => Ok(()),
        Err(cablebot_shared::GeometryError::Refused(refusal)) => Err(classify(refusal)),
        Err(error) => Err((SequenceCause::Workspace, Said::Geometry { error })),
    }
}

/// Where a line step goes, from `from`.
fn step_target(inner: &Inner, step: &SequenceStep, from: Vec3) -> Result<Vec3, Said> {
    match step {
        SequenceStep::GoTo { target: [x, y, z] } => Ok(Vec3::new(*x, *y, *z)),
        SequenceStep::MoveBy { delta: [x, y, z] } => Ok(from + Vec3::new(*x, *y, *z)),
        SequenceStep::GoToPosition { name } => saved_point(inner, name),
        SequenceStep::Wait { .. } | SequenceStep::Repeat { .. } => Ok(from),
    }
}

/// Where a saved position is now, or that it was deleted since the run started.
pub(super) fn saved_point(inner: &Inner, name: &str) -> Result<Vec3, Said> {
    inner
        .config
        .get()
        .positions
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.point())
        .ok_or_else(|| Said::SavedPositionGone { name: name.into() })
}

/// The platform's position from the drives now (not the last published state), or why it is unknown.
pub(super) fn position_now(inner: &Inner) -> Result<Vec3, Said> {
    let design = inner.design();
    let mut lengths = Vec::with_capacity(inner.coils.len());
    for (coil, winch) in inner.coils.iter().zip(design.winches()) {
        let status = coil.drive.status();
        if !status.attached || status.error.is_some() {
            return Err(Said::CoilFault {
                coil: coil.name.clone(),
                fault: crate::drive::status_fault(status.error.as_deref()),
            });
        }
        match coil.length(winch) {
            Some(length) => lengths.push(length),
            None => {
                return Err(Said::CoilNotZeroed {
                    coil: coil.name.clone(),
                })
            }
        }
    }
    let p = design
        .forward(&lengths)
        .map_err(|error| Said::PositionUnknownBecause { error })?
        .position;
    Ok(p)
}

/// Waits while paused; `Err` on abort or the emergency stop.
async fn wait_while_paused(
    control: &SequenceControl,
    stops: &mut tokio::sync::watch::Receiver<u64>,
) -> Result<(), Ended> {
    loop {
        if control.aborted.load(Ordering::SeqCst) {
            return Err(Ended::new(SequenceCause::Aborted, Said::Aborted));
        }
        if !control.paused.load(Ordering::SeqCst) {
            return Ok(());
        }
        tokio::select! {
            biased;
            _ = stops.changed() => return Err(Ended::new(SequenceCause::EmergencyStop, Said::EmergencyStop)),
            () = tokio::time::sleep(POLL) => {}
        }
    }
}

/// A wait step: counts only while not paused.
async fn wait(
    control: &SequenceControl,
    seconds: f64,
    stops: &mut tokio::sync::watch::Receiver<u64>,
) -> Result<(), Ended> {
    let mut left = Duration::from_secs_f64(seconds);
    while !left.is_zero() {
        // Time spent paused does not count.
        wait_while_paused(control, stops).await?;
        let slice = left.min(POLL);
        let started = Instant::now();
        tokio::select! {
            biased;
            _ = stops.changed() => return Err(Ended::new(SequenceCause::EmergencyStop, Said::EmergencyStop)),
            () = tokio::time::sleep(slice) => {}
        }
        left = left.saturating_sub(started.elapsed());
    }
    Ok(())
}
