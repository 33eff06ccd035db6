//! One reaction of one statement, as Berry defines the constructs: how a statement starts, how it goes on
//! from where it paused, and what killing or freezing it tells the host.
//!
//! The state of a paused program is a tree that mirrors the syntax tree ([`St`]); a reaction reads the
//! signals of the instant from [`Instant`] and never looks at the clock.

use std::collections::{BTreeMap, BTreeSet};

use super::ast::{Cond, CondKind, Count, Expr, Motion, Pos, Signal, SignalRef, Span, Stmt, StmtKind};
use super::command::{Command, MotionId};
use super::expr::{compare, eval, same_number, Env};
use super::lang::Builtin;
use super::limits::MAX_COORD_M;
use super::runtime_error::RuntimeError;

/// A signal the program emits, as the machine tells them apart: a name of the program's, or one incarnation of
/// a local signal — its declaration (the statement's address in the machine's program, which never moves) and
/// which start of that declaration it is. A local signal started again (a loop's next round) is another key:
/// absent, with no value, whatever the last round did, even in the instant the two rounds meet.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Key {
    Global(String),
    Local { name: String, decl: usize, round: u32 },
}

impl Key {
    pub(crate) fn name(&self) -> &str {
        match self {
            Key::Global(name) | Key::Local { name, .. } => name,
        }
    }
}

/// What the program emitted in one instant (or is assumed to have emitted).
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Emissions {
    pub present: BTreeSet<Key>,
    /// The values emitted, each with the `emit` that gave it. Of two different values the one written first
    /// is kept (and it is an error), so that the order of the `par` branches never shows.
    pub values: BTreeMap<Key, (f64, Span)>,
}

/// What an instant knows of the earlier ones.
#[derive(Debug, Clone, Default)]
pub(crate) struct Memory {
    /// The last value each signal carried, up to the end of the previous instant (`pre(?S)`; `?S` when S is
    /// not emitted now).
    pub values: BTreeMap<Key, f64>,
    /// The program's signals present in the previous instant (`pre(S)`).
    pub pre_present: BTreeSet<Key>,
    /// The host's signals present in the previous instant.
    pub pre_inputs: BTreeSet<Signal>,
}

/// A variable: its name, where its `var` is, and its value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct VarSlot {
    pub name: String,
    pub at: Pos,
    pub value: f64,
}

/// Where a paused statement is.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum St {
    /// A motion the host runs; `paused` once an enclosing `suspend` froze it.
    Motion {
        id: MotionId,
        paused: bool,
    },
    /// Instants left.
    Wait {
        left: u32,
    },
    /// A statement list paused at `index`, with the variables its `var`s declared so far.
    Seq {
        index: usize,
        child: Box<St>,
        vars: Vec<VarSlot>,
    },
    /// `done` iterations finished, the next one is in `child`.
    Repeat {
        done: u32,
        child: Box<St>,
    },
    Loop {
        child: Box<St>,
    },
    /// One entry per branch; `None` once the branch ended.
    Par {
        branches: Vec<Option<St>>,
    },
    /// Instants since the await started; `seen`: occurrences of its signal counted so far.
    Await {
        elapsed: u32,
        seen: u32,
    },
    /// The `else` block of a timed-out await.
    AwaitElse {
        child: Box<St>,
    },
    /// The body of an abort; `seen`: occurrences of its signal counted so far.
    Abort {
        body: Box<St>,
        seen: u32,
    },
    /// The `then` block, after the abort fired.
    AbortHandler {
        child: Box<St>,
    },
    /// The body (`None`: an `immediate` suspend froze it before it started).
    Suspend {
        child: Option<Box<St>>,
    },
    /// The current body of an `every` or a `loop … each` (`None`: waiting for the signal); `seen`: occurrences
    /// counted since the round started.
    Every {
        body: Option<Box<St>>,
        seen: u32,
    },
    /// The body of a local signal, one incarnation of it.
    Local {
        key: Key,
        child: Box<St>,
    },
    /// The branch a `present` (or an `if`) took.
    Present {
        then: bool,
        child: Box<St>,
    },
    /// A `pause`, to end in the next instant.
    Pause,
    /// A `sustain`, emitting in every instant.
    Sustain,
    /// The body of a trap.
    Trap {
        child: Box<St>,
    },
    /// A loop whose body ended at once (the checker refuses these; halting is the safe reading).
    Halted,
}

/// A statement either ends in this instant, pauses until a later one, or exits a trap (Esterel's
/// completion codes 0, 1 and 2+).
pub(crate) enum Outcome {
    Done,
    Paused(St),
    /// `exit T`: the trap T at this depth among the enclosing traps (0 = outermost). Of two exits in one
    /// instant, the outermost wins.
    Exit(usize),
}

impl Outcome {
    fn map(self, wrap: impl FnOnce(St) -> St) -> Outcome {
        match self {
            Outcome::Paused(st) => Outcome::Paused(wrap(st)),
            other => other,
        }
    }
}

/// What one reaction sees and produces.
pub(crate) struct Instant<'a> {
    /// The host's signals this instant (with `tick`, and `arrived` if a motion arrived).
    pub inputs: &'a BTreeSet<Signal>,
    /// The signals (and values) assumed emitted this instant (the machine iterates until it equals `emitted`).
    pub assumed: &'a Emissions,
    /// The earlier instants' values and signals.
    pub memory: &'a Memory,
    pub emitted: Emissions,
    pub commands: Vec<Command>,
    /// Motions the host reported arrived and no statement has taken note of yet.
    pub finished: BTreeSet<MotionId>,
    pub next_id: u32,
    pub tick_s: f64,
    /// Evaluates `par` branches last to first (tests: the order must not matter).
    pub reverse_par: bool,
    /// The names of the traps around the statement reacting, outermost first.
    pub traps: Vec<String>,
    /// The local signals around the statement reacting, outermost first.
    pub scopes: Vec<(String, Key)>,
    /// The variables in scope: one frame per statement list around the statement reacting, outermost first.
    pub frames: Vec<Vec<VarSlot>>,
    /// How many times each local signal declaration has started (its incarnations).
    pub incarnations: BTreeMap<usize, u32>,
    /// What went wrong in this reaction (it counts only if the instant settles on it).
    pub errors: Vec<RuntimeError>,
    /// The variables of the statement lists that ended in this instant, with their last values.
    pub ended_vars: Vec<VarSlot>,
}

impl Env for Instant<'_> {
    fn var(&self, name: &str) -> Option<f64> {
        self.frames
            .iter()
            .rev()
            .flat_map(|f| f.iter().rev())
            .find(|v| v.name == name)
            .map(|v| v.value)
    }

    fn value(&self, name: &str) -> Option<f64> {
        let key = self.key(name);
        self.assumed
            .values
            .get(&key)
            .map(|(v, _)| *v)
            .or_else(|| self.memory.values.get(&key).copied())
    }

    fn pre_value(&self, name: &str) -> Option<f64> {
        self.memory.values.get(&self.key(name)).copied()
    }
}

/// Instants a duration lasts: at least one, rounded up (with slack for 2 s / 0.02 s = 100.000…01).
pub(crate) fn instants(seconds: f64, tick_s: f64) -> u32 {
    let n = (seconds / tick_s - 1e-9).ceil();
    if n >= f64::from(u32::MAX) {
        u32::MAX
    } else {
        (n as u32).max(1)
    }
}

impl Instant<'_> {
    /// The signal a name of the program means here: the innermost local signal of that name, else the
    /// program's own.
    fn key(&self, name: &str) -> Key {
        self.scopes
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map_or_else(|| Key::Global(name.to_string()), |(_, key)| key.clone())
    }

    fn present(&self, signal: &SignalRef) -> bool {
        match &signal.signal {
            Signal::Emitted(name) => self.assumed.present.contains(&self.key(name)),
            other => self.inputs.contains(other),
        }
    }

    /// `pre(S)`: present in the previous instant (this incarnation, for a local signal).
    fn was_present(&self, signal: &SignalRef) -> bool {
        match &signal.signal {
            Signal::Emitted(name) => self.memory.pre_present.contains(&self.key(name)),
            other => self.memory.pre_inputs.contains(other),
        }
    }

    fn emit(&mut self, name: &str) {
        let key = self.key(name);
        self.emitted.present.insert(key);
    }

    fn emit_value(&mut self, name: &str, value: f64, at: Span) {
        let key = self.key(name);
        self.emitted.present.insert(key.clone());
        match self.emitted.values.get_mut(&key) {
            None => {
                self.emitted.values.insert(key, (value, at));
            }
            Some((old, old_at)) => {
                if !same_number(*old, value) {
                    self.errors.push(RuntimeError::ValueConflict {
                        signal: name.to_string(),
                        at: at.min(*old_at),
                    });
                }
                // The same whatever the order of the emits: the first in the source (then the smaller value).
                if (at, value.to_bits()) < (*old_at, old.to_bits()) {
                    *old = value;
                    *old_at = at;
                }
            }
        }
    }

    /// Computes `e`; an error is noted (it ends the program if the instant settles on it) and counts as 0.
    fn number(&mut self, e: &Expr) -> f64 {
        match eval(e, &*self) {
            Ok(v) => v,
            Err(error) => {
                self.errors.push(error);
                0.0
            }
        }
    }

    fn holds(&mut self, cond: &Cond) -> bool {
        match &cond.kind {
            CondKind::Compare { op, left, right } => {
                let (a, b) = (self.number(left), self.number(right));
                compare(*op, a, b)
            }
            CondKind::Pre { signal } => self.was_present(signal),
        }
    }

    fn start_motion(&mut self, motion: Motion, stmt: &Stmt) -> Outcome {
        let id = MotionId(self.next_id);
        self.next_id += 1;
        self.commands.push(Command::Start {
            id,
            motion,
            line: stmt.span.start.line,
            span: stmt.span,
        });
        Outcome::Paused(St::Motion { id, paused: false })
    }

    /// The branch a `present` or an `if` took, started.
    fn branch_start(&mut self, then: bool, then_body: &[Stmt], otherwise: Option<&[Stmt]>) -> Outcome {
        match if then { Some(then_body) } else { otherwise } {
            None => Outcome::Done,
            Some(b) => self.start_seq(b, 0).map(|c| St::Present {
                then,
                child: Box::new(c),
            }),
        }
    }

    fn branch_resume(&mut self, then: bool, then_body: &[Stmt], otherwise: Option<&[Stmt]>, child: St) -> Outcome {
        let branch = if then { then_body } else { otherwise.unwrap_or_default() };
        self.resume_seq(branch, child).map(|c| St::Present {
            then,
            child: Box::new(c),
        })
    }

    /// The body of a local signal, with the signal in scope.
    fn local(&mut self, name: &str, key: Key, react: impl FnOnce(&mut Self) -> Outcome) -> Outcome {
        self.scopes.push((name.to_string(), key.clone()));
        let outcome = react(self);
        self.scopes.pop();
        outcome.map(|c| St::Local {
            key,
            child: Box::new(c),
        })
    }

    /// Counts an occurrence of `signal` if it is present; true when it is the one the test waits for.
    fn occurs(&self, signal: &SignalRef, seen: &mut u32) -> bool {
        if !self.present(signal) {
            return false;
        }
        *seen = seen.saturating_add(1);
        let needed = match signal.count {
            None => 1,
            Some(Count::Times(n)) => n,
            Some(Count::Seconds(seconds)) => instants(seconds, self.tick_s),
        };
        *seen >= needed
    }

    fn order(&self, n: usize) -> Vec<usize> {
        if self.reverse_par {
            (0..n).rev().collect()
        } else {
            (0..n).collect()
        }
    }

    /// Starts a statement list (a block, a body, a branch): its variables are fresh.
    pub(crate) fn start_seq(&mut self, body: &[Stmt], from: usize) -> Outcome {
        self.frames.push(Vec::new());
        let outcome = self.seq_from(body, from);
        self.close_frame(outcome)
    }

    pub(crate) fn resume_seq(&mut self, body: &[Stmt], st: St) -> Outcome {
        let St::Seq { index, child, vars } = st else {
            return Outcome::Done;
        };
        let Some(stmt) = body.get(index) else {
            return Outcome::Done;
        };
        self.frames.push(vars);
        let outcome = match self.resume(stmt, *child) {
            Outcome::Done => self.seq_from(body, index + 1),
            other => other.map(|st| St::Seq {
                index,
                child: Box::new(st),
                vars: Vec::new(),
            }),
        };
        self.close_frame(outcome)
    }

    /// The statements of a list from `from` on, in the list's frame (on top of `frames`).
    fn seq_from(&mut self, body: &[Stmt], from: usize) -> Outcome {
        for (index, stmt) in body.iter().enumerate().skip(from) {
            match self.start(stmt) {
                Outcome::Done => {}
                Outcome::Paused(st) => {
                    return Outcome::Paused(St::Seq {
                        index,
                        child: Box::new(st),
                        vars: Vec::new(),
                    })
                }
                exit => return exit,
            }
        }
        Outcome::Done
    }

    /// The list has reacted: its frame stays in its state if it paused; if it ended, its variables end too.
    fn close_frame(&mut self, outcome: Outcome) -> Outcome {
        let vars = self.frames.pop().unwrap_or_default();
        match outcome {
            Outcome::Paused(St::Seq { index, child, .. }) => Outcome::Paused(St::Seq { index, child, vars }),
            other => {
                self.ended_vars.extend(vars);
                other
            }
        }
    }

    fn start(&mut self, stmt: &Stmt) -> Outcome {
        match &stmt.kind {
            StmtKind::Motion { motion } => self.start_motion(motion.clone(), stmt),
            StmtKind::ComputedMove { relative, point } => {
                let errors = self.errors.len();
                let mut xyz = [0.0; 3];
                for (v, e) in xyz.iter_mut().zip(point) {
                    *v = self.number(e);
                    if self.errors.len() == errors && v.abs() > MAX_COORD_M {
                        self.errors.push(RuntimeError::CoordinateTooLarge { at: e.span });
                    }
                }
                if self.errors.len() > errors {
                    // The program ends in this instant (if it settles so): the move is never started.
                    return Outcome::Done;
                }
                let motion = if *relative {
                    Motion::MoveBy { delta: xyz }
                } else {
                    Motion::MoveTo { target: xyz }
                };
                self.start_motion(motion, stmt)
            }
            StmtKind::Signal { name, body } => {
                let decl = std::ptr::from_ref(stmt) as usize;
                let round = self.incarnations.entry(decl).or_insert(0);
                *round = round.saturating_add(1);
                let key = Key::Local {
                    name: name.clone(),
                    decl,
                    round: *round,
                };
                self.local(name, key, |now| now.start_seq(body, 0))
            }
            StmtKind::EmitValue { name, value } => {
                let v = self.number(value);
                self.emit_value(name, v, stmt.span);
                Outcome::Done
            }
            StmtKind::Var { name, value } => {
                let value = self.number(value);
                let slot = VarSlot {
                    name: name.clone(),
                    at: stmt.span.start,
                    value,
                };
                match self.frames.last_mut() {
                    Some(frame) => frame.push(slot),
                    None => self.frames.push(vec![slot]),
                }
                Outcome::Done
            }
            StmtKind::Assign { name, value } => {
                let value = self.number(value);
                let slot = self
                    .frames
                    .iter_mut()
                    .rev()
                    .flat_map(|f| f.iter_mut().rev())
                    .find(|v| &v.name == name);
                match slot {
                    Some(slot) => slot.value = value,
                    None => self.errors.push(RuntimeError::UnknownVariable {
                        name: name.clone(),
                        at: stmt.span,
                    }),
                }
                Outcome::Done
            }
            StmtKind::If { cond, then, otherwise } => {
                let holds = self.holds(cond);
                self.branch_start(holds, then, otherwise.as_deref())
            }
            StmtKind::Wait { seconds } => Outcome::Paused(St::Wait {
                left: instants(*seconds, self.tick_s),
            }),
            StmtKind::Emit { name } => {
                self.emit(name);
                Outcome::Done
            }
            StmtKind::Block { body } => self.start_seq(body, 0),
            StmtKind::Repeat { count, body } => self.repeat_from(body, *count, 0),
            StmtKind::Loop { body } => self.loop_start(body),
            StmtKind::Par { branches } => {
                let mut states = vec![None; branches.len()];
                let mut exit = None;
                for k in self.order(branches.len()) {
                    let outcome = self.start_seq(&branches[k], 0);
                    states[k] = join(outcome, &mut exit);
                }
                self.par_outcome(states, exit)
            }
            StmtKind::Await { signal, .. } => {
                if signal.immediate && self.present(signal) {
                    Outcome::Done
                } else {
                    Outcome::Paused(St::Await { elapsed: 0, seen: 0 })
                }
            }
            StmtKind::Abort {
                body,
                signal,
                handler,
                weak,
            } => {
                let fired = signal.immediate && self.present(signal);
                if fired && !weak {
                    return self.handler_start(handler.as_deref());
                }
                let outcome = self.start_seq(body, 0);
                self.abort_after(outcome, fired, handler.as_deref(), 0)
            }
            StmtKind::Suspend { body, signal } => {
                if signal.immediate && self.present(signal) {
                    Outcome::Paused(St::Suspend { child: None })
                } else {
                    self.start_seq(body, 0).map(|c| St::Suspend {
                        child: Some(Box::new(c)),
                    })
                }
            }
            StmtKind::Every { signal, body } => {
                if signal.immediate && self.present(signal) {
                    self.every_body(body)
                } else {
                    Outcome::Paused(St::Every { body: None, seen: 0 })
                }
            }
            StmtKind::LoopEach { body, .. } => self.every_body(body),
            StmtKind::Present {
                signal,
                then,
                otherwise,
            } => {
                let present = self.present(signal);
                self.branch_start(present, then, otherwise.as_deref())
            }
            StmtKind::Pause => Outcome::Paused(St::Pause),
            StmtKind::Halt => Outcome::Paused(St::Halted),
            StmtKind::Sustain { name } => {
                self.emit(name);
                Outcome::Paused(St::Sustain)
            }
            StmtKind::Trap { name, body } => {
                let depth = self.traps.len();
                self.traps.push(name.clone());
                let outcome = self.start_seq(body, 0);
                self.traps.pop();
                trap_outcome(depth, outcome)
            }
            StmtKind::Exit { name } => match self.traps.iter().rposition(|t| t == name) {
                Some(depth) => Outcome::Exit(depth),
                // The checker refuses an exit outside its trap; ending is the safe reading.
                None => Outcome::Done,
            },
        }
    }

    /// An abort's body has reacted (`outcome`); `fired`: a weak abort's signal came in this instant, so what
    /// is left of the body is killed and the handler starts. The body ending (or exiting) in that instant
    /// wins over the abort.
    fn abort_after(&mut self, outcome: Outcome, fired: bool, handler: Option<&[Stmt]>, seen: u32) -> Outcome {
        match outcome {
            Outcome::Paused(st) if fired => {
                self.kill(&st);
                self.handler_start(handler)
            }
            other => other.map(|b| St::Abort {
                body: Box::new(b),
                seen,
            }),
        }
    }

    fn resume(&mut self, stmt: &Stmt, st: St) -> Outcome {
        match (&stmt.kind, st) {
            (_, St::Halted) => Outcome::Paused(St::Halted),
            (StmtKind::Motion { .. } | StmtKind::ComputedMove { .. }, St::Motion { id, paused }) => {
                if self.finished.remove(&id) {
                    Outcome::Done
                } else {
                    if paused {
                        self.commands.push(Command::Resume { id });
                    }
                    Outcome::Paused(St::Motion { id, paused: false })
                }
            }
            (StmtKind::Wait { .. }, St::Wait { left }) => {
                if left <= 1 {
                    Outcome::Done
                } else {
                    Outcome::Paused(St::Wait { left: left - 1 })
                }
            }
            (StmtKind::Block { body }, st) => self.resume_seq(body, st),
            (StmtKind::Repeat { count, body }, St::Repeat { done, child }) => match self.resume_seq(body, *child) {
                Outcome::Done => self.repeat_from(body, *count, done + 1),
                other => other.map(|c| St::Repeat {
                    done,
                    child: Box::new(c),
                }),
            },
            (StmtKind::Loop { body }, St::Loop { child }) => match self.resume_seq(body, *child) {
                Outcome::Done => self.loop_start(body),
                other => other.map(|c| St::Loop { child: Box::new(c) }),
            },
            (StmtKind::Par { branches }, St::Par { branches: mut states }) => {
                let mut exit = None;
                for k in self.order(branches.len()) {
                    if let Some(st) = states.get_mut(k).and_then(Option::take) {
                        let outcome = self.resume_seq(&branches[k], st);
                        states[k] = join(outcome, &mut exit);
                    }
                }
                self.par_outcome(states, exit)
            }
            (StmtKind::Await { signal, within }, St::Await { elapsed, mut seen }) => {
                let elapsed = elapsed.saturating_add(1);
                // The timeout is a strong abort of the await: it wins over the signal in its instant.
                if let Some(w) = within.as_ref().filter(|w| elapsed >= instants(w.seconds, self.tick_s)) {
                    match &w.handler {
                        None => Outcome::Done,
                        Some(h) => self.start_seq(h, 0).map(|c| St::AwaitElse { child: Box::new(c) }),
                    }
                } else if self.occurs(signal, &mut seen) {
                    Outcome::Done
                } else {
                    Outcome::Paused(St::Await { elapsed, seen })
                }
            }
            (StmtKind::Await { within, .. }, St::AwaitElse { child }) => {
                let handler = within.as_ref().and_then(|w| w.handler.as_deref()).unwrap_or_default();
                self.resume_seq(handler, *child)
                    .map(|c| St::AwaitElse { child: Box::new(c) })
            }
            (
                StmtKind::Abort {
                    body,
                    signal,
                    handler,
                    weak,
                },
                St::Abort { body: b, mut seen },
            ) => {
                let fired = self.occurs(signal, &mut seen);
                if fired && !weak {
                    // Strong: the body does not react in this instant at all.
                    self.kill(&b);
                    return self.handler_start(handler.as_deref());
                }
                let outcome = self.resume_seq(body, *b);
                self.abort_after(outcome, fired, handler.as_deref(), seen)
            }
            (StmtKind::Abort { handler, .. }, St::AbortHandler { child }) => {
                let handler = handler.as_deref().unwrap_or_default();
                self.resume_seq(handler, *child)
                    .map(|c| St::AbortHandler { child: Box::new(c) })
            }
            (StmtKind::Suspend { body, signal }, St::Suspend { child }) => {
                if self.present(signal) {
                    let mut child = child;
                    if let Some(c) = child.as_deref_mut() {
                        self.freeze(c);
                    }
                    Outcome::Paused(St::Suspend { child })
                } else {
                    let outcome = match child {
                        None => self.start_seq(body, 0),
                        Some(c) => self.resume_seq(body, *c),
                    };
                    outcome.map(|c| St::Suspend {
                        child: Some(Box::new(c)),
                    })
                }
            }
            (StmtKind::Every { signal, body }, St::Every { body: current, seen })
            | (StmtKind::LoopEach { signal, body }, St::Every { body: current, seen }) => {
                self.every_resume(signal, body, current, seen)
            }
            (
                StmtKind::Present {
                    then: then_body,
                    otherwise,
                    ..
                }
                | StmtKind::If {
                    then: then_body,
                    otherwise,
                    ..
                },
                St::Present { then, child },
            ) => self.branch_resume(then, then_body, otherwise.as_deref(), *child),
            (StmtKind::Signal { name, body }, St::Local { key, child }) => {
                self.local(name, key, |now| now.resume_seq(body, *child))
            }
            (StmtKind::Pause, St::Pause) => Outcome::Done,
            (StmtKind::Sustain { name }, St::Sustain) => {
                self.emit(name);
                Outcome::Paused(St::Sustain)
            }
            (StmtKind::Trap { name, body }, St::Trap { child }) => {
                let depth = self.traps.len();
                self.traps.push(name.clone());
                let outcome = self.resume_seq(body, *child);
                self.traps.pop();
                trap_outcome(depth, outcome)
            }
            // A state that does not belong to its statement cannot be built; ending is the safe reading.
            _ => Outcome::Done,
        }
    }

    fn repeat_from(&mut self, body: &[Stmt], count: u32, mut done: u32) -> Outcome {
        while done < count {
            match self.start_seq(body, 0) {
                Outcome::Done => done += 1,
                other => {
                    return other.map(|c| St::Repeat {
                        done,
                        child: Box::new(c),
                    })
                }
            }
        }
        Outcome::Done
    }

    fn loop_start(&mut self, body: &[Stmt]) -> Outcome {
        match self.start_seq(body, 0) {
            Outcome::Done => Outcome::Paused(St::Halted),
            other => other.map(|c| St::Loop { child: Box::new(c) }),
        }
    }

    /// A new round of an `every` or `loop … each` body, its count starting afresh.
    fn every_body(&mut self, body: &[Stmt]) -> Outcome {
        let outcome = self.start_seq(body, 0);
        every_state(outcome, 0)
    }

    fn every_resume(&mut self, signal: &SignalRef, body: &[Stmt], current: Option<Box<St>>, mut seen: u32) -> Outcome {
        if self.occurs(signal, &mut seen) {
            if let Some(b) = current {
                self.kill(&b);
            }
            return self.every_body(body);
        }
        match current {
            None => Outcome::Paused(St::Every { body: None, seen }),
            Some(b) => {
                let outcome = self.resume_seq(body, *b);
                every_state(outcome, seen)
            }
        }
    }

    /// A `par` after its branches reacted: an exit of one kills the others (after they reacted: Esterel's
    /// weak preemption).
    fn par_outcome(&mut self, states: Vec<Option<St>>, exit: Option<usize>) -> Outcome {
        if let Some(depth) = exit {
            for st in states.iter().flatten() {
                self.kill(st);
            }
            return Outcome::Exit(depth);
        }
        if states.iter().all(Option::is_none) {
            Outcome::Done
        } else {
            Outcome::Paused(St::Par { branches: states })
        }
    }

    fn handler_start(&mut self, handler: Option<&[Stmt]>) -> Outcome {
        match handler {
            None => Outcome::Done,
            Some(h) => self.start_seq(h, 0).map(|c| St::AbortHandler { child: Box::new(c) }),
        }
    }

    /// A killed statement's running motions are braked (unless they already arrived). A motion started in
    /// this same instant (a weak preemption lets the killed statement react first) is not started at all, and
    /// a pause or resume of this instant is dropped: the host hears only of the brake.
    fn kill(&mut self, st: &St) {
        let mut ids = Vec::new();
        st.motions(&mut ids);
        for (id, _) in ids {
            let started = self
                .commands
                .iter()
                .any(|c| matches!(c, Command::Start { id: s, .. } if *s == id));
            self.commands.retain(|c| c.motion() != id);
            if !started && !self.finished.remove(&id) {
                self.commands.push(Command::Brake { id });
            }
        }
    }

    /// A frozen statement's moving motions brake on their line, to be resumed when it reacts again.
    fn freeze(&mut self, st: &mut St) {
        match st {
            St::Motion { id, paused } => {
                if !*paused && !self.finished.contains(id) {
                    self.commands.push(Command::Pause { id: *id });
                    *paused = true;
                }
            }
            St::Par { branches } => {
                for b in branches.iter_mut().flatten() {
                    self.freeze(b);
                }
            }
            other => {
                if let Some(child) = other.child_mut() {
                    self.freeze(child);
                }
            }
        }
    }
}

/// One `par` branch's outcome: its state if it paused; an exit is kept, the outermost of them.
fn join(outcome: Outcome, exit: &mut Option<usize>) -> Option<St> {
    match outcome {
        Outcome::Done => None,
        Outcome::Paused(st) => Some(st),
        Outcome::Exit(depth) => {
            *exit = Some(exit.map_or(depth, |e| e.min(depth)));
            None
        }
    }
}

/// A trap at `depth` catches its own exit and ends; other exits go on out.
fn trap_outcome(depth: usize, outcome: Outcome) -> Outcome {
    match outcome {
        Outcome::Exit(d) if d == depth => Outcome::Done,
        other => other.map(|c| St::Trap { child: Box::new(c) }),
    }
}

fn every_state(outcome: Outcome, seen: u32) -> Outcome {
    match outcome {
        Outcome::Done => Outcome::Paused(St::Every { body: None, seen }),
        other => other.map(|b| St::Every {
            body: Some(Box::new(b)),
            seen,
        }),
    }
}

impl St {
    fn child_mut(&mut self) -> Option<&mut St> {
        match self {
            St::Seq { child, .. }
            | St::Repeat { child, .. }
            | St::Loop { child }
            | St::AwaitElse { child }
            | St::AbortHandler { child }
            | St::Present { child, .. }
            | St::Trap { child }
            | St::Local { child, .. }
            | St::Abort { body: child, .. } => Some(child),
            St::Suspend { child } | St::Every { body: child, .. } => child.as_deref_mut(),
            St::Motion { .. }
            | St::Wait { .. }
            | St::Await { .. }
            | St::Halted
            | St::Pause
            | St::Sustain
            | St::Par { .. } => None,
        }
    }

    fn children(&self) -> Vec<&St> {
        match self {
            St::Seq { child, .. }
            | St::Repeat { child, .. }
            | St::Loop { child }
            | St::AwaitElse { child }
            | St::AbortHandler { child }
            | St::Present { child, .. }
            | St::Trap { child }
            | St::Local { child, .. }
            | St::Abort { body: child, .. } => vec![child],
            St::Suspend { child } | St::Every { body: child, .. } => child.as_deref().into_iter().collect(),
            St::Par { branches } => branches.iter().flatten().collect(),
            St::Motion { .. } | St::Wait { .. } | St::Await { .. } | St::Halted | St::Pause | St::Sustain => vec![],
        }
    }

    /// The motions under this state, with whether each is paused.
    pub(crate) fn motions(&self, out: &mut Vec<(MotionId, bool)>) {
        if let St::Motion { id, paused } = self {
            out.push((*id, *paused));
        }
        for child in self.children() {
            child.motions(out);
        }
    }

    /// The variables alive in this state.
    pub(crate) fn variables<'s>(&'s self, out: &mut Vec<&'s VarSlot>) {
        if let St::Seq { vars, .. } = self {
            out.extend(vars);
        }
        for child in self.children() {
            child.variables(out);
        }
    }

    /// The incarnations of local signals alive in this state.
    pub(crate) fn locals<'s>(&'s self, out: &mut BTreeSet<&'s Key>) {
        if let St::Local { key, .. } = self {
            out.insert(key);
        }
        for child in self.children() {
            child.locals(out);
        }
    }
}

/// The spans of the statements the program is paused in (the lines to highlight), in no special order.
pub(crate) fn active_seq(body: &[Stmt], st: &St, out: &mut Vec<Span>) {
    if let St::Seq { index, child, .. } = st {
        if let Some(stmt) = body.get(*index) {
            active(stmt, child, out);
        }
    }
}

fn active(stmt: &Stmt, st: &St, out: &mut Vec<Span>) {
    match (&stmt.kind, st) {
        (StmtKind::Block { body }, st) => active_seq(body, st, out),
        (StmtKind::Repeat { body, .. }, St::Repeat { child, .. })
        | (StmtKind::Loop { body }, St::Loop { child })
        | (StmtKind::Abort { body, .. }, St::Abort { body: child, .. })
        | (StmtKind::Trap { body, .. }, St::Trap { child }) => active_seq(body, child, out),
        (StmtKind::Suspend { body, .. }, St::Suspend { child: Some(child) })
        | (StmtKind::Every { body, .. }, St::Every { body: Some(child), .. })
        | (StmtKind::LoopEach { body, .. }, St::Every { body: Some(child), .. }) => active_seq(body, child, out),
        (StmtKind::Present { then, .. } | StmtKind::If { then, .. }, St::Present { then: true, child }) => {
            active_seq(then, child, out)
        }
        (
            StmtKind::Present { otherwise: Some(o), .. } | StmtKind::If { otherwise: Some(o), .. },
            St::Present { then: false, child },
        ) => active_seq(o, child, out),
        (StmtKind::Signal { body, .. }, St::Local { child, .. }) => active_seq(body, child, out),
        (StmtKind::Abort { handler: Some(h), .. }, St::AbortHandler { child }) => active_seq(h, child, out),
        (StmtKind::Await { within: Some(w), .. }, St::AwaitElse { child }) => {
            active_seq(w.handler.as_deref().unwrap_or_default(), child, out)
        }
        (StmtKind::Par { branches }, St::Par { branches: states }) => {
            for (branch, state) in branches.iter().zip(states) {
                if let Some(state) = state {
                    active_seq(branch, state, out);
                }
            }
        }
        _ => out.push(stmt.span),
    }
}

/// The `tick` signal, present in every instant.
pub(crate) const TICK: Signal = Signal::Builtin(Builtin::Tick);
