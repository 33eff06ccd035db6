//! Why a running program stopped in an instant: what the checker cannot see before it runs (a division by a
//! variable that is 0, a value read before any was emitted), each naming where it is written.

use super::ast::Span;

crate::tagged_enum! {
    #[serde(rename_all = "snake_case")]
    /// Why a reaction failed at run time: the program ended there, its motions braked. Every error but
    /// `not_constructive` names the expression or statement, whose `at.start` is the line:column to show.
    #[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, thiserror::Error)]
    pub enum RuntimeError {
        /// The instant's signals did not settle (a causality cycle the checker did not see, such as
        /// `emit S(?S + 1)`: `?S` waits for S's emits of the instant, and this one waits for `?S`).
        #[error("the signals of this instant did not settle (a causality cycle)")]
        NotConstructive,
        /// `a / b` with b = 0.
        #[error("{}: division by zero", .at.start)]
        DivisionByZero {
            /// The division.
            at: Span,
        },
        /// `√x` with x < 0.
        #[error("{}: the square root of a negative number", .at.start)]
        SquareRootOfNegative {
            /// The square root.
            at: Span,
        },
        /// A result too large to be a number (beyond about 1.8 × 10³⁰⁸).
        #[error("{}: the result is too large to be a number", .at.start)]
        TooLarge {
            /// The operation.
            at: Span,
        },
        /// `?S` or `pre(?S)` before any `emit S(…)` gave S a value (a local signal starts with none).
        #[error("{}: `{signal}` has no value yet (emit {signal}(…) first)", .at.start)]
        NoValue {
            /// S.
            signal: String,
            /// The read.
            at: Span,
        },
        /// A variable not in scope (the checker refuses such programs; kept so that nothing panics).
        #[error("{}: there is no variable `{name}` here", .at.start)]
        UnknownVariable {
            /// The name.
            name: String,
            /// The use.
            at: Span,
        },
        /// Two different values emitted for one signal in one instant (at the first of the emits in the source).
        #[error("{}: `{signal}` was emitted with two different values in the same instant", .at.start)]
        ValueConflict {
            /// The signal.
            signal: String,
            /// One of the emits.
            at: Span,
        },
        /// A computed coordinate beyond ±1000 m (the host checks the workspace itself when the move starts).
        #[error("{}: a coordinate beyond ±1000 m", .at.start)]
        CoordinateTooLarge {
            /// The coordinate.
            at: Span,
        },
    }
}

impl RuntimeError {
    /// Where in the source the error is (none for `not_constructive`).
    pub fn span(&self) -> Option<Span> {
        match self {
            RuntimeError::NotConstructive => None,
            RuntimeError::DivisionByZero { at }
            | RuntimeError::SquareRootOfNegative { at }
            | RuntimeError::TooLarge { at }
            | RuntimeError::NoValue { at, .. }
            | RuntimeError::UnknownVariable { at, .. }
            | RuntimeError::ValueConflict { at, .. }
            | RuntimeError::CoordinateTooLarge { at } => Some(*at),
        }
    }
}
