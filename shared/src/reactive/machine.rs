//! The host's side of a running program: one [`Machine::react`] per instant (one tick of the motion
//! service), inputs in, signals, motion commands and active lines out.
//!
//! The machine never reads a clock: durations are counted in instants of the tick length it was built with.
//! Within an instant every statement sees the same signals. An emitted name's presence is found by
//! iteration: react assuming a set of names present, compare with what was emitted, retry with that, until
//! the two agree. For a program the checker accepted (no causality cycle) this converges to the one
//! consistent answer in at most one round per emitted name, whatever the order of the `par` branches.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::ast::{Program, Signal, Span};
use super::check::CheckedProgram;
use super::command::{Command, MotionId};
use super::lang::Builtin;
pub use super::runtime_error::RuntimeError;
use super::step::{active_seq, Emissions, Instant, Memory, Outcome, St, TICK};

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

/// A signal that carried a value in an instant (`emit height(0.8)`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignalValue {
    /// The signal's name (a local signal's too).
    pub name: String,
    /// Its value in that instant.
    pub value: f64,
}

/// A variable's value at the end of an instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariableValue {
    /// The variable's name.
    pub name: String,
    /// Its value.
    pub value: f64,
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
    /// The values the signals emitted with one carried in this instant (`emit height(0.8)`), by name.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<SignalValue>,
    /// The variables' values at the end of the instant (and the last ones of variables whose block ended in it),
    /// by name.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variables: Vec<VariableValue>,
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
    /// Shared by clones, and never moved: a local signal's declaration is told apart by its address in it.
    program: Arc<Program>,
    tick_s: f64,
    phase: Phase,
    next_id: u32,
    finished: BTreeSet<MotionId>,
    instant: u64,
    rounds: usize,
    reverse_par: bool,
    /// The values and signals of the earlier instants (`?S`, `pre`).
    memory: Memory,
    /// How many times each local signal declaration has started.
    incarnations: BTreeMap<usize, u32>,
}

impl Machine {
    /// A machine for `program`, counting durations in instants of `tick_s` seconds (the host's tick,
    /// [`DEFAULT_TICK_S`]). The program starts at the first [`react`](Machine::react).
    pub fn new(program: &CheckedProgram, tick_s: f64) -> Result<Self, MachineError> {
        if !(tick_s.is_finite() && tick_s > 0.0) {
            return Err(MachineError::Tick(tick_s));
        }
        Ok(Machine {
            program: Arc::new(program.program().clone()),
            tick_s,
            phase: Phase::NotStarted,
            next_id: 0,
            finished: BTreeSet::new(),
            instant: 0,
            // One round per signal along the longest chain of signals that wait for each other, and a local
            // signal may meet its next incarnation in one instant: twice the names, and some.
            rounds: 2 * program.emitted().len() + 3,
            reverse_par: false,
            memory: Memory::default(),
            incarnations: BTreeMap::new(),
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
        let mut arrived = self.finished.clone();
        arrived.extend(inputs.arrived.iter().copied());

        let mut assumed = Emissions::default();
        let program = Arc::clone(&self.program);
        for _ in 0..self.rounds {
            let mut now = Instant {
                inputs: &present,
                assumed: &assumed,
                memory: &self.memory,
                emitted: Emissions::default(),
                commands: Vec::new(),
                finished: arrived.clone(),
                next_id: self.next_id,
                tick_s: self.tick_s,
                reverse_par: self.reverse_par,
                traps: Vec::new(),
                scopes: Vec::new(),
                frames: Vec::new(),
                incarnations: self.incarnations.clone(),
                errors: Vec::new(),
                ended_vars: Vec::new(),
            };
            let outcome = match state.clone() {
                None => now.start_seq(&program.body, 0),
                Some(st) => now.resume_seq(&program.body, st),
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
                incarnations,
                errors,
                ended_vars,
                ..
            } = now;
            let emitted_names = emitted.present.iter().map(|k| Signal::Emitted(k.name().to_string()));
            // The first error in the source ends the program (the same whatever the order of the branches).
            if let Some(error) = errors.into_iter().min_by_key(|e| (e.span(), e.clone())) {
                let mut present = present;
                present.extend(emitted_names);
                // A motion that arrived in this instant is not braked (even one a statement took note of before
                // the error: the state killed is the one before the instant).
                self.finished = arrived;
                let commands = self.kill();
                return Reaction {
                    instant,
                    present: present.into_iter().collect(),
                    commands,
                    active: Vec::new(),
                    ended: true,
                    error: Some(error),
                    values: Vec::new(),
                    variables: Vec::new(),
                };
            }
            self.next_id = next_id;
            self.incarnations = incarnations;
            commands.sort_by_key(Command::order);
            let mut active = Vec::new();
            self.phase = match outcome {
                // An exit always has its trap (the checker refuses one without).
                Outcome::Done | Outcome::Exit(_) => Phase::Ended,
                Outcome::Paused(st) => {
                    active_seq(&program.body, &st, &mut active);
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
            let (values, variables) = self.remember(&present, &emitted, ended_vars);
            present.extend(emitted_names);
            return Reaction {
                instant,
                present: present.into_iter().collect(),
                commands,
                active,
                ended: self.ended(),
                error: None,
                values,
                variables,
            };
        }
        self.finished = arrived;
        let commands = self.kill();
        Reaction {
            instant,
            present: present.into_iter().collect(),
            commands,
            active: Vec::new(),
            ended: true,
            error: Some(RuntimeError::NotConstructive),
            values: Vec::new(),
            variables: Vec::new(),
        }
    }

    /// Keeps what the next instants read of this one (its signals for `pre`, the values for `?S`), forgets the
    /// local signals that ended, and gives the instant's values and variables for the chronogram.
    fn remember(
        &mut self,
        inputs: &BTreeSet<Signal>,
        emitted: &Emissions,
        ended_vars: Vec<super::step::VarSlot>,
    ) -> (Vec<SignalValue>, Vec<VariableValue>) {
        let mut alive = BTreeSet::new();
        let mut vars = Vec::new();
        if let Phase::Running(st) = &self.phase {
            st.locals(&mut alive);
            st.variables(&mut vars);
        }
        let memory = &mut self.memory;
        for (key, (value, _)) in &emitted.values {
            memory.values.insert(key.clone(), *value);
        }
        memory
            .values
            .retain(|key, _| matches!(key, super::step::Key::Global(_)) || alive.contains(key));
        memory.pre_present = emitted.present.clone();
        memory.pre_inputs = inputs.clone();

        let mut values: Vec<SignalValue> = emitted
            .values
            .iter()
            .map(|(key, (value, _))| SignalValue {
                name: key.name().to_string(),
                value: *value,
            })
            .collect();
        values.sort_by(|a, b| a.name.cmp(&b.name).then(a.value.total_cmp(&b.value)));
        values.dedup();
        let mut variables: Vec<VariableValue> = vars
            .into_iter()
            .chain(ended_vars.iter())
            .map(|v| VariableValue {
                name: v.name.clone(),
                value: v.value,
            })
            .collect();
        variables.sort_by(|a, b| a.name.cmp(&b.name).then(a.value.total_cmp(&b.value)));
        variables.dedup();
        (values, variables)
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
            values: vec![],
            variables: vec![],
        }
    }
}
