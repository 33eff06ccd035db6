//! Reactive robot programs (docs/REACTIVE.md): the one way to script the robot — kept in the configuration
//! (`[[programs]]`), written as text or with the step editor — run one, pause, resume, press its buttons, abort
//! it; the state shows the running program's instant, and an event carries every instant in which something
//! happened.

use super::Said;
use cablebot_shared::reactive::{Signal, SignalValue, Span, VariableValue};
use serde::{Deserialize, Serialize};

/// `POST /api/programs/check` (and `run` with a text).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProgramRequest {
    /// The program's text, in English or French keywords.
    pub source: String,
}

/// `POST /api/programs/run`: a text (`{"source": "wait 1 s"}`), or a saved program by its name
/// (`{"name": "square"}`) — one of the two.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProgramRunRequest {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// A program kept in the configuration (`[[programs]]`), as `POST /api/programs/save` takes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SavedProgram {
    /// 1 to 60 characters, no spaces at either end.
    pub name: String,
    pub source: String,
}

/// `GET /api/programs`: every saved program, in the order they were saved (the sequences of an older
/// configuration among them, written as programs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ListedProgram {
    pub name: String,
    pub source: String,
}

/// `POST /api/programs/delete`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProgramName {
    pub name: String,
}

/// `POST /api/programs/button`: a button of the running program, pressed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProgramButton {
    pub button: String,
}

/// How a program run ended: the causes a sequence's run ended with, and `refused` for the program's own error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProgramCause {
    /// Its last statement ended.
    Finished,
    /// `POST /api/programs/abort`.
    Aborted,
    /// The emergency stop.
    EmergencyStop,
    /// A motion's target or line failed the workspace check.
    Workspace,
    /// The statics along a motion need more than the design's maximum tension.
    TensionLimit,
    /// A coil fault (not detected, a failed command) or a position that cannot be read.
    CoilFault,
    /// A motion that cannot run (a saved position that no longer exists).
    Invalid,
    /// The program itself could not go on (an error of the language at run time).
    Refused,
}

impl ProgramCause {
    /// The cause as the API spells it (`tension_limit`), for the page's attributes.
    pub fn as_str(self) -> &'static str {
        match self {
            ProgramCause::Finished => "finished",
            ProgramCause::Aborted => "aborted",
            ProgramCause::EmergencyStop => "emergency_stop",
            ProgramCause::Workspace => "workspace",
            ProgramCause::TensionLimit => "tension_limit",
            ProgramCause::CoilFault => "coil_fault",
            ProgramCause::Invalid => "invalid",
            ProgramCause::Refused => "refused",
        }
    }
}

/// The end of a run, as the state keeps it until the next run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProgramEnd {
    pub cause: ProgramCause,
    pub reason: String,
    pub said: Said,
}

impl ProgramEnd {
    /// The end with its reason in English for logs and scripts; `said` is what the page translates.
    pub fn new(cause: ProgramCause, said: Said) -> Self {
        ProgramEnd {
            cause,
            reason: said.to_string(),
            said,
        }
    }
}

/// The running program (or the last one) in `RobotState.program`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProgramRun {
    /// The saved program's name, when it was run by name (`null` for a text run as it is).
    #[serde(default)]
    pub name: Option<String>,
    pub running: bool,
    /// Paused by `POST /api/programs/pause`: no instant passes until `resume`.
    #[serde(default)]
    pub paused: bool,
    /// The current instant's number (one instant every 20 ms).
    pub instant: u64,
    /// The buttons the program awaits, for the page to show.
    pub buttons: Vec<String>,
    /// The names the program emits: the chronogram's rows beside the inputs.
    pub emitted: Vec<String>,
    /// The program's variables (`var n`): the chronogram's rows with their values.
    #[serde(default)]
    pub variables: Vec<String>,
    /// The statements the program waits in, for highlighting.
    pub active: Vec<Span>,
    pub ended: Option<ProgramEnd>,
}

/// One instant in which more than the tick happened (a signal, a start, a change of active statements).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProgramInstant {
    pub instant: u64,
    /// Every signal present, `tick` left out.
    pub present: Vec<Signal>,
    pub active: Vec<Span>,
    /// The values the signals emitted with one carried (`emit height(0.8)`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<SignalValue>,
    /// The variables' values at the end of the instant.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variables: Vec<VariableValue>,
}

/// `POST /api/sim/signal`: what a phone on the platform would signal (`bump`, `tilt`, `shake`), or a program's
/// button (`{"signal": "button", "button": "red"}`), so every program can be tried with no phone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSignalRequest {
    pub signal: String,
    #[serde(default)]
    pub button: Option<String>,
}

/// The answer: whether a running program was there to get it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimSignaled {
    pub signal: String,
    pub delivered: bool,
}

/// `POST /api/programs/check`: the checker's errors and warnings (an empty list: the program can run).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProgramChecked {
    pub ok: bool,
    pub diagnostics: Vec<cablebot_shared::reactive::Diagnostic>,
}
