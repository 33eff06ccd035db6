//! What a running line asks at every tick (go on, brake, halt), and the ways a motion ends early: the words
//! between the engine that streams lines and the kinds of motion that decide whether they go on.

use cablebot_app::wire::Said;

/// Why a motion ended before its end.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Halt {
    /// The emergency stop.
    Emergency,
    /// A coil fault or a drive that did not answer ("coil A: motor not detected").
    Fault(Said),
    /// The planner refused a setpoint (it checks every one).
    Planner(Said),
    /// Anything else (a lost heartbeat, the workspace boundary, an abort).
    Other(Said),
}

impl Halt {
    /// Why, as the page says it.
    pub fn said(&self) -> Said {
        match self {
            Halt::Emergency => Said::EmergencyStop,
            Halt::Fault(said) | Halt::Planner(said) | Halt::Other(said) => said.clone(),
        }
    }
}

impl std::fmt::Display for Halt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.said().fmt(f)
    }
}

/// What a running line's supervisor says at every tick.
pub(super) enum Verdict {
    /// Keep going.
    Go,
    /// Brake smoothly on the line and end there (a released jog button, a pause, an abort).
    Brake,
    /// Stop every drive now and end with this reason (a lost heartbeat).
    Halt(Halt),
}

/// How a line ended without a fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum LineEnd {
    /// At its end point.
    Arrived,
    /// Braked on the line when the supervisor asked.
    Braked,
}

/// Whether a streaming line goes on: asked at every tick, and at once whenever `woken` is told.
pub(super) struct Supervisor<'a> {
    pub verdict: &'a (dyn Fn() -> Verdict + Sync),
    pub woken: Option<tokio::sync::watch::Receiver<()>>,
}

impl<'a> Supervisor<'a> {
    /// Asked at every tick only.
    pub fn at_ticks(verdict: &'a (dyn Fn() -> Verdict + Sync)) -> Self {
        Self { verdict, woken: None }
    }
}

/// A supervisor that never interrupts: the line runs to its end unless the emergency stop or a fault ends it.
pub(super) fn never() -> Verdict {
    Verdict::Go
}
