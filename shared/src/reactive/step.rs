//! One reaction of one statement, as Berry defines the constructs: how a statement starts, how it goes on
//! from where it paused, and what killing or freezing it tells the host.
//!
//! The state of a paused program is a tree that mirrors the syntax tree ([`St`]); a reaction reads the
//! signals of the instant from [`Instant`] and never looks at the clock.

use std::collections::BTreeSet;

use super::ast::{Signal, SignalRef, Span, Stmt, StmtKind};
use super::command::{Command, MotionId};
use super::lang::Builtin;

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
    /// A statement list paused at `index`.
    Seq {
        index: usize,
        child: Box<St>,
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
    /// Instants since the await started.
    Await {
        elapsed: u32,
    },
    /// The `else` block of a timed-out await.
    AwaitElse {
        child: Box<St>,
    },
    /// The body of an abort.
    Abort {
        body: Box<St>,
    },
    /// The `then` block, after the abort fired.
    AbortHandler {
        child: Box<St>,
    },
    /// The body (`None`: an `immediate` suspend froze it before it started).
    Suspend {
        child: Option<Box<St>>,
    },
    /// The current body (`None`: waiting for the signal).
    Every {
        body: Option<Box<St>>,
    },
    /// A loop whose body ended at once (the checker refuses these; halting is the safe reading).
    Halted,
}

/// A statement either ends in this instant or pauses until a later one.
pub(crate) enum Outcome {
    Done,
    Paused(St),
}

impl Outcome {
    fn map(self, wrap: impl FnOnce(St) -> St) -> Outcome {
        match self {
            Outcome::Done => Outcome::Done,
            Outcome::Paused(st) => Outcome::Paused(wrap(st)),
        }
    }
}

/// What one reaction sees and produces.
pub(crate) struct Instant<'a> {
    /// The host's signals this instant (with `tick`, and `arrived` if a motion arrived).
    pub inputs: &'a BTreeSet<Signal>,
    /// The emitted names assumed present this instant (the machine iterates until it equals `emitted`).
    pub assumed: &'a BTreeSet<String>,
    pub emitted: BTreeSet<String>,
    pub commands: Vec<Command>,
    /// Motions the host reported arrived and no statement has taken note of yet.
    pub finished: BTreeSet<MotionId>,
    pub next_id: u32,
    pub tick_s: f64,
    /// Evaluates `par` branches last to first (tests: the order must not matter).
    pub reverse_par: bool,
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
    fn present(&self, signal: &SignalRef) -> bool {
        match &signal.signal {
            Signal::Emitted(name) => self.assumed.contains(name),
            other => self.inputs.contains(other),
        }
    }

    fn order(&self, n: usize) -> Vec<usize> {
        if self.reverse_par {
            (0..n).rev().collect()
        } else {
            (0..n).collect()
        }
    }

    pub(crate) fn start_seq(&mut self, body: &[Stmt], from: usize) -> Outcome {
        for (index, stmt) in body.iter().enumerate().skip(from) {
            if let Outcome::Paused(st) = self.start(stmt) {
                return Outcome::Paused(St::Seq {
                    index,
                    child: Box::new(st),
                });
            }
        }
        Outcome::Done
    }

    pub(crate) fn resume_seq(&mut self, body: &[Stmt], st: St) -> Outcome {
        let St::Seq { index, child } = st else {
            return Outcome::Done;
        };
        let Some(stmt) = body.get(index) else {
            return Outcome::Done;
        };
        match self.resume(stmt, *child) {
            Outcome::Done => self.start_seq(body, index + 1),
            Outcome::Paused(st) => Outcome::Paused(St::Seq {
                index,
                child: Box::new(st),
            }),
        }
    }

    fn start(&mut self, stmt: &Stmt) -> Outcome {
        match &stmt.kind {
            StmtKind::Motion { motion } => {
                let id = MotionId(self.next_id);
                self.next_id += 1;
                self.commands.push(Command::Start {
                    id,
                    motion: motion.clone(),
                    line: stmt.span.start.line,
                    span: stmt.span,
                });
                Outcome::Paused(St::Motion { id, paused: false })
            }
            StmtKind::Wait { seconds } => Outcome::Paused(St::Wait {
                left: instants(*seconds, self.tick_s),
            }),
            StmtKind::Emit { name } => {
                self.emitted.insert(name.clone());
                Outcome::Done
            }
            StmtKind::Block { body } => self.start_seq(body, 0),
            StmtKind::Repeat { count, body } => self.repeat_from(body, *count, 0),
            StmtKind::Loop { body } => self.loop_start(body),
            StmtKind::Par { branches } => {
                let mut states = vec![None; branches.len()];
                for k in self.order(branches.len()) {
                    states[k] = self.start_seq(&branches[k], 0).into_option();
                }
                par_outcome(states)
            }
            StmtKind::Await { signal, .. } => {
                if signal.immediate && self.present(signal) {
                    Outcome::Done
                } else {
                    Outcome::Paused(St::Await { elapsed: 0 })
                }
            }
            StmtKind::Abort { body, signal, handler } => {
                if signal.immediate && self.present(signal) {
                    self.handler_start(handler.as_deref())
                } else {
                    self.start_seq(body, 0).map(|b| St::Abort { body: Box::new(b) })
                }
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
                    Outcome::Paused(St::Every { body: None })
                }
            }
        }
    }

    fn resume(&mut self, stmt: &Stmt, st: St) -> Outcome {
        match (&stmt.kind, st) {
            (_, St::Halted) => Outcome::Paused(St::Halted),
            (StmtKind::Motion { .. }, St::Motion { id, paused }) => {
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
                Outcome::Paused(c) => Outcome::Paused(St::Repeat {
                    done,
                    child: Box::new(c),
                }),
            },
            (StmtKind::Loop { body }, St::Loop { child }) => match self.resume_seq(body, *child) {
                Outcome::Done => self.loop_start(body),
                Outcome::Paused(c) => Outcome::Paused(St::Loop { child: Box::new(c) }),
            },
            (StmtKind::Par { branches }, St::Par { branches: mut states }) => {
                for k in self.order(branches.len()) {
                    if let Some(st) = states.get_mut(k).and_then(Option::take) {
                        states[k] = self.resume_seq(&branches[k], st).into_option();
                    }
                }
                par_outcome(states)
            }
            (StmtKind::Await { signal, within }, St::Await { elapsed }) => {
                let elapsed = elapsed.saturating_add(1);
                // The timeout is a strong abort of the await: it wins over the signal in its instant.
                if let Some(w) = within.as_ref().filter(|w| elapsed >= instants(w.seconds, self.tick_s)) {
                    match &w.handler {
                        None => Outcome::Done,
                        Some(h) => self.start_seq(h, 0).map(|c| St::AwaitElse { child: Box::new(c) }),
                    }
                } else if self.present(signal) {
                    Outcome::Done
                } else {
                    Outcome::Paused(St::Await { elapsed })
                }
            }
            (StmtKind::Await { within, .. }, St::AwaitElse { child }) => {
                let handler = within.as_ref().and_then(|w| w.handler.as_deref()).unwrap_or_default();
                self.resume_seq(handler, *child)
                    .map(|c| St::AwaitElse { child: Box::new(c) })
            }
            (StmtKind::Abort { body, signal, handler }, St::Abort { body: b }) => {
                if self.present(signal) {
                    // Strong: the body does not react in this instant at all.
                    self.kill(&b);
                    self.handler_start(handler.as_deref())
                } else {
                    self.resume_seq(body, *b).map(|b| St::Abort { body: Box::new(b) })
                }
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
            (StmtKind::Every { signal, body }, St::Every { body: current }) => {
                if self.present(signal) {
                    if let Some(b) = current {
                        self.kill(&b);
                    }
                    self.every_body(body)
                } else {
                    match current {
                        None => Outcome::Paused(St::Every { body: None }),
                        Some(b) => match self.resume_seq(body, *b) {
                            Outcome::Done => Outcome::Paused(St::Every { body: None }),
                            Outcome::Paused(b) => Outcome::Paused(St::Every {
                                body: Some(Box::new(b)),
                            }),
                        },
                    }
                }
            }
            // A state that does not belong to its statement cannot be built; ending is the safe reading.
            _ => Outcome::Done,
        }
    }

    fn repeat_from(&mut self, body: &[Stmt], count: u32, mut done: u32) -> Outcome {
        while done < count {
            match self.start_seq(body, 0) {
                Outcome::Done => done += 1,
                Outcome::Paused(c) => {
                    return Outcome::Paused(St::Repeat {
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
            Outcome::Paused(c) => Outcome::Paused(St::Loop { child: Box::new(c) }),
        }
    }

    fn every_body(&mut self, body: &[Stmt]) -> Outcome {
        match self.start_seq(body, 0) {
            Outcome::Done => Outcome::Paused(St::Every { body: None }),
            Outcome::Paused(b) => Outcome::Paused(St::Every {
                body: Some(Box::new(b)),
            }),
        }
    }

    fn handler_start(&mut self, handler: Option<&[Stmt]>) -> Outcome {
        match handler {
            None => Outcome::Done,
            Some(h) => self.start_seq(h, 0).map(|c| St::AbortHandler { child: Box::new(c) }),
        }
    }

    /// A killed statement's running motions are braked (unless they already arrived).
    fn kill(&mut self, st: &St) {
        let mut ids = Vec::new();
        st.motions(&mut ids);
        for (id, _) in ids {
            if !self.finished.remove(&id) {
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

fn par_outcome(states: Vec<Option<St>>) -> Outcome {
    if states.iter().all(Option::is_none) {
        Outcome::Done
    } else {
        Outcome::Paused(St::Par { branches: states })
    }
}

impl Outcome {
    fn into_option(self) -> Option<St> {
        match self {
            Outcome::Done => None,
            Outcome::Paused(st) => Some(st),
        }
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
            | St::Abort { body: child } => Some(child),
            St::Suspend { child } | St::Every { body: child } => child.as_deref_mut(),
            St::Motion { .. } | St::Wait { .. } | St::Await { .. } | St::Halted | St::Par { .. } => None,
        }
    }

    fn children(&self) -> Vec<&St> {
        match self {
            St::Seq { child, .. }
            | St::Repeat { child, .. }
            | St::Loop { child }
            | St::AwaitElse { child }
            | St::AbortHandler { child }
            | St::Abort { body: child } => vec![child],
            St::Suspend { child } | St::Every { body: child } => child.as_deref().into_iter().collect(),
            St::Par { branches } => branches.iter().flatten().collect(),
            St::Motion { .. } | St::Wait { .. } | St::Await { .. } | St::Halted => vec![],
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
}

/// The spans of the statements the program is paused in (the lines to highlight), in no special order.
pub(crate) fn active_seq(body: &[Stmt], st: &St, out: &mut Vec<Span>) {
    if let St::Seq { index, child } = st {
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
        | (StmtKind::Abort { body, .. }, St::Abort { body: child }) => active_seq(body, child, out),
        (StmtKind::Suspend { body, .. }, St::Suspend { child: Some(child) })
        | (StmtKind::Every { body, .. }, St::Every { body: Some(child) }) => active_seq(body, child, out),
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
