//! A kind of motion's part of the published state. The monitor knows no kind: each kind that shows something
//! (a program's instant, the challenge's timer) registers a panel, and the monitor
//! asks every panel at every state it publishes.

use cablebot_app::wire::RobotState;

/// How often a panel's part changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shown {
    /// Only when something happens: the state goes out when it differs.
    Steady,
    /// At every tick (a running timer): the state goes out at every tick while it does.
    Ticking,
}

pub trait Panel: Send + Sync {
    /// Writes this kind's part into the state about to be published (its position already read).
    fn show(&self, state: &mut RobotState) -> Shown;
}
