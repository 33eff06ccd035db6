//! The program as the constructiveness analysis sees it: the syntax tree with every statement numbered, every
//! signal resolved to a slot (the program's own names) or an input, and every `exit` to the depth of its trap.
//!
//! This is the one place that knows the syntax tree. A new statement gets an arm in [`lower_stmt`] (and a
//! [`Kind`]), and arms in `eval.rs` for how it starts and how it goes on; a new kind of test (a data test, `pre`)
//! is a [`On`] variant.

use std::collections::BTreeMap;

use crate::reactive::ast::{Count, Expr, Signal, SignalRef, Span, Stmt, StmtKind};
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
    /// A read of `?S` (slot `S`): it waits until no emit of S can still come in the instant, i.e. until the
    /// pending slot of S (`Program::pending`) is `Absent`.
    Pending(usize),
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
    /// `signal S { P }`: P lowered twice, each copy with slots of its own for S: `fresh` for the incarnation
    /// started in this instant, `resumed` for the one going on from an earlier instant. Both can be alive in one
    /// instant (a loop's next round meets the last one), never more (a body that ends at once is refused).
    Local {
        fresh: Vec<Node>,
        resumed: Vec<Node>,
    },
    /// An `if` whose condition reads values: its reads of `?T` come first (each waits until T's emits are
    /// settled), then `then` (the [`Kind::If`]) as the statement itself.
    Data {
        reads: Vec<Test>,
        then: Box<Kind>,
    },
    /// `var`, an assignment: instantaneous, no signal.
    Nop,
    /// `if C { … } else { … }`: a data test or `pre(S)`, a free choice (both ways), as Esterel v5 treats data.
    If {
        then: Vec<Node>,
        otherwise: Option<Vec<Node>>,
    },
}

/// The lowered program and the names its slots stand for.
#[derive(Debug)]
pub(super) struct Program {
    pub body: Vec<Node>,
    /// The program's own names, by slot (a local signal's slots have its name too), then once more for the
    /// pending slots: slot `s + signals` is the pending slot of `s` (maybe emitted: an emit of `s` reached
    /// behind an unknown test; never present).
    pub names: Vec<String>,
    /// The inputs it tests, by index.
    pub inputs: Vec<Signal>,
    /// Every statement's span, by id.
    pub spans: Vec<Span>,
}

struct Lowering {
    /// The program-wide names, by spelling.
    globals: BTreeMap<String, usize>,
    /// Every slot's name.
    names: Vec<String>,
    /// The local signals around the statement being lowered, innermost last.
    scopes: Vec<(String, usize)>,
    inputs: BTreeMap<Signal, usize>,
    spans: Vec<Span>,
    /// The names of the traps around the statement being lowered, outermost first.
    traps: Vec<String>,
}

/// How many statements `Program::lower` makes of `body` (saturating): a local signal's body counts twice.
pub(super) fn lowered_size(body: &[Stmt]) -> usize {
    body.iter().fold(0usize, |total, stmt| {
        let inner = stmt
            .children()
            .into_iter()
            .map(lowered_size)
            .fold(0usize, usize::saturating_add);
        let copies = if matches!(stmt.kind, StmtKind::Signal { .. }) {
            2
        } else {
            1
        };
        total.saturating_add(1).saturating_add(inner.saturating_mul(copies))
    })
}

impl Program {
    pub(super) fn lower(body: &[Stmt]) -> Program {
        let mut l = Lowering {
            globals: BTreeMap::new(),
            names: Vec::new(),
            scopes: Vec::new(),
            inputs: BTreeMap::new(),
            spans: Vec::new(),
            traps: Vec::new(),
        };
        let body = l.seq(body);
        let mut names = l.names.clone();
        names.extend(l.names);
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
        if let Some((_, slot)) = self.scopes.iter().rev().find(|(n, _)| n == name) {
            return *slot;
        }
        let next = self.names.len();
        let slot = *self.globals.entry(name.to_string()).or_insert(next);
        if slot == next {
            self.names.push(name.to_string());
        }
        slot
    }

    /// The body of a local signal, with a new slot for it.
    fn local(&mut self, name: &str, body: &[Stmt]) -> Vec<Node> {
        let slot = self.names.len();
        self.names.push(name.to_string());
        self.scopes.push((name.to_string(), slot));
        let body = self.seq(body);
        self.scopes.pop();
        body
    }

    /// The reads of `?T` of these expressions, as tests of T's pending slot.
    fn reads<'a>(&mut self, exprs: impl IntoIterator<Item = &'a Expr>) -> Vec<Test> {
        let mut out = Vec::new();
        for e in exprs {
            e.walk(&mut |e| {
                if let crate::reactive::ast::ExprKind::Value { name } = &e.kind {
                    out.push((name.clone(), e.span));
                }
            });
        }
        out.into_iter()
            .map(|(name, span)| Test {
                on: On::Pending(self.slot(&name)),
                span,
                immediate: true,
                counted: false,
            })
            .collect()
    }

    fn data(&mut self, exprs: Vec<&Expr>, then: Kind) -> Kind {
        let reads = self.reads(exprs);
        if reads.is_empty() {
            then
        } else {
            Kind::Data {
                reads,
                then: Box::new(then),
            }
        }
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
            StmtKind::Signal { name, body } => Kind::Local {
                fresh: self.local(name, body),
                resumed: self.local(name, body),
            },
            // A value never decides a presence: the value's own dependencies are checked apart (`data.rs`).
            StmtKind::EmitValue { name, .. } => Kind::Emit(self.slot(name)),
            StmtKind::Var { .. } | StmtKind::Assign { .. } => Kind::Nop,
            StmtKind::If { cond, then, otherwise } => {
                let kind = Kind::If {
                    then: self.seq(then),
                    otherwise: otherwise.as_deref().map(|o| self.seq(o)),
                };
                self.data(cond.exprs(), kind)
            }
            StmtKind::ComputedMove { .. } => Kind::Motion,
        }
    }
}
