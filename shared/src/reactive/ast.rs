//! The syntax tree of a reactive program, with the source span of every statement.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::lang::{Builtin, Lang};

/// A place in the source: 1-based line and column (counted in characters), and the byte offset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize, Deserialize)]
pub struct Pos {
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1, in characters (not bytes).
    pub column: u32,
    /// Byte offset from the start of the source.
    pub offset: usize,
}

/// A stretch of source, from `start` (included) to `end` (excluded).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize, Deserialize)]
pub struct Span {
    /// Where it starts.
    pub start: Pos,
    /// Just after its last character.
    pub end: Pos,
}

impl fmt::Display for Pos {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// A signal: present or absent in each instant.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Signal {
    /// One of the host's input signals (`arrived`, `bump`, …).
    Builtin(Builtin),
    /// `button NAME`: a button on the program's page (an input).
    Button(String),
    /// A name the program itself emits.
    Emitted(String),
}

impl Signal {
    /// True for the signals the host provides; only the program's own names can be emitted.
    pub fn is_input(&self) -> bool {
        !matches!(self, Signal::Emitted(_))
    }

    /// The signal as a program in `lang` writes it (`button red`, `bouton rouge`, `choc`).
    pub fn written(&self, lang: Lang) -> String {
        match self {
            Signal::Builtin(b) => b.word(lang).to_string(),
            Signal::Button(name) => format!("{} {name}", super::lang::Keyword::Button.word(lang)),
            Signal::Emitted(name) => name.clone(),
        }
    }
}

impl fmt::Display for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.written(Lang::En))
    }
}

/// Which way a coil turns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CoilTurn {
    /// Winds the cable in (shorter).
    Wind,
    /// Pays cable out (longer).
    Unwind,
}

/// What a motion statement asks the robot to do. The host plans and checks it (workspace, tension).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Motion {
    /// A straight line to an absolute point (metres).
    MoveTo {
        /// `[x, y, z]`.
        target: [f64; 3],
    },
    /// A straight line shifted from where the platform is when the statement starts (metres).
    MoveBy {
        /// `[dx, dy, dz]`.
        delta: [f64; 3],
    },
    /// A straight line to a saved position.
    Go {
        /// The saved position's name.
        name: String,
    },
    /// One coil turned by itself.
    Coil {
        /// Coil index from 0 (A = 0).
        coil: usize,
        /// Drum turns, signed: positive winds, negative unwinds (`unwind 0.5` is −0.5).
        turns: f64,
    },
}

/// A statement and where it is written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stmt {
    /// What it does.
    pub kind: StmtKind,
    /// The whole statement in the source.
    pub span: Span,
}

/// A signal test and where its name is written (for causality messages).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignalRef {
    /// The signal.
    pub signal: Signal,
    /// Where it is named.
    pub span: Span,
    /// `immediate`: also tested in the instant the statement starts.
    pub immediate: bool,
    /// `await 3 bump`, `every 2 s`: how many occurrences (none: the first one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<Count>,
}

/// How many occurrences a counted test waits for (Esterel's `await 3 S`, `every 2 SECOND`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Count {
    /// The N-th instant in which the signal is present (N ≥ 1).
    Times(u32),
    /// Time as an event: the signal is `tick`, counted for this many seconds (in instants of the host's tick,
    /// rounded up, at least one).
    Seconds(f64),
}

/// The statements of the language.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum StmtKind {
    /// A motion: starts a line on the host, ends in the instant the host says it arrived.
    Motion {
        /// What to do.
        motion: Motion,
    },
    /// Pauses for a duration, counted in instants.
    Wait {
        /// Seconds.
        seconds: f64,
    },
    /// Makes a signal present in this instant.
    Emit {
        /// The program's own name.
        name: String,
    },
    /// `{ … }`: statements in sequence.
    Block {
        /// The statements.
        body: Vec<Stmt>,
    },
    /// `repeat N { … }`.
    Repeat {
        /// How many times.
        count: u32,
        /// The body.
        body: Vec<Stmt>,
    },
    /// `loop { … }`: for ever (until an enclosing abort).
    Loop {
        /// The body.
        body: Vec<Stmt>,
    },
    /// `par { … } and { … }`: all branches run; it ends when the last one has ended.
    Par {
        /// Two or more branches.
        branches: Vec<Vec<Stmt>>,
    },
    /// `await S [within T [else { … }]]`.
    Await {
        /// The awaited signal.
        signal: SignalRef,
        /// The optional timeout.
        within: Option<Within>,
    },
    /// `abort { P } when S [then { Q }]`: strong preemption (`weak abort`: P reacts once more in the killing
    /// instant).
    Abort {
        /// P.
        body: Vec<Stmt>,
        /// S.
        signal: SignalRef,
        /// Q, run only when S preempted P.
        handler: Option<Vec<Stmt>>,
        /// `weak abort`: in the instant S kills P, P still reacts first.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        weak: bool,
    },
    /// `suspend { P } when S`: P frozen in every instant S is present.
    Suspend {
        /// P.
        body: Vec<Stmt>,
        /// S.
        signal: SignalRef,
    },
    /// `every S { P }`: at each S, (re)start P, killing the previous one.
    Every {
        /// S.
        signal: SignalRef,
        /// P.
        body: Vec<Stmt>,
    },
    /// `present S { P } [else { Q }]`: P if S is present in this instant, else Q.
    Present {
        /// S (never `immediate` in the source: a test of this instant always is).
        signal: SignalRef,
        /// P.
        then: Vec<Stmt>,
        /// Q.
        otherwise: Option<Vec<Stmt>>,
    },
    /// `pause`: ends in the next instant.
    Pause,
    /// `halt`: never ends (until an enclosing abort or trap exit kills it).
    Halt,
    /// `sustain NAME`: emits NAME in every instant, never ends.
    Sustain {
        /// The program's own name.
        name: String,
    },
    /// `loop { P } each S`: starts P, and at each later S kills what is left of P and starts it again.
    LoopEach {
        /// P.
        body: Vec<Stmt>,
        /// S.
        signal: SignalRef,
    },
    /// `trap T { P }`: P, until an `exit T` inside it; the exit ends the trap in that instant.
    Trap {
        /// T.
        name: String,
        /// P.
        body: Vec<Stmt>,
    },
    /// `exit T`: leaves the enclosing `trap T` in this instant (other `par` branches react, then are killed).
    Exit {
        /// T.
        name: String,
    },
    /// `signal S { P }`: a signal of P's own, named S inside P only (it hides a signal S of the program there),
    /// fresh each time the statement starts: absent, with no value, whatever an earlier round did with it.
    Signal {
        /// S.
        name: String,
        /// P.
        body: Vec<Stmt>,
    },
    /// `emit NAME(value)`: makes the signal present in this instant, carrying a number (`?NAME` reads it).
    EmitValue {
        /// The program's own name.
        name: String,
        /// The number, computed when the statement runs.
        value: Expr,
    },
    /// `var NAME = value`: a variable, visible in the rest of its block, fresh each time its block starts.
    Var {
        /// The variable's name.
        name: String,
        /// Its first value (computed before the variable exists: `var n = n + 1` reads an outer `n`).
        value: Expr,
    },
    /// `NAME = value`: gives a variable a new value.
    Assign {
        /// The variable.
        name: String,
        /// The new value.
        value: Expr,
    },
    /// `if C { P } [else { Q }]`: P if the condition holds in this instant, else Q. (`if S { … }` with a signal
    /// alone is a [`StmtKind::Present`].)
    If {
        /// C.
        cond: Cond,
        /// P.
        then: Vec<Stmt>,
        /// Q.
        otherwise: Option<Vec<Stmt>>,
    },
    /// `move to (x, y, z)` or `move by (dx, dy, dz)` with coordinates computed in the instant it starts
    /// (`move to (1.5, 1.5, ?height)`); with numbers only, the parser makes a [`StmtKind::Motion`].
    ComputedMove {
        /// `move by`: a shift from where the platform is; `move to`: a point.
        relative: bool,
        /// The three coordinates, metres.
        point: [Expr; 3],
    },
}

/// A number computed while the program runs (`n + 1`, `?height`, `√(x × x + 1)`), and where it is written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Expr {
    /// What it computes.
    pub kind: ExprKind,
    /// Where it is written (a run-time error names it).
    pub span: Span,
}

/// The kinds of number expressions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum ExprKind {
    /// A number as written.
    Number {
        /// Its value (finite).
        value: f64,
    },
    /// A variable's value.
    Var {
        /// The variable.
        name: String,
    },
    /// `?S`: the value S carries: the one emitted in this instant, else the last one emitted before.
    Value {
        /// The program's own signal name.
        name: String,
    },
    /// `pre(?S)`: the value S carried at the end of the previous instant.
    PreValue {
        /// The program's own signal name.
        name: String,
    },
    /// `-e`.
    Neg {
        /// e.
        operand: Box<Expr>,
    },
    /// `a + b`, `a - b`, `a × b`, `a ÷ b`.
    Binary {
        /// The operation.
        op: BinOp,
        /// a.
        left: Box<Expr>,
        /// b.
        right: Box<Expr>,
    },
    /// `√e`, `sqrt(e)`, `min(a, b, …)`, `max(a, b, …)`.
    Call {
        /// Which.
        function: Function,
        /// The arguments (one for `sqrt`, two or more for `min` and `max`).
        args: Vec<Expr>,
    },
}

/// The four operations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BinOp {
    /// `+`.
    Add,
    /// `-` or `−`.
    Sub,
    /// `*` or `×`.
    Mul,
    /// `/` or `÷`.
    Div,
}

/// The functions an expression may call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Function {
    /// `sqrt(e)`, `racine(e)`, `√e`.
    Sqrt,
    /// `min(a, b, …)`.
    Min,
    /// `max(a, b, …)`.
    Max,
}

impl Function {
    /// Every function.
    pub const ALL: [Function; 3] = [Function::Sqrt, Function::Min, Function::Max];

    /// The function's name in `lang` (the parser takes either).
    pub fn word(self, lang: Lang) -> &'static str {
        match (self, lang) {
            (Function::Sqrt, Lang::En) => "sqrt",
            (Function::Sqrt, Lang::Fr) => "racine",
            (Function::Min, _) => "min",
            (Function::Max, _) => "max",
        }
    }
}

/// A condition of `if`, tested in the instant the statement runs, and where it is written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cond {
    /// What it tests.
    pub kind: CondKind,
    /// Where it is written.
    pub span: Span,
}

/// The kinds of conditions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum CondKind {
    /// `a < b`, `a ≤ b`, `a = b`, … (equality up to a billionth: `0.1 + 0.2 = 0.3` holds).
    Compare {
        /// The comparison.
        op: CmpOp,
        /// a.
        left: Expr,
        /// b.
        right: Expr,
    },
    /// `pre(S)`: S was present in the previous instant (false in the first instant, and in the first instant
    /// of a fresh local signal).
    Pre {
        /// S (any signal, inputs too).
        signal: SignalRef,
    },
}

/// The comparisons.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CmpOp {
    /// `<`.
    Lt,
    /// `<=` or `≤`.
    Le,
    /// `>`.
    Gt,
    /// `>=` or `≥`.
    Ge,
    /// `=` or `==`.
    Eq,
    /// `!=` or `≠`.
    Ne,
}

impl CmpOp {
    /// The sign the pretty-printer writes.
    pub fn sign(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
            CmpOp::Eq => "==",
            CmpOp::Ne => "!=",
        }
    }
}

impl Expr {
    /// The sub-expressions, in source order.
    pub fn children(&self) -> Vec<&Expr> {
        match &self.kind {
            ExprKind::Number { .. } | ExprKind::Var { .. } | ExprKind::Value { .. } | ExprKind::PreValue { .. } => {
                vec![]
            }
            ExprKind::Neg { operand } => vec![operand],
            ExprKind::Binary { left, right, .. } => vec![left, right],
            ExprKind::Call { args, .. } => args.iter().collect(),
        }
    }

    /// Calls `visit` on this expression and every one inside it, outer ones first.
    pub fn walk<'a>(&'a self, visit: &mut impl FnMut(&'a Expr)) {
        visit(self);
        for child in self.children() {
            child.walk(visit);
        }
    }

    /// The signals whose value this expression reads in the instant it is computed (`?S`, not `pre(?S)`):
    /// for a causality analysis, a read of `?S` waits for every `emit S(…)` of the instant, as a test of S does.
    pub fn reads_now(&self) -> Vec<&str> {
        let mut out = Vec::new();
        self.walk(&mut |e| {
            if let ExprKind::Value { name } = &e.kind {
                out.push(name.as_str());
            }
        });
        out
    }
}

impl Cond {
    /// The expressions of the condition.
    pub fn exprs(&self) -> Vec<&Expr> {
        match &self.kind {
            CondKind::Compare { left, right, .. } => vec![left, right],
            CondKind::Pre { .. } => vec![],
        }
    }
}

/// The timeout of `await S within T else { … }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Within {
    /// T, seconds.
    pub seconds: f64,
    /// Run when T ran out before S came (none: the await just ends).
    pub handler: Option<Vec<Stmt>>,
}

/// A whole program: the statements of its top level, in sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Program {
    /// The top-level statements.
    pub body: Vec<Stmt>,
}

impl Stmt {
    /// The nested statement lists (bodies, branches, handlers), in source order.
    pub fn children(&self) -> Vec<&[Stmt]> {
        match &self.kind {
            StmtKind::Motion { .. }
            | StmtKind::Wait { .. }
            | StmtKind::Emit { .. }
            | StmtKind::Pause
            | StmtKind::Halt
            | StmtKind::Sustain { .. }
            | StmtKind::Exit { .. }
            | StmtKind::EmitValue { .. }
            | StmtKind::Var { .. }
            | StmtKind::Assign { .. }
            | StmtKind::ComputedMove { .. } => vec![],
            StmtKind::Signal { body, .. } => vec![body],
            StmtKind::If { then, otherwise, .. } => {
                std::iter::once(then.as_slice()).chain(otherwise.as_deref()).collect()
            }
            StmtKind::Block { body }
            | StmtKind::Repeat { body, .. }
            | StmtKind::Loop { body }
            | StmtKind::Suspend { body, .. }
            | StmtKind::Every { body, .. }
            | StmtKind::LoopEach { body, .. }
            | StmtKind::Trap { body, .. } => vec![body],
            StmtKind::Present { then, otherwise, .. } => {
                std::iter::once(then.as_slice()).chain(otherwise.as_deref()).collect()
            }
            StmtKind::Par { branches } => branches.iter().map(Vec::as_slice).collect(),
            StmtKind::Await { within, .. } => within.iter().filter_map(|w| w.handler.as_deref()).collect(),
            StmtKind::Abort { body, handler, .. } => {
                std::iter::once(body.as_slice()).chain(handler.as_deref()).collect()
            }
        }
    }

    /// The name this statement emits (`emit NAME`, `emit NAME(v)`, `sustain NAME`), if any.
    pub fn emits(&self) -> Option<&str> {
        match &self.kind {
            StmtKind::Emit { name } | StmtKind::Sustain { name } | StmtKind::EmitValue { name, .. } => Some(name),
            _ => None,
        }
    }

    /// True for the statements that start a motion (`move`, `go`, `coil`, a computed `move`).
    pub fn is_motion(&self) -> bool {
        matches!(self.kind, StmtKind::Motion { .. } | StmtKind::ComputedMove { .. })
    }

    /// The expressions this statement computes itself (not those of nested statements), in source order.
    pub fn exprs(&self) -> Vec<&Expr> {
        match &self.kind {
            StmtKind::EmitValue { value, .. } | StmtKind::Var { value, .. } | StmtKind::Assign { value, .. } => {
                vec![value]
            }
            StmtKind::If { cond, .. } => cond.exprs(),
            StmtKind::ComputedMove { point, .. } => point.iter().collect(),
            _ => vec![],
        }
    }

    /// The signal this statement tests, if any.
    pub fn tested(&self) -> Option<&SignalRef> {
        match &self.kind {
            StmtKind::Await { signal, .. }
            | StmtKind::Abort { signal, .. }
            | StmtKind::Suspend { signal, .. }
            | StmtKind::Every { signal, .. }
            | StmtKind::Present { signal, .. }
            | StmtKind::LoopEach { signal, .. } => Some(signal),
            _ => None,
        }
    }
}

/// Calls `visit` on every statement of `body`, parents before children, in source order.
pub fn walk<'a>(body: &'a [Stmt], visit: &mut impl FnMut(&'a Stmt)) {
    for stmt in body {
        visit(stmt);
        for child in stmt.children() {
            walk(child, visit);
        }
    }
}
