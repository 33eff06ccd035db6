//! Programmed sequences: stored in the configuration, run step by step under the one motion lock (so a move
//! meanwhile is `409 busy` naming the sequence), paused, resumed, aborted. A sequence is preempted — it stops
//! and says why, in the state and in a `motion_stopped` event — by the emergency stop, by a step the workspace
//! check refuses, by a step whose target needs more tension than the design allows, and by a coil fault.

use super::brakes::Brakes;
use super::error::{invalid, not_ready, MotionError};
use super::follow::Followed;
use super::handle::MotionHandle;
use super::lease::Lease;
use super::panel::{Panel, Shown};
use super::supervisor::Halt;
use cablebot_app::wire::{
    MotionName, RepeatProgress, RobotState, Said, Sequence, SequenceCause, SequenceEnd, SequenceRun, SequenceStep,
    Started, StepLabel,
};
use cablebot_shared::{RobotDesign, Vec3};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How often a paused or waiting sequence looks at its controls.
const POLL: Duration = Duration::from_millis(20);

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

/// The stored sequences, and the running one if there is one.
#[derive(Clone)]
pub struct Sequences {
    handle: MotionHandle,
    shown: Arc<Shared>,
}

/// What the API and the running sequence share.
#[derive(Default)]
struct Shared {
    /// The running sequence's pause and abort.
    brakes: Mutex<Option<Arc<Brakes>>>,
    /// The running sequence's progress, or how the last one ended (the state shows it).
    run: Mutex<Option<SequenceRun>>,
}

impl Panel for Shared {
    fn show(&self, state: &mut RobotState) -> Shown {
        state.sequence_run = lock(&self.run).clone();
        Shown::Steady
    }
}

impl Sequences {
    pub(super) fn new(handle: MotionHandle) -> Self {
        Self {
            handle,
            shown: Arc::default(),
        }
    }

    /// What the published state shows of the running sequence.
    pub(super) fn panel(&self) -> Arc<dyn Panel> {
        self.shown.clone()
    }

    pub fn list(&self) -> Vec<Sequence> {
        self.handle.config().get().sequences
    }

    /// Saves a sequence (replacing one of the same name) after checking it: structure and numbers, that the
    /// saved positions it names exist, and that its absolute targets pass the workspace check.
    pub fn save(&self, sequence: Sequence) -> Result<Sequence, MotionError> {
        sequence
            .validate()
            .map_err(|error| invalid(&error.field, error.reason))?;
        let positions = self.handle.positions();
        let design = self.handle.design();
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
        self.handle.config().update(
            |config| match config.sequences.iter_mut().find(|s| s.name == sequence.name) {
                Some(old) => *old = sequence.clone(),
                None => config.sequences.push(sequence.clone()),
            },
        )?;
        Ok(sequence)
    }

    pub fn delete(&self, name: &str) -> Result<(), MotionError> {
        self.find(name)?;
        self.handle
            .config()
            .update(|config| config.sequences.retain(|s| s.name != name))?;
        Ok(())
    }

    /// Starts the sequence `name`; it holds the motion lock until it ends.
    pub fn run(&self, name: &str) -> Result<Started, MotionError> {
        let sequence = self.find(name)?;
        self.handle.position()?;
        let lease = self.handle.begin(MotionName::Sequence {
            name: sequence.name.clone(),
        })?;
        let control = Arc::new(Brakes::default());
        *lock(&self.shown.brakes) = Some(control.clone());
        let planned = plan(&sequence);
        *lock(&self.shown.run) = Some(SequenceRun {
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
        let started = lease.started_untimed();
        self.handle.publish_state();
        tokio::spawn(run(self.clone(), lease, control, planned));
        Ok(started)
    }

    /// Pauses the running sequence: a line brakes smoothly on itself, a wait stops counting.
    pub fn pause(&self) -> Result<SequenceRun, MotionError> {
        self.control(|control| control.freeze(true))
    }

    /// Resumes a paused sequence: the interrupted step is taken up again (a line to the same target).
    pub fn resume(&self) -> Result<SequenceRun, MotionError> {
        self.control(|control| control.freeze(false))
    }

    /// Aborts the running sequence: a line brakes smoothly, then the sequence ends.
    pub fn abort(&self) -> Result<SequenceRun, MotionError> {
        self.control(Brakes::kill)
    }

    fn control(&self, change: impl Fn(&Brakes)) -> Result<SequenceRun, MotionError> {
        let Some(control) = lock(&self.shown.brakes).clone() else {
            return Err(not_ready("sequence", Said::SequenceNotRunning));
        };
        change(&control);
        let paused = control.frozen();
        let mut run = lock(&self.shown.run);
        let Some(run) = run.as_mut() else {
            return Err(not_ready("sequence", Said::SequenceNotRunning));
        };
        run.paused = paused;
        Ok(run.clone())
    }

    fn find(&self, name: &str) -> Result<Sequence, MotionError> {
        self.list()
            .into_iter()
            .find(|s| s.name == name)
            .ok_or_else(|| MotionError::NotFound {
                field: "name".into(),
                said: Said::NoSequence { name: name.into() },
            })
    }
}

fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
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

async fn run(sequences: Sequences, lease: Lease, control: Arc<Brakes>, planned: Vec<Planned>) {
    let shown = &sequences.shown;
    let mut ended = Ended::new(SequenceCause::Finished, Said::SequenceFinished);
    for planned in &planned {
        if let Some(run) = lock(&shown.run).as_mut() {
            run.step = planned.top;
            run.repeat = planned.repeat.clone();
            run.doing = planned.step.describe();
            run.doing_step = Some(planned.step.clone());
        }
        if let Err(end) = run_step(&sequences.handle, &lease, &control, planned).await {
            ended = end;
            break;
        }
    }
    *lock(&shown.brakes) = None;
    let outcome = match ended.cause {
        SequenceCause::Finished => Ok(()),
        SequenceCause::EmergencyStop => Err(Halt::Emergency),
        _ => Err(Halt::Other(ended.said.clone())),
    };
    // The lock first: a client that reads "not running" may move at once.
    lease.finish(outcome);
    if let Some(run) = lock(&shown.run).as_mut() {
        run.running = false;
        run.paused = false;
        run.ended = Some(SequenceEnd {
            cause: ended.cause,
            reason: ended.said.to_string(),
            said: ended.said,
        });
    }
    sequences.handle.publish_state();
}

/// Runs one plain step to its end, through pauses; `Err` ends the sequence.
async fn run_step(handle: &MotionHandle, lease: &Lease, control: &Brakes, planned: &Planned) -> Result<(), Ended> {
    let label = StepLabel {
        number: planned.top + 1,
        repeat: planned.repeat.as_ref().map(|r| (r.iteration, r.times, r.step + 1)),
        step: planned.step.clone(),
    };
    if let SequenceStep::Wait { seconds } = planned.step {
        return wait(lease, control, seconds).await;
    }
    let target = |from| step_target(handle, &planned.step, from);
    match lease.follow_line(control, target).await {
        Followed::Arrived => Ok(()),
        Followed::Killed { moving: true } => {
            Err(Ended::new(SequenceCause::Aborted, Said::AbortedDuring { step: label }))
        }
        Followed::Killed { moving: false } => Err(Ended::new(SequenceCause::Aborted, Said::Aborted)),
        Followed::Emergency => Err(Ended::new(SequenceCause::EmergencyStop, lease.stop_said())),
        Followed::NoPosition(said) => Err(Ended::in_step(SequenceCause::CoilFault, &label, said)),
        Followed::NoTarget(said) => Err(Ended::in_step(SequenceCause::Invalid, &label, said)),
        Followed::Refused(cause, said) => Err(Ended::in_step(cause, &label, said)),
        Followed::Fault(said) => Err(Ended::new(
            SequenceCause::CoilFault,
            Said::CoilFaultDuring {
                step: label,
                said: Box::new(said),
            },
        )),
    }
}

/// Where a line step goes, from `from`.
fn step_target(handle: &MotionHandle, step: &SequenceStep, from: Vec3) -> Result<Vec3, Said> {
    match step {
        SequenceStep::GoTo { target: [x, y, z] } => Ok(Vec3::new(*x, *y, *z)),
        SequenceStep::MoveBy { delta: [x, y, z] } => Ok(from + Vec3::new(*x, *y, *z)),
        SequenceStep::GoToPosition { name } => handle.saved_point(name),
        SequenceStep::Wait { .. } | SequenceStep::Repeat { .. } => Ok(from),
    }
}

/// Waits while paused; `Err` on abort or the emergency stop.
async fn wait_while_paused(lease: &Lease, control: &Brakes) -> Result<(), Ended> {
    if control.until_free(&mut lease.stops()).await {
        Ok(())
    } else if control.killed() {
        Err(Ended::new(SequenceCause::Aborted, Said::Aborted))
    } else {
        Err(Ended::new(SequenceCause::EmergencyStop, lease.stop_said()))
    }
}

/// A wait step: counts only while not paused.
async fn wait(lease: &Lease, control: &Brakes, seconds: f64) -> Result<(), Ended> {
    let mut left = Duration::from_secs_f64(seconds);
    while !left.is_zero() {
        // Time spent paused does not count.
        wait_while_paused(lease, control).await?;
        let slice = left.min(POLL);
        let started = Instant::now();
        tokio::select! {
            biased;
            () = lease.stopped() => return Err(Ended::new(SequenceCause::EmergencyStop, lease.stop_said())),
            () = tokio::time::sleep(slice) => {}
        }
        left = left.saturating_sub(started.elapsed());
    }
    Ok(())
}
