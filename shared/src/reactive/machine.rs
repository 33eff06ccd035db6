//! The host's side of a running program: one [`Machine::react`] per instant (one tick of the motion
//! service), inputs in, signals, motion commands and active lines out.
//!
//! The machine never reads a clock: durations are counted in instants of the tick length it was built with.
//! Within an instant every statement sees the same signals. An emitted name's presence is found by
//! iteration: react assuming a set of names present, compare with what was emitted, retry with that, until
//! the two agree. For a program the checker accepted (no causality cycle) this converges to the one
//! consistent answer in at most one round per emitted name, whatever the order of the `par` branches.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use super::ast::{Program, Signal, Span};
use super::check::CheckedProgram;
use super::command::{Command, MotionId};
use super::lang::Builtin;
use super::step::{active_seq, Instant, Outcome, St, TICK};

/// The motion service's tick, seconds: the default instant length.
pub const DEFAULT_TICK_S: f64 = 0.02;

/// The signals the host gives for one instant.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Input signals present (`stopped`, `fault`, `bump`, `button red`, …). `tick` is always present and
    /// need not be listed; `arrived` is present when `arrived` lists a motion; names the program emits are
    /// ignored here (only the program emits them).
    #[serde(default)]
    pub signals: Vec<Signal>,
    /// The motions that reached their end since the last instant.
    #[serde(default)]
    pub arrived: Vec<MotionId>,
}

impl Inputs {
    /// No signal but `tick`.
    pub fn none() -> Self {
        Inputs::default()
    }

    /// These input signals.
    pub fn signals(signals: impl IntoIterator<Item = Signal>) -> Self {
        Inputs {
            signals: signals.into_iter().collect(),
            arrived: Vec::new(),
        }
    }

    /// One motion arrived.
    pub fn arrived(id: MotionId) -> Self {
        Inputs {
            signals: Vec::new(),
            arrived: vec![id],
        }
    }
}

/// Why a reaction failed at run time (the checker refuses every program that could).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, thiserror::Error)]
#[serde(rename_all = "snake_case")]
pub enum RuntimeError {
    /// The instant's signals did not settle: the program ended and its motions were braked.
    #[error("the signals of this instant did not settle (a causality cycle)")]
    NotConstructive,
}

/// What happened in one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reaction {
    /// The instant's number, from 0.
    pub instant: u64,
    /// Every signal present: inputs, `tick`, `arrived`, and the names emitted. Sorted.
    pub present: Vec<Signal>,
    /// What the host must do now.
    pub commands: Vec<Command>,
    /// The statements the program is paused in after this instant (motions, waits, awaits), in source order.
    pub active: Vec<Span>,
    /// The program has ended (now or before).
    pub ended: bool,
    /// Set when the reaction failed; the program has then ended.
    pub error: Option<RuntimeError>,
}

/// Bad host parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MachineError {
    /// The tick length must be a positive, finite number of seconds.
    #[error("tick_s must be a positive number of seconds (got {0})")]
    Tick(f64),
}

#[derive(Debug, Clone)]
enum Phase {
    NotStarted,
    Running(St),
    Ended,
}

/// A running program.
#[derive(Debug, Clone)]
pub struct Machine {
    program: Program,
    tick_s: f64,
    phase: Phase,
    next_id: u32,
    finished: BTreeSet<MotionId>,
    instant: u64,
    rounds: usize,
    reverse_par: bool,
}

impl Machine {
    /// A machine for `program`, counting durations in instants of `tick_s` seconds (the host's tick,
    /// [`DEFAULT_TICK_S`]). The program starts at the first [`react`](Machine::react).
    pub fn new(program: &CheckedProgram, tick_s: f64) -> Result<Self, MachineError> {
        if !(tick_s.is_finite() && tick_s > 0.0) {
            return Err(MachineError::Tick(tick_s));
        }
        Ok(Machine {
            program: program.program().clone(),
            tick_s,
            phase: Phase::NotStarted,
            next_id: 0,
            finished: BTreeSet::new(),
            instant: 0,
            rounds: program.emitted().len() + 2,
            reverse_par: false,
        })
    }

    /// The same machine, evaluating `par` branches last to first (for tests: nothing may change).
    #[cfg(test)]
    pub(crate) fn reversed(mut self) -> Self {
        self.reverse_par = true;
        self
    }

    /// True once the program has ended (or was killed).
    pub fn ended(&self) -> bool {
        matches!(self.phase, Phase::Ended)
    }

    /// The number the next instant will have.
    pub fn instant(&self) -> u64 {
        self.instant
    }

    /// The motions started and not arrived, braked or killed, with whether each is paused. (A motion that
    /// arrived while a `suspend` froze its statement is not running: the statement takes note when it thaws.)
    pub fn running_motions(&self) -> Vec<(MotionId, bool)> {
        let mut out = Vec::new();
        if let Phase::Running(st) = &self.phase {
            st.motions(&mut out);
        }
        out.retain(|(id, _)| !self.finished.contains(id));
        out
    }

    /// Ends the program from outside (the page's Abort, the emergency stop): the commands brake every
    /// running motion.
    pub fn kill(&mut self) -> Vec<Command> {
        let commands = self
            .running_motions()
            .into_iter()
            .map(|(id, _)| Command::Brake { id })
            .collect();
        self.phase = Phase::Ended;
        commands
    }

    /// One instant.
    pub fn react(&mut self, inputs: &Inputs) -> Reaction {
        let instant = self.instant;
        self.instant += 1;
        let mut present: BTreeSet<Signal> = inputs.signals.iter().filter(|s| s.is_input()).cloned().collect();
        present.insert(TICK);
        if !inputs.arrived.is_empty() {
            present.insert(Signal::Builtin(Builtin::Arrived));
        }
        let state = match &self.phase {
            Phase::Ended => return Reaction::ended(instant, present),
            Phase::NotStarted => None,
            Phase::Running(st) => Some(st.clone()),
        };
        let mut finished = self.finished.clone();
        finished.extend(inputs.arrived.iter().copied());

        let mut assumed = BTreeSet::new();
        for _ in 0..self.rounds {
            let mut now = Instant {
                inputs: &present,
                assumed: &assumed,
                emitted: BTreeSet::new(),
                commands: Vec::new(),
                finished: finished.clone(),
                next_id: self.next_id,
                tick_s: self.tick_s,
                reverse_par: self.reverse_par,
                traps: Vec::new(),
            };
            let outcome = match state.clone() {
                None => now.start_seq(&self.program.body, 0),
                Some(st) => now.resume_seq(&self.program.body, st),
            };
            if now.emitted != assumed {
                assumed = now.emitted;
                continue;
            }
            let Instant {
                emitted,
                mut commands,
                finished,
                next_id,
                ..
            } = now;
            self.next_id = next_id;
            commands.sort_by_key(Command::order);
            let mut active = Vec::new();
            self.phase = match outcome {
                // An exit always has its trap (the checker refuses one without).
                Outcome::Done | Outcome::Exit(_) => Phase::Ended,
                Outcome::Paused(st) => {
                    active_seq(&self.program.body, &st, &mut active);
                    Phase::Running(st)
                }
            };
            active.sort();
            // Keep only the arrivals of motions the state still holds (a frozen statement will take note).
            let mut held = Vec::new();
            if let Phase::Running(st) = &self.phase {
                st.motions(&mut held);
            }
            self.finished = finished
                .into_iter()
                .filter(|id| held.iter().any(|(h, _)| h == id))
                .collect();
            present.extend(emitted.into_iter().map(Signal::Emitted));
            return Reaction {
                instant,
                present: present.into_iter().collect(),
                commands,
                active,
                ended: self.ended(),
                error: None,
            };
        }
        let commands = self.kill();
        Reaction {
            instant,
            present: present.into_iter().collect(),
            commands,
            active: Vec::new(),
            ended: true,
            error: Some(RuntimeError::NotConstructive),
        }
    }
}

impl Reaction {
    fn ended(instant: u64, present: BTreeSet<Signal>) -> Self {
        Reaction {
            instant,
            present: present.into_iter().collect(),
            commands: vec![],
            active: vec![],
            ended: true,
            error: None,
        }
    }
}
