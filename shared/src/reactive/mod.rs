//! Reactive robot programs: a small synchronous language in the style of Esterel and HipHop
//! (`await`, `abort`, `weak abort`, `suspend`, `every`, `par`, `present`, `trap`/`exit`, `sustain`, `loop … each`,
//! counted and timed tests, local signals, `pre`, valued signals, variables and arithmetic), with English and
//! French keywords.
//!
//! Pure and WASM-compatible: no I/O, no threads, no clock. The host (the server's motion service, or the
//! browser's [`dry_run`]) calls [`Machine::react`] once per tick, gives the signals of that instant and
//! carries out the [`Command`]s. The language and its semantics are described in `docs/REACTIVE.md`.
//!
//! ```
//! use cablebot_shared::reactive::{compile, Inputs, Machine, DEFAULT_TICK_S};
//! let program = compile("emit hello\nwait 20 ms").expect("a valid program");
//! let mut machine = Machine::new(&program, DEFAULT_TICK_S).expect("a valid tick");
//! let first = machine.react(&Inputs::none());
//! assert!(first.present.iter().any(|s| s.to_string() == "hello"));
//! assert!(machine.react(&Inputs::none()).ended);
//! ```

#[cfg(all(test, not(target_arch = "wasm32")))]
mod arbitrary;
pub mod ast;
pub mod check;
pub mod command;
mod constructive;
pub mod diagnostic;
pub mod dry_run;
pub mod examples;
mod expr;
pub mod help;
pub mod lang;
mod lexer;
pub mod limits;
pub mod machine;
pub mod parser;
pub mod pretty;
mod runtime_error;
mod signal_syntax;
mod step;
pub mod timed_inputs;

pub use ast::{
    BinOp, CmpOp, CoilTurn, Cond, CondKind, Count, Expr, ExprKind, Function, Motion, Pos, Program, Signal, SignalRef,
    Span, Stmt, StmtKind, Within,
};
pub use check::{check, compile, CheckedProgram};
pub use command::{Command, MotionId};
pub use diagnostic::{
    Code, Cycle, CycleKind, CycleLink, Diagnostic, ExampleEvent, ExampleInstant, Expected, Found, LoopKind, Severity,
};
pub use dry_run::{
    dry_run, dry_run_with, DryRun, DryRunError, DryRunHost, DryRunOptions, InstantTrace, MoveOutcome, PlannedMove,
    TimedSignal,
};
pub use lang::{Builtin, Keyword, Lang};
pub use machine::{Inputs, Machine, MachineError, Reaction, RuntimeError, SignalValue, VariableValue, DEFAULT_TICK_S};
pub use parser::parse;
pub use pretty::pretty;
pub use timed_inputs::parse_timed_signals;

#[cfg(test)]
mod semantics_tests;
#[cfg(test)]
mod values_tests;
