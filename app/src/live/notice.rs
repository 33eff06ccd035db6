//! Messages for the person holding the phone: what was refused, what is busy, what failed.

use crate::client::Failure;
use cablebot_shared::Refusal;

#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// Another motion holds the lock.
    Busy { moving: String },
    /// The target is outside the workspace: which rule, with the numbers.
    Unreachable { refusal: Option<Refusal>, reason: String },
    /// Bad input or a state that does not allow it; `field` names what is wrong.
    Refused { field: Option<String>, reason: String },
    /// The server or the network failed.
    Failed { reason: String },
    /// The running motion ended early.
    Stopped { reason: String },
    /// Something worked and is worth a word (saved, zeroed).
    Done { what: String },
}

impl From<Failure> for Notice {
    fn from(failure: Failure) -> Self {
        match failure {
            Failure::Refused(body) => match body.error.as_str() {
                "busy" => Notice::Busy {
                    moving: body.moving.unwrap_or(body.reason),
                },
                "unreachable" => Notice::Unreachable {
                    refusal: body.refusal,
                    reason: body.reason,
                },
                "invalid" | "not_found" | "not_ready" => Notice::Refused {
                    field: body.field,
                    reason: body.reason,
                },
                _ => Notice::Failed { reason: body.reason },
            },
            Failure::Network(reason) => Notice::Failed { reason },
        }
    }
}
