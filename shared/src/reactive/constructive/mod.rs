//! Causality: Esterel's rule, **constructiveness** (Berry, *The Constructive Semantics of Pure Esterel*).
//!
//! A program is accepted when, in every state it can reach and for every input, the presence of every signal
//! in the instant can be established by propagating facts, without guessing: a signal is present as soon as an
//! emit of it is sure to run; absent as soon as no emit of it can run any more; a test runs its branch once its
//! signal is known. When the facts run out with a signal still unknown, the program is refused, and the
//! refusal explains: the signals of the cycle, the lines that test and emit them, an instant in which it
//! happens and how the program gets there ([`explain`]).
//!
//! How: an explicit exploration of the reachable states ([`explore`]), each instant settled by Berry's
//! must/can fixpoint over three-valued signals ([`eval`]) on the program lowered to a numbered tree ([`ir`]).
//! Counts (the instants of a `wait`, `await 3 S`, a `repeat`'s rounds, timeouts) and motion arrivals are
//! free choices, as inputs are, so the states are few and the verdict does not depend on the host's tick.
//! The exploration is bounded ([`MAX_CAUSALITY_STATES`], [`MAX_CAUSALITY_WORK`]): past the bound the program is
//! refused as too large to check, never checked for ever. A textual shortcut ([`quick`]) accepts at once the
//! programs in which no signal can even textually depend on itself.
//!
//! Pure: no I/O, no clock; the server and the browser (WASM) give the same verdict.

mod data;
mod eval;
mod explain;
mod explore;
mod ir;
mod quick;

use crate::reactive::ast::{Span, Stmt};
use crate::reactive::diagnostic::{Code, Diagnostic};
use crate::reactive::limits::{MAX_CAUSALITY_NODES, MAX_CAUSALITY_STATES, MAX_CAUSALITY_WORK};

pub(crate) use explore::Bound;

/// The bound the checker uses.
pub(crate) const BOUND: Bound = Bound {
    states: MAX_CAUSALITY_STATES,
    work: MAX_CAUSALITY_WORK,
};

/// What the analysis found, for tests and benches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// No signal can textually depend on itself: nothing to explore.
    Quick,
    /// Every reachable state explored (`states` of them, with the start): constructive.
    Explored { states: usize },
    /// Refused (not constructive, or too large to check).
    Refused,
}

/// Checks that the program is constructive; the refusals go to `out`. `force` explores even what the textual
/// shortcut clears (tests).
pub(crate) fn analyse(program: &[Stmt], bound: Bound, force: bool, out: &mut Vec<Diagnostic>) -> Outcome {
    if !data::check(program, out) {
        return Outcome::Refused;
    }
    let cyclic = quick::cyclic_tests(program);
    if cyclic.is_empty() && !force {
        return Outcome::Quick;
    }
    let verdict = if ir::lowered_size(program) > MAX_CAUSALITY_NODES {
        None
    } else {
        let lowered = ir::Program::lower(program);
        Some((explore::explore(&lowered, bound), lowered))
    };
    match verdict {
        Some((explore::Verdict::Constructive { states }, _)) => Outcome::Explored { states },
        Some((explore::Verdict::NotConstructive(failure), lowered)) => {
            out.push(explain::diagnostic(&lowered, &failure));
            Outcome::Refused
        }
        Some((explore::Verdict::TooLarge { states }, _)) => too_large(program, cyclic, states, out),
        // Too many nested local signals to lower at all.
        None => too_large(program, cyclic, 0, out),
    }
}

/// The refusal of a program too large to check, at its first cyclic test.
fn too_large(program: &[Stmt], cyclic: Vec<(String, Span)>, states: usize, out: &mut Vec<Diagnostic>) -> Outcome {
    let span = cyclic
        .first()
        .map(|(_, span)| *span)
        .or_else(|| program.first().map(|s| s.span))
        .unwrap_or_default();
    out.push(Diagnostic::error(
        span,
        Code::CausalityTooLarge {
            states,
            signals: cyclic.into_iter().map(|(name, _)| name).collect(),
        },
    ));
    Outcome::Refused
}

/// The checker's call: refusals to `out`.
pub(crate) fn check(program: &[Stmt], out: &mut Vec<Diagnostic>) {
    analyse(program, BOUND, false, out);
}

#[cfg(test)]
mod tests;
