//! What a running program asks of the host in one instant (the motion commands), and the numbers its motions
//! go by: the words shared by the machine that reacts and the steps that make its reaction.

use serde::{Deserialize, Serialize};

use super::ast::{Motion, Span};

/// A motion started by the program, numbered from 0 in the order they start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct MotionId(pub u32);

/// What the host must do with the robot in this instant. Within one reaction the commands come in this
/// order: brakes, pauses, resumes, starts (a brake and a start in one instant: stop the old line first).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "command")]
pub enum Command {
    /// Brake and forget a motion: an abort (or a new `every` round) killed its statement.
    Brake {
        /// Which motion.
        id: MotionId,
    },
    /// Brake a motion on its line and keep it: an enclosing `suspend` froze it.
    Pause {
        /// Which motion.
        id: MotionId,
    },
    /// Take a paused motion up again along the same line.
    Resume {
        /// Which motion.
        id: MotionId,
    },
    /// Start a motion; report `arrived` with its id in the instant it ends.
    Start {
        /// Its id.
        id: MotionId,
        /// What to do.
        motion: Motion,
        /// The source line of the statement.
        line: u32,
        /// The statement's span.
        span: Span,
    },
}

impl Command {
    /// The motion the command is about.
    pub fn motion(&self) -> MotionId {
        match self {
            Command::Brake { id } | Command::Pause { id } | Command::Resume { id } | Command::Start { id, .. } => *id,
        }
    }

    /// The order of commands within one reaction.
    pub(super) fn order(&self) -> (u8, MotionId) {
        match self {
            Command::Brake { id } => (0, *id),
            Command::Pause { id } => (1, *id),
            Command::Resume { id } => (2, *id),
            Command::Start { id, .. } => (3, *id),
        }
    }
}
