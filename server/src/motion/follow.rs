//! One straight line of a sequence or a program, under its brakes: braked on itself while frozen and taken up
//! again to the same target, checked against the workspace and the tension limit every time it (re)starts,
//! and shown in the state as the running line while it moves.

use super::brakes::Brakes;
use super::service::{Inner, Running};
use super::stream;
use super::supervisor::{Halt, LineEnd, Supervisor};
use cablebot_app::wire::{Said, SequenceCause};
use cablebot_shared::{LinePlan, Refusal, RobotDesign, Vec3};
use std::time::Instant;
use tokio::sync::watch;

/// How a line ended.
pub(super) enum Followed {
    Arrived,
    /// Killed by its brakes; `moving`: while the line moved (not before it started).
    Killed {
        moving: bool,
    },
    Emergency,
    /// Where the platform is could not be read (a coil fault, a coil not zeroed).
    NoPosition(Said),
    /// Where the line goes could not be found (a saved position deleted meanwhile).
    NoTarget(Said),
    /// The workspace check or the tension limit refused the line, or its end was refused on the way.
    Refused(SequenceCause, Said),
    /// A coil fault while moving.
    Fault(Said),
}

/// Follows the line from wherever the platform is to `target(start)` — the target fixed when the line first
/// starts, so a relative move taken up again after a freeze does not add up.
pub(super) async fn follow_line(
    inner: &Inner,
    brakes: &Brakes,
    stops: &mut watch::Receiver<u64>,
    target: impl Fn(Vec3) -> Result<Vec3, Said>,
) -> Followed {
    let mut fixed: Option<Vec3> = None;
    let mut moving = false;
    loop {
        if !brakes.until_free(stops).await {
            return if brakes.killed() {
                Followed::Killed { moving }
            } else {
                Followed::Emergency
            };
        }
        let from = match position_now(inner) {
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
        let design = inner.design();
        if let Err((cause, said)) = check_line(&*design, &from, &to, inner) {
            return Followed::Refused(cause, said);
        }
        let duration_s = LinePlan::new(&*design, &from, &to, &inner.limits)
            .map(|plan| plan.summary().duration_s)
            .unwrap_or_default();
        set_running(
            inner,
            Some(Running {
                started: Instant::now(),
                duration_s,
                line: Some((from, to)),
            }),
        );
        moving = true;
        let supervisor = Supervisor {
            verdict: &|| brakes.verdict(),
            woken: Some(brakes.changes()),
        };
        let outcome = stream::stream_line(inner, from, to, stops, supervisor).await;
        set_running(inner, None);
        match outcome {
            Ok(LineEnd::Arrived) => return Followed::Arrived,
            // Braked: killed, or frozen and taken up again at the loop's top.
            Ok(LineEnd::Braked) => continue,
            Err(Halt::Emergency) => return Followed::Emergency,
            Err(Halt::Fault(said)) => return Followed::Fault(said),
            Err(halt) => return Followed::Refused(SequenceCause::Workspace, halt.said()),
        }
    }
}

fn set_running(inner: &Inner, running: Option<Running>) {
    *inner.running.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = running;
}

/// The target and the whole line through the workspace check, a too-high tension told apart.
pub(super) fn check_line(
    design: &dyn RobotDesign,
    from: &Vec3,
    to: &Vec3,
    inner: &Inner,
) -> Result<(), (SequenceCause, Said)> {
    let classify = |refusal: Refusal| match refusal {
        Refusal::TensionTooHigh { .. } => (SequenceCause::TensionLimit, Said::TensionLimit { refusal }),
        refusal => (SequenceCause::Workspace, Said::WorkspaceRefused { refusal }),
    };
    design.check(to).map_err(classify)?;
    match LinePlan::new(design, from, to, &inner.limits) {
        Ok(_) => Ok(()),
        Err(cablebot_shared::GeometryError::Refused(refusal)) => Err(classify(refusal)),
        Err(error) => Err((SequenceCause::Workspace, Said::Geometry { error })),
    }
}

/// Where a saved position is now, or that it was deleted since the run started.
pub(super) fn saved_point(inner: &Inner, name: &str) -> Result<Vec3, Said> {
    inner
        .config
        .get()
        .positions
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.point())
        .ok_or_else(|| Said::SavedPositionGone { name: name.into() })
}

/// The platform's position from the drives now (not the last published state), or why it is unknown.
pub(super) fn position_now(inner: &Inner) -> Result<Vec3, Said> {
    let design = inner.design();
    let mut lengths = Vec::with_capacity(inner.coils.len());
    for (coil, winch) in inner.coils.iter().zip(design.winches()) {
        let status = coil.drive.status();
        if !status.attached || status.error.is_some() {
            return Err(Said::CoilFault {
                coil: coil.name.clone(),
                fault: crate::drive::status_fault(status.error.as_deref()),
            });
        }
        match coil.length(winch) {
            Some(length) => lengths.push(length),
            None => {
                return Err(Said::CoilNotZeroed {
                    coil: coil.name.clone(),
                })
            }
        }
    }
    let p = design
        .forward(&lengths)
        .map_err(|error| Said::PositionUnknownBecause { error })?
        .position;
    Ok(p)
}
