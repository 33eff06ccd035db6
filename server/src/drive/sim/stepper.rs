//! A simulated stepper that behaves like a Phidget one: trapezoidal moves under velocity and acceleration
//! limits, step and run modes, a zero offset kept in the "library", attach and detach.

use super::{Faults, SimClock};
use crate::drive::{CoilDrive, DriveError, DriveEvent, DriveStatus};
use async_trait::async_trait;
use std::sync::{Mutex, MutexGuard};
use tokio::sync::broadcast;

/// Integration step of the simulation, simulated seconds.
const TICK: f64 = 0.001;
/// Velocity and acceleration of a freshly attached board (as the Phidget library's defaults).
const DEFAULT_VELOCITY: f64 = 10_000.0;
const DEFAULT_ACCELERATION: f64 = 10_000.0;
use crate::drive::NOT_DETECTED;

pub struct SimStepper {
    state: Mutex<State>,
    clock: SimClock,
    events: broadcast::Sender<DriveEvent>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Idle,
    /// Going to this shaft count.
    Step(f64),
    /// Turning at this velocity.
    Run(f64),
    /// Decelerating to a halt.
    Braking,
}

#[derive(Debug)]
struct State {
    attached: bool,
    engaged: bool,
    zeroed: bool,
    /// True shaft angle in counts since the simulation started: what the cable really did.
    shaft: f64,
    velocity: f64,
    /// Reported position = shaft + offset (the library's offset; the board knows nothing of it).
    offset: f64,
    mode: Mode,
    velocity_limit: f64,
    acceleration: f64,
    /// Simulated time up to which the state has been integrated.
    time: f64,
    error: Option<String>,
    faults: Faults,
}

impl SimStepper {
    /// A stepper whose shaft stands at `shaft` counts, reporting `shaft` (zeroed) or not zeroed yet.
    pub fn new(clock: SimClock, shaft: f64, zeroed: bool) -> Self {
        let time = clock.now();
        let state = State {
            attached: true,
            engaged: false,
            zeroed,
            shaft,
            velocity: 0.0,
            offset: 0.0,
            mode: Mode::Idle,
            velocity_limit: DEFAULT_VELOCITY,
            acceleration: DEFAULT_ACCELERATION,
            time,
            error: None,
            faults: Faults::default(),
        };
        Self {
            state: Mutex::new(state),
            clock,
            events: broadcast::channel(64).0,
        }
    }

    /// Where the shaft really is (counts), whatever the reported position says.
    pub fn true_shaft(&self) -> f64 {
        self.advanced().shaft
    }

    /// Turns the shaft to `shaft` at once, as a winch holding its cable taut (torque mode) does when the cable
    /// went slack: the count follows, the zero is kept. Only while the motor is attached and at rest; returns
    /// whether it turned.
    pub fn take_up(&self, shaft: f64) -> bool {
        let mut state = self.advanced();
        if !state.attached || !matches!(state.mode, Mode::Idle) || state.velocity != 0.0 || !shaft.is_finite() {
            return false;
        }
        state.shaft = shaft;
        true
    }

    /// Unplugs the board: the motor stops dead, every command fails until it is plugged in again.
    pub fn detach(&self) {
        let mut state = self.advanced();
        if !state.attached {
            return;
        }
        state.attached = false;
        state.engaged = false;
        state.velocity = 0.0;
        state.mode = Mode::Idle;
        state.error = Some(NOT_DETECTED.to_string());
        let _ = self.events.send(DriveEvent::Detached);
    }

    /// Plugs the board back in. As with a real Phidget, the channel is reset: the count reads 0 again
    /// (the zero is lost), the limits are the defaults and the motor is released.
    pub fn attach(&self) {
        let mut state = self.advanced();
        if state.attached {
            return;
        }
        state.attached = true;
        state.zeroed = false;
        state.offset = -state.shaft;
        state.velocity_limit = DEFAULT_VELOCITY;
        state.acceleration = DEFAULT_ACCELERATION;
        state.error = None;
        let _ = self.events.send(DriveEvent::Attached);
    }

    /// Replaces the pending faults (see [`Faults`]).
    pub fn inject(&self, faults: Faults) {
        self.advanced().faults = faults;
    }

    /// Changes the pending faults in place (one fault added, the others kept).
    pub fn update_faults(&self, change: impl FnOnce(&mut Faults)) {
        change(&mut self.advanced().faults);
    }

    /// The stepper as at start: attached, released, at rest with its shaft at `shaft` counts, reporting
    /// `shaft` (zeroed), default limits, no fault. The simulated cable is wound to that count at once.
    pub fn reset(&self, shaft: f64) {
        let mut state = self.advanced();
        let was_attached = state.attached;
        state.attached = true;
        state.engaged = false;
        state.zeroed = true;
        state.shaft = shaft;
        state.velocity = 0.0;
        state.offset = 0.0;
        state.mode = Mode::Idle;
        state.velocity_limit = DEFAULT_VELOCITY;
        state.acceleration = DEFAULT_ACCELERATION;
        state.error = None;
        state.faults = Faults::default();
        if !was_attached {
            let _ = self.events.send(DriveEvent::Attached);
        }
    }

    /// Locks the state after integrating it up to now.
    fn advanced(&self) -> MutexGuard<'_, State> {
        let mut state = match self.state.lock() {
            Ok(state) => state,
            Err(poisoned) => poisoned.into_inner(),
        };
        let now = self.clock.now();
        if let Some(event) = state.advance(now) {
            let _ = self.events.send(event);
        }
        state
    }

    /// The common start of every command: the reply delay, then the injected failure, then attachment.
    async fn command(&self) -> Result<MutexGuard<'_, State>, DriveError> {
        let delay = self.advanced().faults.reply_delay;
        if !delay.is_zero() {
            tokio::time::sleep(delay).await;
        }
        let mut state = self.advanced();
        if let Some(error) = state.faults.fail_next.take() {
            return Err(error);
        }
        if !state.attached {
            return Err(DriveError::NotDetected(NOT_DETECTED.to_string()));
        }
        Ok(state)
    }
}

impl State {
    /// Integrates the motion up to `now`; returns `Stopped` if the motor came to rest on the way.
    fn advance(&mut self, now: f64) -> Option<DriveEvent> {
        let mut stopped = None;
        while self.time < now {
            let dt = (now - self.time).min(TICK);
            self.time += dt;
            if self.mode == Mode::Idle || !self.engaged {
                self.velocity = 0.0;
                continue;
            }
            let wanted = match self.mode {
                Mode::Step(target) => {
                    // The fastest speed from which the motor can still brake, tick by tick, to land on the
                    // target: v²/2a + v·dt/2 = remaining distance.
                    let remaining = target - self.shaft;
                    let a = self.acceleration;
                    let braking = a * (-dt / 2.0 + (dt * dt / 4.0 + 2.0 * remaining.abs() / a).sqrt());
                    remaining.signum() * self.velocity_limit.min(braking)
                }
                Mode::Run(velocity) => velocity,
                Mode::Braking | Mode::Idle => 0.0,
            };
            let change = (wanted - self.velocity).clamp(-self.acceleration * dt, self.acceleration * dt);
            self.velocity += change;
            let arrived = match self.mode {
                // The last tick lands on the target instead of stepping past it (the braking curve
                // asks for less than one tick's travel there).
                Mode::Step(target)
                    if (target - self.shaft) * self.velocity >= 0.0
                        && (self.velocity * dt).abs() >= (target - self.shaft).abs() =>
                {
                    self.shaft = target;
                    true
                }
                Mode::Braking => self.velocity == 0.0,
                Mode::Step(_) | Mode::Run(_) | Mode::Idle => false,
            };
            if !arrived {
                self.shaft += self.velocity * dt;
            } else {
                self.velocity = 0.0;
                self.mode = Mode::Idle;
                stopped = Some(DriveEvent::Stopped);
            }
        }
        stopped
    }
}

#[async_trait]
impl CoilDrive for SimStepper {
    async fn engage(&self, engaged: bool) -> Result<(), DriveError> {
        let mut state = self.command().await?;
        state.engaged = engaged;
        if !engaged {
            state.velocity = 0.0;
            state.mode = Mode::Idle;
        }
        Ok(())
    }

    async fn set_motion_limits(&self, velocity: f64, acceleration: f64) -> Result<(), DriveError> {
        // As the Phidget library, refuse what the board cannot do (it answers EPHIDGET_INVALIDARG).
        if !(velocity.is_finite() && acceleration.is_finite() && acceleration > 0.0) {
            return Err(DriveError::Communication(format!(
                "invalid velocity {velocity} or acceleration {acceleration}"
            )));
        }
        let mut state = self.command().await?;
        state.velocity_limit = velocity.abs();
        state.acceleration = acceleration.abs();
        Ok(())
    }

    async fn move_to(&self, target: f64) -> Result<(), DriveError> {
        let mut state = self.command().await?;
        let shaft_target = target - state.offset;
        state.mode = Mode::Step(shaft_target);
        Ok(())
    }

    async fn run(&self, velocity: f64) -> Result<(), DriveError> {
        let mut state = self.command().await?;
        state.mode = Mode::Run(velocity);
        Ok(())
    }

    async fn stop(&self) -> Result<(), DriveError> {
        let mut state = self.command().await?;
        if state.mode != Mode::Idle {
            state.mode = Mode::Braking;
        }
        Ok(())
    }

    async fn zero(&self, position: f64) -> Result<(), DriveError> {
        let mut state = self.command().await?;
        state.offset = position - state.shaft;
        state.zeroed = true;
        Ok(())
    }

    fn status(&self) -> DriveStatus {
        let state = self.advanced();
        DriveStatus {
            attached: state.attached,
            zeroed: state.zeroed,
            engaged: state.engaged,
            moving: state.velocity != 0.0 || matches!(state.mode, Mode::Step(_) | Mode::Run(_)) && state.engaged,
            position: state.shaft + state.offset,
            velocity: state.velocity,
            error: state.error.clone(),
        }
    }

    fn subscribe(&self) -> broadcast::Receiver<DriveEvent> {
        self.events.subscribe()
    }
}
