//! The program as the constructiveness analysis sees it: the syntax tree with every statement numbered, every
//! signal resolved to a slot (the program's own names) or an input, and every `exit` to the depth of its trap.
//!
//! This is the one place that knows the syntax tree. A new statement gets an arm in [`lower_stmt`] (and a
//! [`Kind`]), and arms in `eval.rs` for how it starts and how it goes on; a new kind of test (a data test, `pre`)
//! is a [`On`] variant.

use std::collections::BTreeMap;

use crate::reactive::ast::{Count, Signal, SignalRef, Span, Stmt, StmtKind};
use crate::reactive::lang::Builtin;

/// A statement, numbered in source order (its `id` indexes [`Program::spans`]).
#[derive(Debug)]
pub(super) struct Node {
    pub id: u32,
    pub span: Span,
    pub kind: Kind,
}

/// What a test looks at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum On {
    /// One of the program's own names: its presence is what the analysis settles, instant by instant.
    Emitted(usize),
    /// An input (a built-in signal but `tick`, a button): chosen freely by the world, instant by instant.
    Input(usize),
    /// `tick`: present in every instant.
    Always,
}

/// A test of a signal: `await S`, `abort … when S`, `present S`, ….
#[derive(Debug, Clone, Copy)]
pub(super) struct Test {
    pub on: On,
    /// Where the signal is named (the messages point there).
    pub span: Span,
    pub immediate: bool,
    /// `await 3 S`, `every 2 s`: the test fires at the N-th occurrence, which the analysis does not count (see
    /// `eval.rs`: the count is reached or not, freely, as Esterel v5 treats a counter's test).
    pub counted: bool,
}

/// The statements, as the machine runs them (`step.rs`).
#[derive(Debug)]
pub(super) enum Kind {
    Motion,
    Wait,
    Emit(usize),
    Block(Vec<Node>),
    Repeat {
        count: u32,
        body: Vec<Node>,
    },
    Loop(Vec<Node>),
    Par(Vec<Vec<Node>>),
    Await {
        test: Test,
        /// `within T [else { … }]`: `Some(None)` without an `else`.
        within: Option<Option<Vec<Node>>>,
    },
    Abort {
        body: Vec<Node>,
        test: Test,
        handler: Option<Vec<Node>>,
        weak: bool,
    },
    Suspend {
        body: Vec<Node>,
        test: Test,
    },
    Every {
        test: Test,
        body: Vec<Node>,
    },
    LoopEach {
        body: Vec<Node>,
        test: Test,
    },
    Present {
        test: Test,
        then: Vec<Node>,
        otherwise: Option<Vec<Node>>,
    },
    Pause,
    Halt,
    Sustain(usize),
    /// `trap T { … }`, at this depth among the traps around it (0: outermost).
    Trap {
        depth: usize,
        body: Vec<Node>,
    },
    /// `exit T`: the depth of its trap (none: no trap of that name, which the checker refuses).
    Exit(Option<usize>),
}

/// The lowered program and the names its slots stand for.
#[derive(Debug)]
pub(super) struct Program {
    pub body: Vec<Node>,
    /// The program's own names, by slot.
    pub names: Vec<String>,
    /// The inputs it tests, by index.
    pub inputs: Vec<Signal>,
    /// Every statement's span, by id.
    pub spans: Vec<Span>,
}

struct Lowering {
    names: BTreeMap<String, usize>,
    inputs: BTreeMap<Signal, usize>,
    spans: Vec<Span>,
    /// The names of the traps around the statement being lowered, outermost first.
    traps: Vec<String>,
}

impl Program {
    pub(super) fn lower(body: &[Stmt]) -> Program {
        let mut l = Lowering {
            names: BTreeMap::new(),
            inputs: BTreeMap::new(),
            spans: Vec::new(),
            traps: Vec::new(),
        };
        let body = l.seq(body);
        let mut names = vec![String::new(); l.names.len()];
        for (name, slot) in l.names {
            names[slot] = name;
        }
        let mut inputs = vec![Signal::Builtin(Builtin::Tick); l.inputs.len()];
        for (signal, index) in l.inputs {
            inputs[index] = signal;
        }
        Program {
            body,
            names,
            inputs,
            spans: l.spans,
        }
    }
}

impl Lowering {
    fn slot(&mut self, name: &str) -> usize {
        let next = self.names.len();
        *self.names.entry(name.to_string()).or_insert(next)
    }

    fn test(&mut self, signal: &SignalRef) -> Test {
        let on = match &signal.signal {
            Signal::Emitted(name) => On::Emitted(self.slot(name)),
            Signal::Builtin(Builtin::Tick) => On::Always,
            input => {
                let next = self.inputs.len();
                On::Input(*self.inputs.entry(input.clone()).or_insert(next))
            }
        };
        let counted = match signal.count {
            None | Some(Count::Times(0 | 1)) => false,
            Some(Count::Times(_)) | Some(Count::Seconds(_)) => true,
        };
        Test {
            on,
            span: signal.span,
            immediate: signal.immediate,
            counted,
        }
    }

    fn seq(&mut self, body: &[Stmt]) -> Vec<Node> {
        body.iter().map(|stmt| self.stmt(stmt)).collect()
    }

    fn stmt(&mut self, stmt: &Stmt) -> Node {
        let id = self.spans.len() as u32;
        self.spans.push(stmt.span);
        let kind = self.lower_stmt(&stmt.kind);
        Node {
            id,
            span: stmt.span,
            kind,
        }
    }

    /// One arm per statement of the language: the place a new statement is added.
    fn lower_stmt(&mut self, kind: &StmtKind) -> Kind {
        match kind {
            StmtKind::Motion { .. } => Kind::Motion,
            StmtKind::Wait { .. } => Kind::Wait,
            StmtKind::Emit { name } => Kind::Emit(self.slot(name)),
            StmtKind::Block { body } => Kind::Block(self.seq(body)),
            StmtKind::Repeat { count, body } => Kind::Repeat {
                count: *count,
                body: self.seq(body),
            },
            StmtKind::Loop { body } => Kind::Loop(self.seq(body)),
            StmtKind::Par { branches } => Kind::Par(branches.iter().map(|b| self.seq(b)).collect()),
            StmtKind::Await { signal, within } => Kind::Await {
                test: self.test(signal),
                within: within.as_ref().map(|w| w.handler.as_deref().map(|h| self.seq(h))),
            },
            StmtKind::Abort {
                body,
                signal,
                handler,
                weak,
            } => Kind::Abort {
                test: self.test(signal),
                body: self.seq(body),
                handler: handler.as_deref().map(|h| self.seq(h)),
                weak: *weak,
            },
            StmtKind::Suspend { body, signal } => Kind::Suspend {
                test: self.test(signal),
                body: self.seq(body),
            },
            StmtKind::Every { signal, body } => Kind::Every {
                test: self.test(signal),
                body: self.seq(body),
            },
            StmtKind::LoopEach { body, signal } => Kind::LoopEach {
                test: self.test(signal),
                body: self.seq(body),
            },
            StmtKind::Present {
                signal,
                then,
                otherwise,
            } => Kind::Present {
                test: self.test(signal),
                then: self.seq(then),
                otherwise: otherwise.as_deref().map(|o| self.seq(o)),
            },
            StmtKind::Pause => Kind::Pause,
            StmtKind::Halt => Kind::Halt,
            StmtKind::Sustain { name } => Kind::Sustain(self.slot(name)),
            StmtKind::Trap { name, body } => {
                let depth = self.traps.len();
                self.traps.push(name.clone());
                let body = self.seq(body);
                self.traps.pop();
                Kind::Trap { depth, body }
            }
            StmtKind::Exit { name } => Kind::Exit(self.traps.iter().rposition(|t| t == name)),
        }
    }
}
