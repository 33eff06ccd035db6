//! Hold-to-jog: a continuous Cartesian motion along one axis while the client holds its button. The client
//! sends a heartbeat at least every 200 ms; when heartbeats stop for [`HEARTBEAT_TIMEOUT`] (tab closed, Wi-Fi
//! lost) the drives are stopped at once. Releasing the button brakes smoothly on the line. The motion is planned
//! to the workspace boundary along the axis, so it ends there by itself, saying so.

use super::error::{axis_index, geometry_error, invalid, not_ready, MotionError};
use super::handle::MotionHandle;
use super::lease::Lease;
use super::supervisor::{Halt, LineEnd, Supervisor, Verdict};
use cablebot_app::wire::{MotionName, Said, Started};
use cablebot_shared::{LinePlan, RobotDesign, Vec3};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// A hold-to-jog without a heartbeat for this long stops.
pub const HEARTBEAT_TIMEOUT: Duration = Duration::from_millis(500);
/// The boundary search: coarse steps along the axis, then halving down to the fine resolution.
const COARSE_M: f64 = 0.01;
const FINE_M: f64 = 0.001;
/// Farther than any classroom robot reaches.
const MAX_REACH_M: f64 = 20.0;

/// The running hold: when the last heartbeat came, and whether the button was released.
#[derive(Debug)]
struct Hold {
    last_beat: Mutex<Instant>,
    released: AtomicBool,
}

impl Hold {
    fn new() -> Self {
        Self {
            last_beat: Mutex::new(Instant::now()),
            released: AtomicBool::new(false),
        }
    }

    fn beat(&self) {
        *self.last_beat.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Instant::now();
    }

    fn silence(&self) -> Duration {
        self.last_beat
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .elapsed()
    }

    fn verdict(&self) -> Verdict {
        if self.released.load(Ordering::SeqCst) {
            return Verdict::Brake;
        }
        let silence = self.silence();
        if silence >= HEARTBEAT_TIMEOUT {
            return Verdict::Halt(Halt::Other(Said::HeartbeatLost {
                silent_s: silence.as_secs_f64(),
                max_s: HEARTBEAT_TIMEOUT.as_secs_f64(),
            }));
        }
        Verdict::Go
    }
}

/// Hold-to-jog, and the running hold if there is one.
#[derive(Clone)]
pub struct HoldJog {
    handle: MotionHandle,
    running: Arc<Mutex<Option<Arc<Hold>>>>,
}

impl HoldJog {
    pub(super) fn new(handle: MotionHandle) -> Self {
        Self {
            handle,
            running: Arc::default(),
        }
    }

    /// Starts moving along `axis` (`x`, `y`, `z`) in `direction` (+1 or −1) until released, until heartbeats
    /// stop, or until the workspace boundary.
    pub async fn start(&self, axis: &str, direction: i64) -> Result<Started, MotionError> {
        let index = axis_index(axis)?;
        if direction != 1 && direction != -1 {
            return Err(invalid("direction", format!("must be 1 or -1, not {direction}")));
        }
        let from = self.handle.position()?;
        let mut unit = Vec3::zeros();
        unit[index] = direction as f64;
        let design = self.handle.design();
        let (reach, boundary) = boundary(&*design, &from, &unit);
        if reach < FINE_M {
            return Err(MotionError::Unreachable {
                field: "direction".into(),
                refusal: boundary,
            });
        }
        // The planner samples the line on its own grid: back off until it accepts the whole line.
        let mut reach = reach;
        let duration = loop {
            match LinePlan::new(&*design, &from, &(from + unit * reach), self.handle.limits()) {
                Ok(plan) => break plan.summary().duration_s,
                Err(_) if reach > 2.0 * FINE_M => reach -= FINE_M,
                Err(error) => return Err(geometry_error(error)),
            }
        };
        let to = from + unit * reach;
        let lease = self.handle.begin(MotionName::HoldJog {
            axis: axis.to_ascii_lowercase(),
            forward: direction > 0,
        })?;
        let hold = Arc::new(Hold::new());
        *self.slot() = Some(hold.clone());
        let started = lease.started(duration, Some((from, to)));
        let reason = Said::Boundary {
            reach_m: reach,
            axis: axis.to_ascii_lowercase(),
            forward: direction > 0,
            refusal: boundary,
        };
        tokio::spawn(run(lease, self.running.clone(), hold, from, to, reason));
        Ok(started)
    }

    /// The client still holds the button. Refused when no hold-to-jog runs (so the client stops sending).
    pub fn heartbeat(&self) -> Result<String, MotionError> {
        let hold = self.slot().clone();
        match (hold, self.handle.running_motion()) {
            (Some(hold), Some(motion)) if !hold.released.load(Ordering::SeqCst) => {
                hold.beat();
                Ok(motion.to_string())
            }
            _ => Err(not_ready("hold", Said::HoldNotRunning)),
        }
    }

    /// The button was released: brake smoothly. Returns whether a hold-to-jog was running.
    pub fn release(&self) -> bool {
        match self.slot().clone() {
            Some(hold) => !hold.released.swap(true, Ordering::SeqCst),
            None => false,
        }
    }

    fn slot(&self) -> std::sync::MutexGuard<'_, Option<Arc<Hold>>> {
        self.running.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

async fn run(
    lease: Lease,
    running: Arc<Mutex<Option<Arc<Hold>>>>,
    hold: Arc<Hold>,
    from: Vec3,
    to: Vec3,
    reason: Said,
) {
    let outcome = lease
        .stream_line(from, to, Supervisor::at_ticks(&|| hold.verdict()))
        .await;
    *running.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = None;
    let outcome = match outcome {
        Ok(LineEnd::Braked) => Ok(()),
        Ok(LineEnd::Arrived) => Err(Halt::Other(reason)),
        Err(halt) => Err(halt),
    };
    lease.finish(outcome);
}

/// How far the platform may go from `from` along `unit` with every point accepted by the workspace check
/// (to within [`FINE_M`]), and the refusal just beyond.
fn boundary(design: &dyn RobotDesign, from: &Vec3, unit: &Vec3) -> (f64, cablebot_shared::Refusal) {
    let refused = |s: f64| design.check(&(from + unit * s)).err();
    let mut good = 0.0;
    let mut s = COARSE_M;
    let (mut bad, mut refusal) = loop {
        if let Some(refusal) = refused(s) {
            break (s, refusal);
        }
        good = s;
        s += COARSE_M;
        if s > MAX_REACH_M {
            // Unbounded in practice: the winch limits stop long before; say so if they do not.
            return (
                good,
                cablebot_shared::Refusal::InvalidTarget {
                    reason: format!("{MAX_REACH_M} m is as far as a hold-to-jog goes").into(),
                },
            );
        }
    };
    while bad - good > FINE_M {
        let middle = (good + bad) / 2.0;
        match refused(middle) {
            Some(r) => {
                bad = middle;
                refusal = r;
            }
            None => good = middle,
        }
    }
    (good, refusal)
}
