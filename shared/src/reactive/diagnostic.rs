//! What the parser and the checker say about a program: a code with its arguments and a place, never a
//! sentence. The app turns a [`Code`] into English or French; [`Display`](fmt::Display) is English, for logs.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::ast::{Pos, Signal, Span};
use super::lang::{Keyword, Lang};

/// An error refuses the program; a warning lets it run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The program cannot run.
    Error,
    /// Probably a mistake, but the program can run.
    Warning,
}

/// One message about a program, at a place in its source.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// Where (`span.start` is the line:column to show).
    pub span: Span,
    /// What, with its arguments.
    pub code: Code,
}

impl Diagnostic {
    pub(crate) fn error(span: Span, code: Code) -> Self {
        Diagnostic {
            severity: Severity::Error,
            span,
            code,
        }
    }

    pub(crate) fn warning(span: Span, code: Code) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            span,
            code,
        }
    }

    /// True when this diagnostic refuses the program.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

crate::tagged_enum! {
    #[serde(tag = "kind", content = "keyword", rename_all = "snake_case")]
    /// What the parser expected where it found something else.
    #[derive(Debug, Clone, PartialEq, Eq)]
    pub enum Expected {
        /// The start of a statement (`move`, `wait`, `par`, …).
        Statement,
        /// One keyword (shown in the user's language).
        Keyword(Keyword),
        /// A number.
        Number,
        /// A signal name, `button NAME` or a built-in.
        Signal,
        /// A name (for `emit`, `button`).
        Name,
        /// A quoted name, `"home"`.
        QuotedName,
        /// `s` or `ms`.
        TimeUnit,
        /// A coil letter, `A`.
        CoilLetter,
        /// `wind` or `unwind`.
        WindOrUnwind,
        /// `to` or `by` after `move`.
        ToOrBy,
        /// `{`.
        OpenBrace,
        /// `}`.
        CloseBrace,
        /// `(`.
        OpenParen,
        /// `)`.
        CloseParen,
        /// `,`.
        Comma,
        /// A new line or `;` between two statements.
        StatementEnd,
        /// `at` (`à`) between a timed input's signal and its time.
        At,
        /// A number expression: a number, a variable, `?S`, `(`, `-`, `√`, a function.
        Expression,
        /// A condition: a comparison (`n > 2`), `pre(S)`, or a signal alone.
        Condition,
        /// `=` after `var NAME`.
        Equals,
    }
}

crate::tagged_enum! {
    #[serde(tag = "kind", content = "text", rename_all = "snake_case")]
    /// What the parser found instead.
    #[derive(Debug, Clone, PartialEq, Eq)]
    pub enum Found {
        /// The source ended.
        EndOfProgram,
        /// A word or a character, as written.
        Text(String),
    }
}

/// Which repeating construct a message is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LoopKind {
    /// `loop { }`.
    Loop,
    /// `repeat N { }`.
    Repeat,
}

/// Why a causality cycle's signals cannot be settled (for the message; the rule is the same).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CycleKind {
    /// No presence of the signals is consistent (`present S else emit S`: S present only if absent).
    NoAnswer,
    /// Several are (`present S then emit S`: present and absent both hold); nothing decides.
    SeveralAnswers,
    /// Exactly one is, but it can only be found by guessing it first (`present S then emit S else emit S`).
    OnlyByGuessing,
    /// Too many signals are tangled to tell which (more than a dozen).
    Tangled,
}

/// A causality refusal's explanation ([`Code::CausalityCycle`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Cycle {
    /// The signal tested at the refusal's place (the first of the cycle).
    pub signal: String,
    /// The signals of the cycle after `signal`, ending with `signal` (`[s]`: s depends on itself).
    pub through: Vec<String>,
    /// What goes wrong: no consistent answer, several, or one that only a guess finds.
    pub kind: CycleKind,
    /// The cycle, one link per signal: where it is tested and the emit that test decides.
    pub links: Vec<CycleLink>,
    /// Where the program is paused when the instant starts (empty: the program's first instant).
    pub waiting_at: Vec<Pos>,
    /// The instants before, from the start, that lead there (empty: none).
    pub before: Vec<ExampleInstant>,
    /// The instant in which it happens.
    pub instant: ExampleInstant,
}

/// One link of a causality cycle: `tested` is tested at `test_at`, and that decides whether the emit of
/// `emitted` at `emit_at` runs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct CycleLink {
    /// The signal tested.
    pub tested: String,
    /// Where.
    pub test_at: Pos,
    /// The signal whose emit depends on the test.
    pub emitted: String,
    /// Where that emit is.
    pub emit_at: Pos,
}

/// An instant of a causality refusal's example: the inputs present (every other input absent) and what
/// happened in it at the program's statements.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ExampleInstant {
    /// The input signals present (`bump`, `button red`), sorted.
    pub inputs: Vec<Signal>,
    /// What ends or fires at the program's statements, in source order.
    pub events: Vec<ExampleEvent>,
}

crate::tagged_enum! {
    #[serde(tag = "event", rename_all = "snake_case")]
    /// Something that happens at a statement in an example instant (what the checker does not count itself).
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum ExampleEvent {
        /// The motion at `at` arrives.
        Arrives {
            /// The motion statement.
            at: Pos,
        },
        /// The `wait` at `at` ends.
        WaitEnds {
            /// The wait.
            at: Pos,
        },
        /// The counted test at `at` (`await 3 S`, `every 2 s`) reaches its count.
        CountReached {
            /// The signal's place in the statement.
            at: Pos,
        },
        /// The `within` of the `await` at `at` runs out.
        TimesOut {
            /// The await.
            at: Pos,
        },
        /// The `repeat` at `at` ends its last round.
        LastRound {
            /// The repeat.
            at: Pos,
        },
        /// The condition of the `if` at `at` holds (a test of values or of `pre`, free for the analysis).
        Holds {
            /// The if.
            at: Pos,
        },
    }
}

crate::tagged_enum! {
    #[serde(tag = "code", rename_all = "snake_case")]
    /// Every message, with its arguments. Translations key on the variant name (`snake_case` in JSON).
    #[derive(Debug, Clone, PartialEq)]
    pub enum Code {
        // --- syntax
        /// Something else was found where `expected` must be.
        Expected {
            /// What must come here.
            expected: Expected,
            /// What is there.
            found: Found,
        },
        /// A `"` with no closing `"` on its line.
        UnclosedString,
        /// A `{` never closed (the span is the `{`).
        UnclosedBrace,
        /// A number too big to be a number (`1e999`).
        NumberNotFinite,
        /// `repeat 2.5`: a count must be a whole number.
        NotAWholeNumber,
        /// `await 0 bump`: a count of occurrences must be at least 1.
        CountZero,
        /// A number above what the statement allows.
        NumberTooLarge {
            /// The largest value allowed.
            max: f64,
        },
        /// A duration or turn count below zero (`wait -1 s`, `wind -0.5`: write `unwind 0.5`).
        Negative,
        /// `coil Z`: no such coil letter.
        UnknownCoil {
            /// The letter written.
            name: String,
        },
        /// `go ""`.
        EmptyName,
        /// The source is longer than [`MAX_SOURCE_BYTES`](super::limits::MAX_SOURCE_BYTES).
        SourceTooLong {
            /// The limit, in bytes.
            max_bytes: usize,
        },
        /// Blocks nested deeper than [`MAX_DEPTH`](super::limits::MAX_DEPTH).
        TooDeep {
            /// The limit.
            max: usize,
        },
        /// More statements than [`MAX_STATEMENTS`](super::limits::MAX_STATEMENTS).
        TooManyStatements {
            /// The limit.
            max: usize,
        },
        /// A timed input names a signal the program emits: only inputs can be given.
        NotAnInput {
            /// The name.
            name: String,
        },
        // --- checks
        /// `emit bump`: input signals come from the host, a program emits only its own names.
        EmitInput {
            /// The signal.
            signal: Signal,
        },
        /// A `loop` or `repeat` whose body can end in the instant it starts: the instant would never end.
        InstantaneousLoop {
            /// Which construct.
            kind: LoopKind,
        },
        /// `exit T` outside every `trap T { … }`.
        UnknownTrap {
            /// T.
            name: String,
        },
        /// Two `par` branches can both be moving in one instant (one robot moves one way at a time).
        ConcurrentMotions {
            /// Where the other branch's motion is.
            other: Pos,
        },
        /// The program is not constructive: in an instant it can reach, whether the signals of a cycle are
        /// present cannot be settled from what is known, without guessing (Esterel's causality error). The span is
        /// the first test of the cycle.
        CausalityCycle(Box<Cycle>),
        /// The causality check gave up: the program can be in too many states to look at every one within the
        /// check's bound ([`MAX_CAUSALITY_STATES`](super::limits::MAX_CAUSALITY_STATES),
        /// [`MAX_CAUSALITY_WORK`](super::limits::MAX_CAUSALITY_WORK)). The span is a test of one of `signals`.
        CausalityTooLarge {
            /// The states looked at before it stopped.
            states: usize,
            /// The signals that could depend on themselves (what the check had to settle).
            signals: Vec<String>,
        },
        // --- warnings
        /// A name is awaited but nothing emits it.
        NeverEmitted {
            /// The name.
            name: String,
        },
        // --- values (after the warning above so that older codes keep their place)
        /// A variable used or changed where no `var NAME` is in scope (before its `var`, or outside its block).
        UnknownVariable {
            /// The name.
            name: String,
        },
        /// `foo(…)` in an expression: not one of `sqrt`, `min`, `max`, `pre`.
        UnknownFunction {
            /// The name written.
            name: String,
        },
        /// `?bump`: the robot's signals and the buttons carry no value; only the program's own names do.
        InputValue {
            /// The signal.
            signal: Signal,
        },
        /// A division by zero in numbers written in the program (`move to (1 / 0, …)`).
        DivisionByZero,
        /// The square root of a negative number written in the program.
        SquareRootOfNegative,
        /// A variable changed in one branch of a `par` and used in another: the result would depend on which
        /// branch runs first (branches share values through signals: `emit S(v)`, `?S`).
        SharedVariable {
            /// The variable.
            name: String,
            /// Where the other branch uses or changes it.
            other: Pos,
        },
        /// `if n { … }` (or `await n`) where `n` is a variable and nothing emits a signal `n`: a condition compares
        /// a value (`if n > 0`).
        VariableNotSignal {
            /// The name.
            name: String,
        },
        /// A signal's value depends on itself in one instant (`emit s(?s + 1)`, or through a variable): no value can
        /// be settled. `through`: the signals of the cycle after `signal`, ending with it.
        ValueCycle {
            /// The signal whose value is read at the refusal's place.
            signal: String,
            /// The cycle.
            through: Vec<String>,
        },
    }
}

impl fmt::Display for Expected {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expected::Statement => f.write_str("a statement"),
            Expected::Keyword(k) => write!(f, "`{}`", k.word(Lang::En)),
            Expected::Number => f.write_str("a number"),
            Expected::Signal => f.write_str("a signal"),
            Expected::Name => f.write_str("a name"),
            Expected::QuotedName => f.write_str("a name in quotes"),
            Expected::TimeUnit => f.write_str("`s` or `ms`"),
            Expected::CoilLetter => f.write_str("a coil letter"),
            Expected::WindOrUnwind => f.write_str("`wind` or `unwind`"),
            Expected::ToOrBy => f.write_str("`to` or `by`"),
            Expected::OpenBrace => f.write_str("`{`"),
            Expected::CloseBrace => f.write_str("`}`"),
            Expected::OpenParen => f.write_str("`(`"),
            Expected::CloseParen => f.write_str("`)`"),
            Expected::Comma => f.write_str("`,`"),
            Expected::StatementEnd => f.write_str("a new line or `;`"),
            Expected::At => f.write_str("`at`"),
            Expected::Expression => f.write_str("a number, a variable or `?signal`"),
            Expected::Condition => f.write_str("a condition (`n > 2`, `pre(S)`, a signal)"),
            Expected::Equals => f.write_str("`=`"),
        }
    }
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Found::EndOfProgram => f.write_str("the end of the program"),
            Found::Text(t) => write!(f, "`{t}`"),
        }
    }
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Code::Expected { expected, found } => write!(f, "expected {expected}, found {found}"),
            Code::UnclosedString => f.write_str("this quote is never closed on its line"),
            Code::UnclosedBrace => f.write_str("this `{` is never closed"),
            Code::NumberNotFinite => f.write_str("this number is too large to be a number"),
            Code::NotAWholeNumber => f.write_str("a count must be a whole number"),
            Code::CountZero => f.write_str("a count of occurrences must be at least 1"),
            Code::NumberTooLarge { max } => write!(f, "this number is above the largest allowed, {max}"),
            Code::Negative => f.write_str("this number must not be negative"),
            Code::UnknownCoil { name } => write!(f, "there is no coil `{name}`"),
            Code::EmptyName => f.write_str("the name is empty"),
            Code::SourceTooLong { max_bytes } => write!(f, "the program is longer than {max_bytes} bytes"),
            Code::TooDeep { max } => write!(f, "blocks are nested more than {max} deep"),
            Code::TooManyStatements { max } => write!(f, "the program has more than {max} statements"),
            Code::NotAnInput { name } => {
                write!(
                    f,
                    "`{name}` is not an input signal; inputs are the robot's signals and `button NAME`"
                )
            }
            Code::EmitInput { signal } => {
                write!(
                    f,
                    "`{signal}` comes from the robot or the page; a program can only emit its own names"
                )
            }
            Code::InstantaneousLoop { kind } => {
                let word = match kind {
                    LoopKind::Loop => "loop",
                    LoopKind::Repeat => "repeat",
                };
                write!(f, "the body of this `{word}` can end in the instant it starts, so the instant would never end (add a `wait` or an `await`)")
            }
            Code::UnknownTrap { name } => write!(f, "there is no `trap {name}` around this `exit {name}`"),
            Code::ConcurrentMotions { other } => {
                write!(
                    f,
                    "this motion can run at the same time as the one at {other}, in another `par` branch"
                )
            }
            Code::CausalityCycle(cycle) => {
                let Cycle {
                    through,
                    kind,
                    links,
                    waiting_at,
                    before,
                    instant,
                    ..
                } = &**cycle;
                let names = through.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ");
                let kind = match kind {
                    CycleKind::NoAnswer => "no answer is consistent",
                    CycleKind::SeveralAnswers => "present and absent are both consistent, nothing decides",
                    CycleKind::OnlyByGuessing => "only a guess finds the one consistent answer",
                    CycleKind::Tangled => "too many signals are tangled",
                };
                write!(
                    f,
                    "whether {names} is present cannot be settled in the instant without guessing ({kind}): "
                )?;
                let links: Vec<String> = links
                    .iter()
                    .map(|l| {
                        format!(
                            "`{}` tested at {} decides the emit of `{}` at {}",
                            l.tested, l.test_at, l.emitted, l.emit_at
                        )
                    })
                    .collect();
                write!(f, "{}; it happens ", links.join(", and "))?;
                if waiting_at.is_empty() {
                    f.write_str("in the first instant")?;
                } else {
                    let at: Vec<String> = waiting_at.iter().map(Pos::to_string).collect();
                    write!(f, "when the program is at {}", at.join(", "))?;
                    let steps: Vec<String> = before.iter().map(ExampleInstant::english).collect();
                    write!(f, " (after {})", steps.join(", then "))?;
                }
                write!(f, ", in an instant with {}", instant.english())
            }
            Code::CausalityTooLarge { states, signals } => write!(
                f,
                "the program is too large for the causality check: it stopped after {states} states, before \
                 it could settle {}",
                signals.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ")
            ),
            Code::NeverEmitted { name } => {
                write!(f, "nothing emits `{name}` (a button is written `button {name}`)")
            }
            Code::ValueCycle { signal, through } => write!(
                f,
                "the value of `{signal}` depends on itself in the instant (through {}): no value can be settled",
                through.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ")
            ),
            Code::UnknownVariable { name } => {
                write!(f, "there is no variable `{name}` here (declare it first: `var {name} = 0`)")
            }
            Code::UnknownFunction { name } => {
                write!(f, "there is no function `{name}`: the functions are sqrt, min, max and pre")
            }
            Code::InputValue { signal } => write!(
                f,
                "`{signal}` carries no value: only the program's own signals do (`emit height(0.8)`, `?height`)"
            ),
            Code::DivisionByZero => f.write_str("division by zero"),
            Code::SquareRootOfNegative => f.write_str("the square root of a negative number"),
            Code::SharedVariable { name, other } => write!(
                f,
                "the variable `{name}` is changed in one branch of this `par` and used in another, at {other}: share values between branches with a signal (`emit S(v)`, `?S`)"
            ),
            Code::VariableNotSignal { name } => write!(
                f,
                "`{name}` is a variable, not a signal: a condition compares it (`if {name} > 0`)"
            ),
        }
    }
}

impl ExampleInstant {
    /// "bump, the wait at 3:1 ends" / "no input", for logs.
    fn english(&self) -> String {
        let mut parts: Vec<String> = self.inputs.iter().map(|s| format!("`{s}`")).collect();
        parts.extend(self.events.iter().map(|e| match e {
            ExampleEvent::Arrives { at } => format!("the motion at {at} arriving"),
            ExampleEvent::WaitEnds { at } => format!("the wait at {at} ending"),
            ExampleEvent::CountReached { at } => format!("the count at {at} reached"),
            ExampleEvent::TimesOut { at } => format!("the timeout at {at} running out"),
            ExampleEvent::LastRound { at } => format!("the last round of the repeat at {at}"),
            ExampleEvent::Holds { at } => format!("the condition of the if at {at} holding"),
        }));
        if parts.is_empty() {
            "no input".to_string()
        } else {
            parts.join(" and ")
        }
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{}: {what}: {}", self.span.start, self.code)
    }
}
