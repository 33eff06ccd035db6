//! One instant of the program, from one state, computed with three-valued signals: Berry's *must* and *can*.
//!
//! Each program name is `Present`, `Absent` or `Unknown` ([`T3`]). A pass through the program
//! ([`Pass::react`]) with those values finds what **must** be emitted (the emits the instant surely reaches)
//! and what **can** be (the emits it may reach): a test of an `Unknown` name takes both ways, *maybe*; a test
//! of a known one takes its way only. The fixpoint (in `explore.rs`) starts with every name `Unknown` and sets
//! a name `Present` when it must be emitted, `Absent` when it cannot be, until nothing changes: the program is
//! constructive in that instant when no name is left `Unknown`.
//!
//! The statements react as the machine runs them (`step.rs`), arm for arm; what the machine counts (the
//! instants of a `wait`, a `repeat`'s rounds, the occurrences of `await 3 S`, a timeout) the analysis leaves to
//! a free choice, as it leaves the inputs: each is a [`Key`] that the exploration sets both ways. That is how
//! Esterel v5 treats a counter (its test is a data test, free for the causality analysis), and it keeps the
//! states few: a `wait 2 s` is one state, not a hundred.
//!
//! A statement's result ([`R`]) is the set of its possible completions ([`Codes`], Esterel's completion codes:
//! ends, pauses, exits a trap) and, when the pass reached it surely and nothing it tested was `Unknown`, the one
//! it has with the state it leaves ([`Known`]).

use super::ir::{Kind, Node, On, Test};

/// A signal's presence in the instant, as far as it is known.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) enum T3 {
    Absent,
    Present,
    Unknown,
}

impl T3 {
    fn of(b: bool) -> T3 {
        if b {
            T3::Present
        } else {
            T3::Absent
        }
    }

    fn and(self, other: T3) -> T3 {
        match (self, other) {
            (T3::Absent, _) | (_, T3::Absent) => T3::Absent,
            (T3::Present, T3::Present) => T3::Present,
            _ => T3::Unknown,
        }
    }
}

/// What the world decides in an instant: an input's presence, or one of the machine's counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(super) enum Key {
    /// Input `n` (`ir::Program::inputs`) is present.
    Input(usize),
    /// Something happens at the statement numbered `id`.
    Event(u32, Event),
}

/// The counts and host reports the analysis does not follow, as free choices. `true` is the event happening.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(super) enum Event {
    /// The motion arrives (the host reports it).
    Arrives,
    /// The `wait` has counted its last instant.
    WaitEnds,
    /// A counted test (`await 3 S`, `every 2 s`) reaches its count with this occurrence.
    CountReached,
    /// The `within` of an `await` runs out.
    TimesOut,
    /// The `repeat`'s round that just ended was its last one.
    LastRound,
    /// The condition of an `if` holds (a data test or `pre(S)`: free, both ways).
    Holds,
}

/// The choices made for one instant (few: only what the instant looked at).
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash)]
pub(super) struct Choices(pub Vec<(Key, bool)>);

impl Choices {
    fn get(&self, key: Key) -> Option<bool> {
        self.0.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
    }

    pub(super) fn with(&self, key: Key, value: bool) -> Choices {
        let mut c = self.clone();
        c.0.push((key, value));
        c
    }
}

/// Where a paused statement is: the machine's state (`step::St`) without its counts and motion ids.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) enum A {
    Motion,
    Wait,
    Seq(u32, Box<A>),
    Repeat(Box<A>),
    Loop(Box<A>),
    Par(Vec<Option<A>>),
    Await,
    AwaitElse(Box<A>),
    Abort(Box<A>),
    AbortHandler(Box<A>),
    Suspend(Option<Box<A>>),
    Every(Option<Box<A>>),
    Present(bool, Box<A>),
    Pause,
    Sustain,
    Trap(Box<A>),
    /// The body of a local signal.
    Local(Box<A>),
    /// A loop whose body ended at once (the checker refuses these before this analysis runs).
    Halted,
}

/// How a statement ends its instant: Esterel's completion codes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Out {
    Done,
    Paused(A),
    /// Exits the trap at this depth (0: outermost, which wins over the others).
    Exit(usize),
}

/// A set of completion codes, one bit each, ordered so that the highest bit is the one a `par` takes:
/// ends (bit 0) < pauses (bit 1) < exits, the outermost trap highest.
pub(super) type Codes = u64;
pub(super) const DONE: Codes = 1;
pub(super) const PAUSED: Codes = 2;

fn exit_bit(depth: usize) -> Codes {
    1 << (63 - depth.min(61))
}

fn code(out: &Out) -> Codes {
    match out {
        Out::Done => DONE,
        Out::Paused(_) => PAUSED,
        Out::Exit(d) => exit_bit(*d),
    }
}

/// A test of an `Unknown` name that made the rest uncertain: which name, tested where.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Cause {
    pub slot: usize,
    pub test: crate::reactive::ast::Span,
}

/// Whether the instant surely reaches a statement, or maybe (behind an `Unknown` test).
#[derive(Debug, Clone, Copy)]
pub(super) enum Reach {
    Sure,
    Maybe(Cause),
}

#[derive(Debug, Clone)]
pub(super) enum Known {
    /// Its completion and state, given that it is reached.
    Yes(Out),
    /// Not known: it depends on this `Unknown` test.
    No(Cause),
}

/// A statement's reaction.
#[derive(Debug, Clone)]
pub(super) struct R {
    pub codes: Codes,
    pub known: Known,
}

impl R {
    fn yes(out: Out) -> R {
        R {
            codes: code(&out),
            known: Known::Yes(out),
        }
    }

    fn done() -> R {
        R::yes(Out::Done)
    }

    fn paused(a: A) -> R {
        R::yes(Out::Paused(a))
    }

    /// The state it pauses in, wrapped (the other completions as they are).
    fn map(self, wrap: impl FnOnce(A) -> A) -> R {
        match self.known {
            Known::Yes(Out::Paused(a)) => R::paused(wrap(a)),
            _ => self,
        }
    }

    /// Ending becomes pausing in `then` (a loop whose body ended at once halts; an `every` whose body ended
    /// waits for its signal).
    fn done_becomes(self, then: A) -> R {
        let codes = if self.codes & DONE != 0 {
            (self.codes & !DONE) | PAUSED
        } else {
            self.codes
        };
        let known = match self.known {
            Known::Yes(Out::Done) => Known::Yes(Out::Paused(then)),
            other => other,
        };
        R { codes, known }
    }
}

/// An emit reached maybe, and the test that made it so: the analysis's edges, for the explanation.
#[derive(Debug, Clone, Copy)]
pub(super) struct Edge {
    pub cause: Cause,
    pub slot: usize,
    pub emit: crate::reactive::ast::Span,
}

/// One pass through the program with the names' presences in `env`.
pub(super) struct Pass<'a> {
    /// The presences of the signal slots, then of their pending slots (`ir::Program::names`).
    pub env: &'a [T3],
    /// How many signal slots (the pending slot of `s` is `s + signals`).
    pub signals: usize,
    pub choices: &'a Choices,
    /// Names surely emitted, names maybe emitted.
    pub must: Vec<bool>,
    pub can: Vec<bool>,
    /// The first choice the pass needed and `choices` did not have (the pass is then to be done again with it).
    pub missing: Option<Key>,
    /// Emits reached maybe (recorded only when asked: for the explanation).
    pub edges: Option<Vec<Edge>>,
    /// Statement reactions computed: the analysis's measure of work, for its bound.
    pub work: u64,
}

impl<'a> Pass<'a> {
    pub(super) fn new(env: &'a [T3], choices: &'a Choices, record: bool) -> Self {
        Pass {
            signals: env.len() / 2,
            env,
            choices,
            must: vec![false; env.len()],
            can: vec![false; env.len()],
            missing: None,
            edges: record.then(Vec::new),
            work: 0,
        }
    }

    /// The program's reaction: from its start (`None`) or from a state.
    pub(super) fn react(&mut self, body: &[Node], from: Option<&A>) -> R {
        match from {
            None => self.start_seq(body, 0, Reach::Sure),
            Some(a) => self.resume_seq(body, a, Reach::Sure),
        }
    }

    fn choose(&mut self, key: Key) -> bool {
        match self.choices.get(key) {
            Some(v) => v,
            None => {
                self.missing.get_or_insert(key);
                false
            }
        }
    }

    fn present(&mut self, test: &Test) -> T3 {
        match test.on {
            On::Emitted(slot) => self.env[slot],
            On::Input(n) => T3::of(self.choose(Key::Input(n))),
            On::Always => T3::Present,
            // Never present: once absent, every emit of the signal is settled and its value is known.
            On::Pending(slot) => match self.env[slot + self.signals] {
                T3::Absent => T3::Absent,
                _ => T3::Unknown,
            },
        }
    }

    /// A test of a later instant: present, and (for a counted test) the count reached.
    fn occurs(&mut self, id: u32, test: &Test) -> T3 {
        let present = self.present(test);
        if present == T3::Absent || !test.counted {
            return present;
        }
        present.and(T3::of(self.choose(Key::Event(id, Event::CountReached))))
    }

    fn cause(&self, test: &Test) -> Cause {
        let slot = match test.on {
            On::Emitted(slot) => slot,
            On::Pending(slot) => slot + self.signals,
            // Inputs and `tick` are never Unknown.
            On::Input(_) | On::Always => usize::MAX,
        };
        Cause { slot, test: test.span }
    }

    fn emit(&mut self, slot: usize, node: &Node, reach: Reach) {
        self.can[slot] = true;
        match reach {
            Reach::Sure => self.must[slot] = true,
            Reach::Maybe(cause) => {
                // An emit that may still come: a read of the signal's value waits.
                let pending = slot + self.signals;
                self.can[pending] = true;
                if let Some(edges) = &mut self.edges {
                    edges.push(Edge {
                        cause,
                        slot,
                        emit: node.span,
                    });
                    edges.push(Edge {
                        cause,
                        slot: pending,
                        emit: node.span,
                    });
                }
            }
        }
    }

    /// The reads of a statement that computes: each waits until its signal's emits are settled; until then what
    /// the statement does is reached maybe.
    fn reads(&mut self, reads: &[Test], reach: Reach) -> (Reach, Option<Cause>) {
        for test in reads {
            if self.present(test) != T3::Absent {
                let cause = self.cause(test);
                return (Reach::Maybe(cause), Some(cause));
            }
        }
        (reach, None)
    }

    /// `then` if the test is present, `otherwise` if absent, both (maybe) if unknown.
    fn branch(
        &mut self,
        value: T3,
        test: &Test,
        reach: Reach,
        then: impl FnOnce(&mut Self, Reach) -> R,
        otherwise: impl FnOnce(&mut Self, Reach) -> R,
    ) -> R {
        match value {
            T3::Present => then(self, reach),
            T3::Absent => otherwise(self, reach),
            T3::Unknown => {
                let cause = self.cause(test);
                let a = then(self, Reach::Maybe(cause));
                let b = otherwise(self, Reach::Maybe(cause));
                R {
                    codes: a.codes | b.codes,
                    known: Known::No(cause),
                }
            }
        }
    }

    /// `first` reacted; when it may end, `next` reacts after it in the same instant (surely if `first` surely
    /// ended). `wrap` turns `first`'s paused state into the enclosing statement's.
    fn then(
        &mut self,
        first: R,
        reach: Reach,
        wrap: impl FnOnce(A) -> A,
        next: impl FnOnce(&mut Self, Reach) -> R,
    ) -> R {
        let (next_reach, known) = match first.known {
            _ if first.codes & DONE == 0 => return first.map(wrap),
            Known::Yes(Out::Done) => (reach, None),
            Known::No(cause) => (Reach::Maybe(cause), Some(Known::No(cause))),
            // A known completion is the only one in its codes: this one does not end.
            Known::Yes(_) => return first.map(wrap),
        };
        let second = next(self, next_reach);
        R {
            codes: (first.codes & !DONE) | second.codes,
            known: known.unwrap_or(second.known),
        }
    }

    // ---- statement lists

    fn start_seq(&mut self, body: &[Node], from: usize, reach: Reach) -> R {
        let Some(node) = body.get(from) else {
            return R::done();
        };
        let first = self.start(node, reach);
        let index = from as u32;
        self.then(
            first,
            reach,
            |a| A::Seq(index, Box::new(a)),
            |p, r| p.start_seq(body, from + 1, r),
        )
    }

    fn resume_seq(&mut self, body: &[Node], a: &A, reach: Reach) -> R {
        let A::Seq(index, child) = a else {
            return R::done();
        };
        let Some(node) = body.get(*index as usize) else {
            return R::done();
        };
        let first = self.resume(node, child, reach);
        let index = *index;
        self.then(
            first,
            reach,
            |a| A::Seq(index, Box::new(a)),
            |p, r| p.start_seq(body, index as usize + 1, r),
        )
    }

    // ---- starting a statement

    fn start(&mut self, node: &Node, reach: Reach) -> R {
        self.work += 1;
        self.start_kind(node, &node.kind, reach)
    }

    fn start_kind(&mut self, node: &Node, kind: &Kind, reach: Reach) -> R {
        match kind {
            Kind::Nop => R::done(),
            Kind::Data { reads, then } => {
                let (reach, unknown) = self.reads(reads, reach);
                let r = self.start_kind(node, then, reach);
                match unknown {
                    None => r,
                    Some(cause) => R {
                        codes: r.codes,
                        known: Known::No(cause),
                    },
                }
            }
            Kind::If { then, otherwise } => {
                if self.choose(Key::Event(node.id, Event::Holds)) {
                    self.start_seq(then, 0, reach).map(|a| A::Present(true, Box::new(a)))
                } else {
                    match otherwise {
                        None => R::done(),
                        Some(o) => self.start_seq(o, 0, reach).map(|a| A::Present(false, Box::new(a))),
                    }
                }
            }
            Kind::Local { fresh, .. } => self.start_seq(fresh, 0, reach).map(|a| A::Local(Box::new(a))),
            Kind::Motion => R::paused(A::Motion),
            Kind::Wait => R::paused(A::Wait),
            Kind::Emit(slot) => {
                self.emit(*slot, node, reach);
                R::done()
            }
            Kind::Block(body) => self.start_seq(body, 0, reach),
            Kind::Repeat { count, body } => {
                if *count == 0 {
                    return R::done();
                }
                // A body that ends at once is refused before this analysis runs; ending is the safe reading.
                let r = self.start_seq(body, 0, reach);
                r.map(|a| A::Repeat(Box::new(a)))
            }
            Kind::Loop(body) => self.loop_start(body, reach),
            Kind::Par(branches) => {
                let results: Vec<Option<R>> = branches.iter().map(|b| Some(self.start_seq(b, 0, reach))).collect();
                par(results)
            }
            Kind::Await { test, .. } => {
                if test.immediate {
                    let v = self.present(test);
                    self.branch(v, test, reach, |_, _| R::done(), |_, _| R::paused(A::Await))
                } else {
                    R::paused(A::Await)
                }
            }
            Kind::Abort {
                body,
                test,
                handler,
                weak,
            } => {
                let fired = if test.immediate { self.present(test) } else { T3::Absent };
                if *weak {
                    let r = self.start_seq(body, 0, reach);
                    self.weak_after(r, fired, test, handler.as_deref(), reach)
                } else {
                    self.branch(
                        fired,
                        test,
                        reach,
                        |p, r| p.handler_start(handler.as_deref(), r),
                        |p, r| p.start_seq(body, 0, r).map(|a| A::Abort(Box::new(a))),
                    )
                }
            }
            Kind::Suspend { body, test } => {
                let frozen = if test.immediate { self.present(test) } else { T3::Absent };
                self.branch(
                    frozen,
                    test,
                    reach,
                    |_, _| R::paused(A::Suspend(None)),
                    |p, r| p.start_seq(body, 0, r).map(|a| A::Suspend(Some(Box::new(a)))),
                )
            }
            Kind::Every { test, body } => {
                let now = if test.immediate { self.present(test) } else { T3::Absent };
                self.branch(
                    now,
                    test,
                    reach,
                    |p, r| p.every_body(body, r),
                    |_, _| R::paused(A::Every(None)),
                )
            }
            Kind::LoopEach { body, .. } => self.every_body(body, reach),
            Kind::Present { test, then, otherwise } => {
                let v = self.present(test);
                self.branch(
                    v,
                    test,
                    reach,
                    |p, r| p.start_seq(then, 0, r).map(|a| A::Present(true, Box::new(a))),
                    |p, r| match otherwise {
                        None => R::done(),
                        Some(o) => p.start_seq(o, 0, r).map(|a| A::Present(false, Box::new(a))),
                    },
                )
            }
            Kind::Pause => R::paused(A::Pause),
            Kind::Halt => R::paused(A::Halted),
            Kind::Sustain(slot) => {
                self.emit(*slot, node, reach);
                R::paused(A::Sustain)
            }
            Kind::Trap { depth, body } => {
                let r = self.start_seq(body, 0, reach);
                trap(*depth, r)
            }
            Kind::Exit(depth) => match depth {
                Some(d) => R::yes(Out::Exit(*d)),
                None => R::done(),
            },
        }
    }

    fn loop_start(&mut self, body: &[Node], reach: Reach) -> R {
        let r = self.start_seq(body, 0, reach);
        r.map(|a| A::Loop(Box::new(a))).done_becomes(A::Halted)
    }

    /// A new round of an `every` or `loop … each` body; ending, it waits for the signal.
    fn every_body(&mut self, body: &[Node], reach: Reach) -> R {
        let r = self.start_seq(body, 0, reach);
        r.map(|a| A::Every(Some(Box::new(a)))).done_becomes(A::Every(None))
    }

    fn handler_start(&mut self, handler: Option<&[Node]>, reach: Reach) -> R {
        match handler {
            None => R::done(),
            Some(h) => self.start_seq(h, 0, reach).map(|a| A::AbortHandler(Box::new(a))),
        }
    }

    /// A weak abort's body has reacted (`r`); if the signal came (`fired`) and the body paused, what is left of
    /// it is killed and the handler starts. The body ending or exiting in that instant wins.
    fn weak_after(&mut self, r: R, fired: T3, test: &Test, handler: Option<&[Node]>, reach: Reach) -> R {
        let wrapped = r.map(|a| A::Abort(Box::new(a)));
        if fired == T3::Absent || wrapped.codes & PAUSED == 0 {
            return wrapped;
        }
        let (handler_reach, known) = match (&wrapped.known, fired) {
            (Known::Yes(Out::Paused(_)), T3::Present) => (reach, None),
            (Known::Yes(_), T3::Present) => return wrapped,
            (Known::No(cause), _) => (Reach::Maybe(*cause), Some(Known::No(*cause))),
            (Known::Yes(_), _) => {
                let cause = self.cause(test);
                (Reach::Maybe(cause), Some(Known::No(cause)))
            }
        };
        let h = self.handler_start(handler, handler_reach);
        let paused_too = if fired == T3::Unknown { PAUSED } else { 0 };
        R {
            codes: (wrapped.codes & !PAUSED) | paused_too | h.codes,
            known: known.unwrap_or(h.known),
        }
    }

    // ---- a statement going on from where it paused

    fn resume(&mut self, node: &Node, a: &A, reach: Reach) -> R {
        self.work += 1;
        self.resume_kind(node, &node.kind, a, reach)
    }

    fn resume_kind(&mut self, node: &Node, kind: &Kind, a: &A, reach: Reach) -> R {
        match (kind, a) {
            (_, A::Halted) => R::paused(A::Halted),
            // The reads were done when the statement started.
            (Kind::Data { then, .. }, a) => self.resume_kind(node, then, a, reach),
            (Kind::Local { resumed, .. }, A::Local(child)) => {
                self.resume_seq(resumed, child, reach).map(|a| A::Local(Box::new(a)))
            }
            (Kind::Motion, A::Motion) => {
                if self.choose(Key::Event(node.id, Event::Arrives)) {
                    R::done()
                } else {
                    R::paused(A::Motion)
                }
            }
            (Kind::Wait, A::Wait) => {
                if self.choose(Key::Event(node.id, Event::WaitEnds)) {
                    R::done()
                } else {
                    R::paused(A::Wait)
                }
            }
            (Kind::Block(body), a) => self.resume_seq(body, a, reach),
            (Kind::Repeat { count, body }, A::Repeat(child)) => {
                let r = self.resume_seq(body, child, reach);
                let count = *count;
                self.then(
                    r,
                    reach,
                    |a| A::Repeat(Box::new(a)),
                    |p, reach| {
                        if count <= 1 || p.choose(Key::Event(node.id, Event::LastRound)) {
                            R::done()
                        } else {
                            p.start_seq(body, 0, reach).map(|a| A::Repeat(Box::new(a)))
                        }
                    },
                )
            }
            (Kind::Loop(body), A::Loop(child)) => {
                let r = self.resume_seq(body, child, reach);
                self.then(r, reach, |a| A::Loop(Box::new(a)), |p, reach| p.loop_start(body, reach))
            }
            (Kind::Par(branches), A::Par(states)) => {
                let results: Vec<Option<R>> = branches
                    .iter()
                    .zip(states)
                    .map(|(b, s)| s.as_ref().map(|s| self.resume_seq(b, s, reach)))
                    .collect();
                par(results)
            }
            (Kind::Await { test, within }, A::Await) => {
                // The timeout is a strong abort of the await: it wins over the signal in its instant.
                if let Some(handler) = within {
                    if self.choose(Key::Event(node.id, Event::TimesOut)) {
                        return match handler {
                            None => R::done(),
                            Some(h) => self.start_seq(h, 0, reach).map(|a| A::AwaitElse(Box::new(a))),
                        };
                    }
                }
                let v = self.occurs(node.id, test);
                self.branch(v, test, reach, |_, _| R::done(), |_, _| R::paused(A::Await))
            }
            (Kind::Await { within, .. }, A::AwaitElse(child)) => {
                let handler = within.as_ref().and_then(|w| w.as_deref()).unwrap_or_default();
                self.resume_seq(handler, child, reach)
                    .map(|a| A::AwaitElse(Box::new(a)))
            }
            (
                Kind::Abort {
                    body,
                    test,
                    handler,
                    weak,
                },
                A::Abort(child),
            ) => {
                let fired = self.occurs(node.id, test);
                if *weak {
                    let r = self.resume_seq(body, child, reach);
                    self.weak_after(r, fired, test, handler.as_deref(), reach)
                } else {
                    // Strong: the body does not react in this instant at all.
                    self.branch(
                        fired,
                        test,
                        reach,
                        |p, r| p.handler_start(handler.as_deref(), r),
                        |p, r| p.resume_seq(body, child, r).map(|a| A::Abort(Box::new(a))),
                    )
                }
            }
            (Kind::Abort { handler, .. }, A::AbortHandler(child)) => {
                let handler = handler.as_deref().unwrap_or_default();
                self.resume_seq(handler, child, reach)
                    .map(|a| A::AbortHandler(Box::new(a)))
            }
            (Kind::Suspend { body, test }, A::Suspend(child)) => {
                let frozen = self.present(test);
                self.branch(
                    frozen,
                    test,
                    reach,
                    |_, _| R::paused(A::Suspend(child.clone())),
                    |p, r| {
                        let r = match child {
                            None => p.start_seq(body, 0, r),
                            Some(c) => p.resume_seq(body, c, r),
                        };
                        r.map(|a| A::Suspend(Some(Box::new(a))))
                    },
                )
            }
            (Kind::Every { test, body }, A::Every(current)) | (Kind::LoopEach { test, body }, A::Every(current)) => {
                let v = self.occurs(node.id, test);
                self.branch(
                    v,
                    test,
                    reach,
                    |p, r| p.every_body(body, r),
                    |p, r| match current {
                        None => R::paused(A::Every(None)),
                        Some(b) => {
                            let r = p.resume_seq(body, b, r);
                            r.map(|a| A::Every(Some(Box::new(a)))).done_becomes(A::Every(None))
                        }
                    },
                )
            }
            (Kind::Present { then, otherwise, .. } | Kind::If { then, otherwise }, A::Present(taken, child)) => {
                let branch = if *taken {
                    then.as_slice()
                } else {
                    otherwise.as_deref().unwrap_or_default()
                };
                let taken = *taken;
                self.resume_seq(branch, child, reach)
                    .map(|a| A::Present(taken, Box::new(a)))
            }
            (Kind::Pause, A::Pause) => R::done(),
            (Kind::Sustain(slot), A::Sustain) => {
                self.emit(*slot, node, reach);
                R::paused(A::Sustain)
            }
            (Kind::Trap { depth, body }, A::Trap(child)) => {
                let r = self.resume_seq(body, child, reach);
                trap(*depth, r)
            }
            // A state that does not belong to its statement cannot be built; ending is the safe reading.
            _ => R::done(),
        }
    }
}

/// A trap at `depth` catches its own exit and ends; other exits go on out.
fn trap(depth: usize, r: R) -> R {
    let own = exit_bit(depth);
    let codes = if r.codes & own != 0 {
        (r.codes & !own) | DONE
    } else {
        r.codes
    };
    let known = match r.known {
        Known::Yes(Out::Exit(d)) if d == depth => Known::Yes(Out::Done),
        Known::Yes(Out::Paused(a)) => Known::Yes(Out::Paused(A::Trap(Box::new(a)))),
        other => other,
    };
    R { codes, known }
}

/// The branches of a `par` have reacted (`None`: ended before this instant). The `par` completes with the
/// highest code of its branches (Berry's synchroniser): it ends when all end, exits when one exits (the
/// outermost trap winning), pauses otherwise.
fn par(results: Vec<Option<R>>) -> R {
    let sets: Vec<Codes> = results.iter().map(|r| r.as_ref().map_or(DONE, |r| r.codes)).collect();
    let union = sets.iter().fold(0, |a, s| a | s);
    let mut codes = 0;
    for bit in 0..64 {
        let c: Codes = 1 << bit;
        if union & c == 0 {
            continue;
        }
        let at_most = c | (c - 1);
        if sets.iter().all(|s| s & at_most != 0) {
            codes |= c;
        }
    }
    let mut states = Vec::with_capacity(results.len());
    let mut exit: Option<usize> = None;
    let mut unknown = None;
    for r in results {
        match r.map(|r| r.known) {
            None | Some(Known::Yes(Out::Done)) => states.push(None),
            Some(Known::Yes(Out::Paused(a))) => states.push(Some(a)),
            Some(Known::Yes(Out::Exit(d))) => {
                exit = Some(exit.map_or(d, |e| e.min(d)));
                states.push(None);
            }
            Some(Known::No(cause)) => {
                unknown.get_or_insert(cause);
                states.push(None);
            }
        }
    }
    let known = match (unknown, exit) {
        (Some(cause), _) => Known::No(cause),
        (None, Some(d)) => Known::Yes(Out::Exit(d)),
        (None, None) if states.iter().all(Option::is_none) => Known::Yes(Out::Done),
        (None, None) => Known::Yes(Out::Paused(A::Par(states))),
    };
    R { codes, known }
}
