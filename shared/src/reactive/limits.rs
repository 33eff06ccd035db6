//! How big a program may be, and how big its numbers. A program is typed by a student on a phone: these
//! bounds are far above any lesson's needs and keep the parser's recursion and the checker's work small.

/// Longest source accepted, in bytes.
pub const MAX_SOURCE_BYTES: usize = 64 * 1024;
/// Deepest nesting of `{ }` blocks.
pub const MAX_DEPTH: usize = 32;
/// Most statements in one program (every statement counts, nested ones too).
pub const MAX_STATEMENTS: usize = 2_000;
/// Longest `wait` or `within`: a day.
pub const MAX_SECONDS: f64 = 86_400.0;
/// Largest `repeat` count.
pub const MAX_REPEAT: u32 = 1_000_000;
/// Most drum turns in one `coil` statement.
pub const MAX_TURNS: f64 = 1_000.0;
/// Largest coordinate or shift, metres (the geometry layer checks the workspace itself).
pub const MAX_COORD_M: f64 = 1_000.0;
/// Deepest nesting of an expression (parentheses, signs, functions, and chains of operations: `1 + 1 + …`
/// counts one a `+`), so that computing one never runs out of stack.
pub const MAX_EXPR_DEPTH: usize = 64;
/// Most states the causality check keeps: past it, the program is refused as too large to check
/// (docs/REACTIVE.md, "Causality").
pub const MAX_CAUSALITY_STATES: usize = 20_000;
/// Most statement reactions the causality check computes (over every instant it tries in every state): its
/// bound on time, counted alike on the server and in the browser.
pub const MAX_CAUSALITY_WORK: u64 = 3_000_000;
/// Most statements the causality check's lowering may make: a local signal's body is lowered twice (its fresh
/// and its resumed incarnation), so nested ones double it at each level; past this the program is refused as too
/// large to check, before any memory is spent on it.
pub const MAX_CAUSALITY_NODES: usize = 100_000;
