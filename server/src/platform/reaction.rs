//! What an edge of the platform's signals does: with the obstacle switch on, a bump during a motion stops the
//! robot as the STOP button does; every edge goes on the event stream; bump, tilt and shake (their rising
//! edges) are signals for the running program.

use crate::motion::MotionService;
use cablebot_app::wire::{MotionEvent, MotionName, Said, SignalAt};
use cablebot_shared::reactive::Builtin;
use cablebot_shared::sensors::Signal;
use std::time::Instant;

/// An edge with what it will do, decided when it was detected.
#[derive(Debug, Clone)]
pub struct Decided {
    pub signal: Signal,
    /// When its sample arrived (server clock, ms).
    pub at_ms: f64,
    /// The same, to measure how long the stop took.
    pub arrived: Instant,
    /// The obstacle stop's reason, if it stops the robot.
    pub stop: Option<Said>,
}

/// Whether a motion runs that the obstacle stop must end: anything holding the motion lock but the
/// simulator's momentary housekeeping.
pub fn motion_runs(service: &MotionService) -> bool {
    service
        .handle()
        .running_motion()
        .is_some_and(|motion| motion != MotionName::TakeUpSlack)
}

/// Decides, for each edge, whether it stops the robot.
pub fn decide(service: &MotionService, obstacle: bool, edges: &[(Signal, f64, Instant)]) -> Vec<Decided> {
    let runs =
        obstacle && edges.iter().any(|(signal, ..)| matches!(signal, Signal::Bump { .. })) && motion_runs(service);
    edges
        .iter()
        .map(|&(signal, at_ms, arrived)| Decided {
            signal,
            at_ms,
            arrived,
            stop: match signal {
                Signal::Bump { magnitude_m_s2, .. } if runs => Some(Said::Bump { magnitude_m_s2 }),
                _ => None,
            },
        })
        .collect()
}

/// What carrying out an edge did.
pub struct Done {
    /// A running program got it.
    pub delivered: bool,
    /// It stopped the robot: ms from its sample's arrival to every drive having taken the stop.
    pub stop_ms: Option<f64>,
}

/// Carries out one edge: the stop first (nothing may come before it), then the event, then the program.
pub async fn carry_out(service: &MotionService, decided: &Decided) -> Done {
    let mut stop_ms = None;
    if let Some(said) = &decided.stop {
        tracing::warn!(reason = %said, "obstacle stop");
        service.handle().stop_because(said.clone()).await;
        stop_ms = Some(decided.arrived.elapsed().as_secs_f64() * 1000.0);
    }
    service.handle().publish(MotionEvent::PlatformSignal(SignalAt {
        signal: decided.signal,
        at_ms: decided.at_ms,
    }));
    let delivered = match program_signal(&decided.signal) {
        Some(builtin) => service.programs().platform_signal(builtin),
        None => false,
    };
    Done { delivered, stop_ms }
}

/// The program's signal of an edge: the rising ones only (a program reacts to a bump, not to its end).
fn program_signal(signal: &Signal) -> Option<Builtin> {
    match signal {
        Signal::Bump { .. } => Some(Builtin::Bump),
        Signal::TiltEntered { .. } => Some(Builtin::Tilt),
        Signal::ShakeStarted { .. } => Some(Builtin::Shake),
        Signal::BumpEnded { .. } | Signal::TiltLeft { .. } | Signal::ShakeEnded { .. } => None,
    }
}
