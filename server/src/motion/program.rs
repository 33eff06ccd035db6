//! Reactive robot programs on the robot (docs/REACTIVE.md): a program is one motion that holds the lock while
//! it runs, driven instant by instant on a 20 ms tick by the geometry layer's `Machine`. The machine decides;
//! this file carries its commands out — a line or a coil turn at a time (the checker guarantees no more),
//! braked when an abort kills it, braked and taken up again along the same line when a suspend freezes it —
//! and feeds it the instant's inputs: the program's buttons, the platform's signals, and `arrived` when a
//! motion ends. The emergency stop ends everything within one tick.
//!
//! The one runner: a program written with the step editor (what a sequence was) runs here like any other, and
//! ends with the causes a sequence ended with — `aborted`, `emergency_stop`, `workspace`, `tension_limit`,
//! `coil_fault`, `invalid` — naming the line (the page turns it into the step).

use super::brakes::Brakes;
use super::error::{invalid, not_ready, MotionError};
use super::follow::Followed;
use super::handle::MotionHandle;
use super::lease::Lease;
use super::panel::{Panel, Shown};
use super::supervisor::{Halt, Verdict};
use cablebot_app::wire::{
    MotionEvent, MotionName, ProgramCause, ProgramEnd, ProgramInstant, ProgramRun, RobotState, Said, Started,
};
use cablebot_shared::reactive::{
    compile, Builtin, CheckedProgram, Command, Diagnostic, Inputs, Machine, Motion, MotionId, Signal, Span,
    DEFAULT_TICK_S,
};
use cablebot_shared::{RobotDesign, Vec3};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::{broadcast, mpsc};
use tokio::task::JoinHandle;

/// One instant of a program.
const TICK: Duration = Duration::from_millis(20);
/// How often a turning coil is looked at.
const POLL: Duration = Duration::from_millis(10);

/// What the API hands the running program: signals for its next instant, the pause and the abort.
#[derive(Debug, Default)]
struct ProgramControl {
    inputs: Mutex<Vec<Signal>>,
    /// Frozen: paused (no instant passes, its motion brakes); killed: aborted.
    brakes: Arc<Brakes>,
    buttons: Vec<String>,
}

/// How one of the program's motions ended.
enum Outcome {
    Arrived,
    /// Braked because the program no longer wants it (an abort, the program's end, the emergency stop).
    Killed,
    /// It could not be carried out: the program ends with this cause, saying why.
    Halted(ProgramCause, Said),
}

/// Running reactive programs (the stored ones: `program_store.rs`).
#[derive(Clone)]
pub struct Programs {
    pub(super) handle: MotionHandle,
    shown: Arc<Shared>,
}

/// What the API and the running program share.
#[derive(Default)]
struct Shared {
    /// The running program's inputs and abort.
    control: Mutex<Option<Arc<ProgramControl>>>,
    /// The running program's instant, or how the last one ended (the state shows it).
    run: Mutex<Option<ProgramRun>>,
}

impl Panel for Shared {
    fn show(&self, state: &mut RobotState) -> Shown {
        state.program = lock(&self.run).clone();
        Shown::Steady
    }
}

impl Programs {
    pub(super) fn new(handle: MotionHandle) -> Self {
        Self {
            handle,
            shown: Arc::default(),
        }
    }

    /// What the published state shows of the running program.
    pub(super) fn panel(&self) -> Arc<dyn Panel> {
        self.shown.clone()
    }

    /// What the checker says about a program (errors and warnings, each at its line:column), running nothing.
    pub fn check(&self, source: &str) -> Vec<Diagnostic> {
        match compile(source) {
            Ok(program) => program.warnings().to_vec(),
            Err(diagnostics) => diagnostics,
        }
    }

    /// Compiles and starts a program: refused with its diagnostics if it does not compile, naming the line
    /// of a motion that cannot be carried out (a target outside the workspace, a saved position or a coil
    /// that does not exist), and `busy` while anything else moves.
    pub fn run(&self, source: &str) -> Result<Started, MotionError> {
        self.start(source, None)
    }

    /// Starts the saved program `name` (as [`Programs::run`] its text); the state and a `busy` answer name it.
    pub fn run_saved(&self, name: &str) -> Result<Started, MotionError> {
        let saved = self.saved(name)?;
        self.start(&saved.source, Some(saved.name))
    }

    fn start(&self, source: &str, name: Option<String>) -> Result<Started, MotionError> {
        let program = compile(source).map_err(|diagnostics| invalid("source", Said::ProgramInvalid { diagnostics }))?;
        self.check_motions(&program)?;
        self.handle.position()?;
        let lease = self.handle.begin(MotionName::Program { name: name.clone() })?;
        let control = Arc::new(ProgramControl {
            buttons: program.buttons().to_vec(),
            ..ProgramControl::default()
        });
        *lock(&self.shown.control) = Some(control.clone());
        *lock(&self.shown.run) = Some(ProgramRun {
            name,
            running: true,
            paused: false,
            instant: 0,
            buttons: program.buttons().to_vec(),
            emitted: program.emitted().to_vec(),
            variables: program.variables().to_vec(),
            active: Vec::new(),
            ended: None,
        });
        let started = lease.started_untimed();
        self.handle.publish_state();
        tokio::spawn(run(self.clone(), Arc::new(lease), control, program));
        Ok(started)
    }

    /// Aborts the running program: its line brakes, then it ends.
    pub fn abort(&self) -> Result<(), MotionError> {
        self.running_program()?.brakes.kill();
        Ok(())
    }

    /// Pauses the running program (`true`) or resumes it: while paused no instant passes — a `wait` stops
    /// counting, signals are not heard, as in a `suspend` — and its motion brakes on itself, to be taken up
    /// again along the same line.
    pub fn pause(&self, paused: bool) -> Result<ProgramRun, MotionError> {
        let control = self.running_program()?;
        control.brakes.freeze(paused);
        let run = lock(&self.shown.run).as_mut().map(|run| {
            run.paused = paused;
            run.clone()
        });
        self.handle.publish_state();
        run.ok_or_else(|| not_ready("program", Said::ProgramNotRunning))
    }

    /// A button of the running program, pressed: present in its next instant.
    pub fn press_button(&self, name: &str) -> Result<(), MotionError> {
        let control = self.running_program()?;
        if !control.buttons.iter().any(|b| b == name) {
            return Err(invalid("button", Said::NoSuchButton { name: name.into() }));
        }
        lock(&control.inputs).push(Signal::Button(name.into()));
        Ok(())
    }

    /// A signal from the platform (the phone on it, or the simulator standing in for it), for the running
    /// program's next instant. Returns whether a program was there to get it.
    pub fn platform_signal(&self, signal: Builtin) -> bool {
        match lock(&self.shown.control).as_ref() {
            Some(control) => {
                lock(&control.inputs).push(Signal::Builtin(signal));
                true
            }
            None => false,
        }
    }

    fn running_program(&self) -> Result<Arc<ProgramControl>, MotionError> {
        lock(&self.shown.control)
            .clone()
            .ok_or_else(|| not_ready("program", Said::ProgramNotRunning))
    }

    /// Every motion statement that can be checked before the program runs.
    pub(super) fn check_motions(&self, program: &CheckedProgram) -> Result<(), MotionError> {
        let design = self.handle.design();
        let positions = self.handle.positions();
        for (span, motion) in program.motions() {
            let in_line = |said: Said| {
                invalid(
                    "source",
                    Said::InLine {
                        line: span.start.line,
                        said: Box::new(said),
                    },
                )
            };
            match motion {
                Motion::MoveTo { target: [x, y, z] } => {
                    if let Err(refusal) = design.check(&Vec3::new(*x, *y, *z)) {
                        return Err(in_line(Said::WorkspaceRefused { refusal }));
                    }
                }
                Motion::Go { name } if !positions.iter().any(|p| &p.name == name) => {
                    return Err(in_line(Said::NoSavedPosition { name: name.clone() }));
                }
                Motion::Coil { coil, .. } if *coil >= self.handle.coil_count() => {
                    let names: Vec<_> = self.handle.coils().iter().map(|c| c.name.clone()).collect();
                    return Err(in_line(Said::NoCoil {
                        coil: cablebot_shared::coil_name(*coil).to_string(),
                        coils: names.join(", "),
                    }));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// A motion the program started and has not heard the end of: where its statement is and its control.
struct Current {
    span: Span,
    brakes: Arc<Brakes>,
}

async fn run(programs: Programs, lease: Arc<Lease>, control: Arc<ProgramControl>, program: CheckedProgram) {
    let handle = &programs.handle;
    // What other motions tell everyone: a won challenge round is the program's `challenge_done`.
    let mut events = handle.events();
    let (done, mut finished) = mpsc::unbounded_channel::<(MotionId, Outcome)>();
    let mut motions: HashMap<MotionId, Current> = HashMap::new();
    // Motions are carried out one after the other: a new one waits for the last to have braked.
    let mut last_task: Option<JoinHandle<()>> = None;
    let mut ticks = tokio::time::interval(TICK);
    ticks.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    let mut shown_active = Vec::new();
    let mut shown_variables = Vec::new();
    let end = match Machine::new(&program, DEFAULT_TICK_S) {
        Err(error) => ProgramEnd::new(
            ProgramCause::Refused,
            Said::Detail {
                text: error.to_string(),
            },
        ),
        Ok(mut machine) => loop {
            tokio::select! {
                biased;
                () = lease.stopped() => break ProgramEnd::new(ProgramCause::EmergencyStop, lease.stop_said()),
                _ = ticks.tick() => {}
            }
            if control.brakes.killed() {
                break ProgramEnd::new(ProgramCause::Aborted, Said::Aborted);
            }
            let mut signals = std::mem::take(&mut *lock(&control.inputs));
            loop {
                match events.try_recv() {
                    Ok(MotionEvent::ChallengeEnded { result }) if result.success => {
                        signals.push(Signal::Builtin(Builtin::ChallengeDone))
                    }
                    Ok(_) | Err(broadcast::error::TryRecvError::Lagged(_)) => {}
                    Err(_) => break,
                }
            }
            // Paused: no instant passes, and what was signalled meanwhile is not heard (as in a `suspend`).
            if control.brakes.frozen() {
                continue;
            }
            let mut inputs = Inputs::signals(signals);
            let mut halted = None;
            while let Ok((id, outcome)) = finished.try_recv() {
                let current = motions.remove(&id);
                match outcome {
                    Outcome::Arrived => inputs.arrived.push(id),
                    Outcome::Killed => {}
                    Outcome::Halted(cause, said) => {
                        // Line and column: a move built from expressions is checked only when it starts.
                        let at = current.map_or(Span::default(), |c| c.span).start;
                        halted = Some(ProgramEnd::new(
                            cause,
                            Said::AtColumn {
                                line: at.line,
                                column: at.column,
                                said: Box::new(said),
                            },
                        ));
                    }
                }
            }
            if let Some(end) = halted {
                break end;
            }
            let reaction = machine.react(&inputs);
            for command in reaction.commands {
                match command {
                    Command::Brake { id } => {
                        if let Some(current) = motions.get(&id) {
                            current.brakes.kill();
                        }
                    }
                    Command::Pause { id } => {
                        if let Some(current) = motions.get(&id) {
                            current.brakes.freeze(true);
                        }
                    }
                    Command::Resume { id } => {
                        if let Some(current) = motions.get(&id) {
                            current.brakes.freeze(false);
                        }
                    }
                    Command::Start { id, motion, span, .. } => {
                        let brakes = Arc::new(Brakes::under(control.brakes.clone()));
                        let task = tokio::spawn(carry_out(
                            handle.clone(),
                            lease.clone(),
                            motion,
                            brakes.clone(),
                            last_task.take(),
                            done.clone(),
                            id,
                        ));
                        last_task = Some(task);
                        motions.insert(id, Current { span, brakes });
                    }
                }
            }
            let present: Vec<Signal> = reaction
                .present
                .into_iter()
                .filter(|s| *s != Signal::Builtin(Builtin::Tick))
                .collect();
            // Variables are shown when they change; values come with their signals.
            if !present.is_empty() || reaction.active != shown_active || reaction.variables != shown_variables {
                shown_active = reaction.active.clone();
                shown_variables = reaction.variables.clone();
                handle.publish(MotionEvent::ProgramInstant(ProgramInstant {
                    instant: reaction.instant,
                    present,
                    active: reaction.active.clone(),
                    values: reaction.values,
                    variables: reaction.variables,
                }));
            }
            if let Some(run) = lock(&programs.shown.run).as_mut() {
                run.instant = reaction.instant;
                run.active = reaction.active;
            }
            if reaction.ended {
                break match reaction.error {
                    Some(error) => ProgramEnd::new(ProgramCause::Refused, Said::ProgramError { error }),
                    None => ProgramEnd::new(ProgramCause::Finished, Said::ProgramFinished),
                };
            }
        },
    };
    // Whatever ended the program, no motion of it goes on: brake them and wait until the robot is still.
    for current in motions.values() {
        current.brakes.kill();
    }
    if let Some(task) = last_task {
        let _ = task.await;
    }
    *lock(&programs.shown.control) = None;
    let outcome = match end.cause {
        ProgramCause::Finished => Ok(()),
        ProgramCause::EmergencyStop => Err(Halt::Emergency),
        _ => Err(Halt::Other(end.said.clone())),
    };
    // The lock first: a client that reads "not running" may move at once.
    lease.finish(outcome);
    if let Some(run) = lock(&programs.shown.run).as_mut() {
        run.running = false;
        run.paused = false;
        run.active.clear();
        run.ended = Some(end);
    }
    handle.publish_state();
}

/// Carries out one motion after the previous one has come to rest, and reports how it ended.
async fn carry_out(
    handle: MotionHandle,
    lease: Arc<Lease>,
    motion: Motion,
    brakes: Arc<Brakes>,
    previous: Option<JoinHandle<()>>,
    done: mpsc::UnboundedSender<(MotionId, Outcome)>,
    id: MotionId,
) {
    if let Some(previous) = previous {
        let _ = previous.await;
    }
    let outcome = match &motion {
        Motion::Coil { coil, turns } => turn_coil(&lease, *coil, *turns, &brakes).await,
        line => {
            let target = |from| line_target(&handle, line, from);
            match lease.follow_line(&brakes, target).await {
                Followed::Arrived => Outcome::Arrived,
                Followed::Killed | Followed::Emergency => Outcome::Killed,
                Followed::NoPosition(said) | Followed::Fault(said) => Outcome::Halted(ProgramCause::CoilFault, said),
                Followed::NoTarget(said) => Outcome::Halted(ProgramCause::Invalid, said),
                Followed::Refused(cause, said) => Outcome::Halted(cause, said),
            }
        }
    };
    let _ = done.send((id, outcome));
}

fn line_target(handle: &MotionHandle, motion: &Motion, from: Vec3) -> Result<Vec3, Said> {
    match motion {
        Motion::MoveTo { target: [x, y, z] } => Ok(Vec3::new(*x, *y, *z)),
        Motion::MoveBy { delta: [x, y, z] } => Ok(from + Vec3::new(*x, *y, *z)),
        Motion::Go { name } => handle.saved_point(name),
        Motion::Coil { .. } => Ok(from),
    }
}

/// One coil turned by itself to a fixed count; stopped while frozen and sent on again to the same count.
async fn turn_coil(lease: &Lease, index: usize, turns: f64, brakes: &Brakes) -> Outcome {
    let mut stops = lease.stops();
    let coil = lease.coil(index);
    let status = coil.drive.status();
    if !status.attached || status.error.is_some() {
        return Outcome::Halted(
            ProgramCause::CoilFault,
            Said::CoilFault {
                coil: coil.name.clone(),
                fault: crate::drive::status_fault(status.error.as_deref()),
            },
        );
    }
    let target = status.position + coil.counts_for_turns(turns);
    let fault = |error| {
        Outcome::Halted(
            ProgramCause::CoilFault,
            Said::CoilFault {
                coil: coil.name.clone(),
                fault: crate::drive::fault_of(&error),
            },
        )
    };
    loop {
        if !brakes.until_free(&mut stops).await {
            return Outcome::Killed;
        }
        if let Err(error) = lease.turn_coil_to(index, target).await {
            return fault(error);
        }
        loop {
            tokio::select! {
                biased;
                _ = stops.changed() => return Outcome::Killed,
                () = tokio::time::sleep(POLL) => {}
            }
            let status = coil.drive.status();
            if !status.attached || status.error.is_some() {
                return Outcome::Halted(
                    ProgramCause::CoilFault,
                    Said::CoilFault {
                        coil: coil.name.clone(),
                        fault: crate::drive::status_fault(status.error.as_deref()),
                    },
                );
            }
            if !status.moving && (status.position - target).abs() < 1.0 {
                return Outcome::Arrived;
            }
            if matches!(brakes.verdict(), Verdict::Brake) {
                if let Err(error) = coil.drive.stop().await {
                    return fault(error);
                }
                lease.settle().await;
                break;
            }
        }
    }
}
