//! One reaction of one statement, as Berry defines the constructs: how a statement starts, how it goes on
//! from where it paused, and what killing or freezing it tells the host.
//!
//! The state of a paused program is a tree that mirrors the syntax tree ([`St`]); a reaction reads the
//! signals of the instant from [`Instant`] and never looks at the clock.

use std::collections::BTreeSet;

use super::ast::{Count, Signal, SignalRef, Span, Stmt, StmtKind};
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
    /// The branch a `present` took.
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
    /// The names of the traps around the statement reacting, outermost first.
    pub traps: Vec<String>,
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

    pub(crate) fn start_seq(&mut self, body: &[Stmt], from: usize) -> Outcome {
        for (index, stmt) in body.iter().enumerate().skip(from) {
            match self.start(stmt) {
                Outcome::Done => {}
                Outcome::Paused(st) => {
                    return Outcome::Paused(St::Seq {
                        index,
                        child: Box::new(st),
                    })
                }
                exit => return exit,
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
            other => other.map(|st| St::Seq {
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
                let (then, branch) = if self.present(signal) {
                    (true, Some(then.as_slice()))
                } else {
                    (false, otherwise.as_deref())
                };
                match branch {
                    None => Outcome::Done,
                    Some(b) => self.start_seq(b, 0).map(|c| St::Present {
                        then,
                        child: Box::new(c),
                    }),
                }
            }
            StmtKind::Pause => Outcome::Paused(St::Pause),
            StmtKind::Halt => Outcome::Paused(St::Halted),
            StmtKind::Sustain { name } => {
                self.emitted.insert(name.clone());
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
                },
                St::Present { then, child },
            ) => {
                let branch = if then {
                    then_body.as_slice()
                } else {
                    otherwise.as_deref().unwrap_or_default()
                };
                self.resume_seq(branch, *child).map(|c| St::Present {
                    then,
                    child: Box::new(c),
                })
            }
            (StmtKind::Pause, St::Pause) => Outcome::Done,
            (StmtKind::Sustain { name }, St::Sustain) => {
                self.emitted.insert(name.clone());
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
        | (StmtKind::Abort { body, .. }, St::Abort { body: child, .. })
        | (StmtKind::Trap { body, .. }, St::Trap { child }) => active_seq(body, child, out),
        (StmtKind::Suspend { body, .. }, St::Suspend { child: Some(child) })
        | (StmtKind::Every { body, .. }, St::Every { body: Some(child), .. })
        | (StmtKind::LoopEach { body, .. }, St::Every { body: Some(child), .. }) => active_seq(body, child, out),
        (StmtKind::Present { then, .. }, St::Present { then: true, child }) => active_seq(then, child, out),
        (StmtKind::Present { otherwise: Some(o), .. }, St::Present { then: false, child }) => active_seq(o, child, out),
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
