//! One straight line of a program, under its brakes: braked on itself while frozen and taken up
//! again to the same target, checked against the workspace and the tension limit every time it (re)starts,
//! and shown in the state as the running line while it moves.

use super::brakes::Brakes;
use super::lease::Lease;
use super::supervisor::{Halt, LineEnd, Supervisor};
use cablebot_app::wire::{ProgramCause, Said};
use cablebot_shared::Vec3;

/// How a line ended.
pub(super) enum Followed {
    Arrived,
    /// Killed by its brakes (an abort, the program's end).
    Killed,
    Emergency,
    /// Where the platform is could not be read (a coil fault, a coil not zeroed).
    NoPosition(Said),
    /// Where the line goes could not be found (a saved position deleted meanwhile).
    NoTarget(Said),
    /// The workspace check or the tension limit refused the line, or its end was refused on the way.
    Refused(ProgramCause, Said),
    /// A coil fault while moving.
    Fault(Said),
}

impl Lease {
    /// Follows the line from wherever the platform is to `target(start)` — the target fixed when the line
    /// first starts, so a relative move taken up again after a freeze does not add up.
    pub(super) async fn follow_line(&self, brakes: &Brakes, target: impl Fn(Vec3) -> Result<Vec3, Said>) -> Followed {
        let mut stops = self.stops();
        let mut fixed: Option<Vec3> = None;
        loop {
            if !brakes.until_free(&mut stops).await {
                return if brakes.killed() {
                    Followed::Killed
                } else {
                    Followed::Emergency
                };
            }
            let from = match self.position() {
                Ok(from) => from,
                Err(said) => return Followed::NoPosition(said),
            };
            let to = match fixed {
                Some(to) => to,
                None => match target(from) {
                    Ok(to) => *fixed.insert(to),
                    Err(said) => return Followed::NoTarget(said),
                },
            };
            if let Err((cause, said)) = self.check_line(&from, &to) {
                return Followed::Refused(cause, said);
            }
            self.show_line(from, to);
            let supervisor = Supervisor {
                verdict: &|| brakes.verdict(),
                woken: Some(brakes.changes()),
            };
            let outcome = self.stream_line(from, to, supervisor).await;
            self.hide_line();
            match outcome {
                Ok(LineEnd::Arrived) => return Followed::Arrived,
                // Braked: killed, or frozen and taken up again at the loop's top.
                Ok(LineEnd::Braked) => continue,
                Err(Halt::Emergency) => return Followed::Emergency,
                Err(Halt::Fault(said)) => return Followed::Fault(said),
                Err(halt) => return Followed::Refused(ProgramCause::Workspace, halt.said()),
            }
        }
    }
}
