//! Messages for the person holding the phone: what was refused, what is busy, what failed.

use crate::client::Failure;
use crate::wire::{MotionName, Said};
use cablebot_shared::Refusal;

#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// Another motion holds the lock.
    Busy { moving: MotionName },
    /// The target is outside the workspace: which rule, with the numbers.
    Unreachable { refusal: Refusal },
    /// Bad input or a state that does not allow it; `field` names what is wrong.
    Refused { field: Option<String>, said: Said },
    /// The server or the network failed, or this device may not do it.
    Failed { said: Said },
    /// The running motion ended early.
    Stopped { said: Said },
    /// The emergency stop did not reach every coil: each one's fault (`Said::CoilFault`), which may still turn.
    StopFailed { coils: Vec<Said> },
    /// Something worked and is worth a word (saved, zeroed).
    Done { what: String },
}

impl From<Failure> for Notice {
    fn from(failure: Failure) -> Self {
        match failure {
            Failure::Refused(body) => match (body.error.as_str(), body.said, body.refusal) {
                (_, Said::Busy { moving }, _) => Notice::Busy { moving },
                ("unreachable", _, Some(refusal)) => Notice::Unreachable { refusal },
                ("invalid" | "not_found" | "not_ready" | "unreachable", said, _) => Notice::Refused {
                    field: body.field,
                    said,
                },
                (_, said, _) => Notice::Failed { said },
            },
            Failure::Network(failure) => Notice::Failed { said: failure.into() },
        }
    }
}
