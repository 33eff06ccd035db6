//! The one OS thread that owns every `Stepper`: it opens the channels, runs the commands it receives (the
//! library's setters block until the command is sent, so they never run on tokio's threads), feeds the
//! failsafe, reopens closed channels and refreshes the cached status.

use super::errors::{drive_error, FAILSAFE_EXPIRED};
use super::state::{CoilState, Readings};
use super::{sys, PhidgetAddress, PhidgetOptions};
use crate::drive::DriveError;
use phidget::devices::stepper::{ControlMode, Stepper};
use phidget::{Phidget, ReturnCode, PHIDGET_HUBPORT_ANY, PHIDGET_SERIALNUMBER_ANY};
use std::sync::{mpsc, Arc};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use tokio::sync::oneshot;

/// An order for one coil (the index in the list given to [`spawn`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    Engage(bool),
    MotionLimits { velocity: f64, acceleration: f64 },
    MoveTo(f64),
    Run(f64),
    Stop,
    Zero(f64),
}

pub struct Request {
    pub coil: usize,
    pub command: Command,
    pub reply: oneshot::Sender<Result<(), DriveError>>,
}

/// The worker thread and the way to reach it. Dropping it stops the thread and waits for it, so every
/// channel is closed (and its board reset by the library) when the drop returns.
pub struct WorkerHandle {
    requests: Option<mpsc::Sender<Request>>,
    thread: Option<JoinHandle<()>>,
}

impl WorkerHandle {
    pub fn send(&self, request: Request) -> Result<(), DriveError> {
        let stopped = || DriveError::Communication("the Phidget worker thread has stopped".to_string());
        self.requests
            .as_ref()
            .ok_or_else(stopped)?
            .send(request)
            .map_err(|_| stopped())
    }
}

impl Drop for WorkerHandle {
    fn drop(&mut self) {
        // Closing the request channel ends the worker's loop.
        self.requests = None;
        if let Some(thread) = self.thread.take() {
            if thread.join().is_err() {
                tracing::error!("the Phidget worker thread panicked");
            }
        }
    }
}

/// Starts the worker for these coils and returns once each channel had its first chance to attach
/// (at most `options.open_timeout` per channel).
pub fn spawn(
    coils: Vec<(PhidgetAddress, Arc<CoilState>)>,
    options: PhidgetOptions,
) -> Result<WorkerHandle, DriveError> {
    let (requests, inbox) = mpsc::channel();
    let (ready_tx, ready_rx) = mpsc::channel();
    let thread = std::thread::Builder::new()
        .name("phidget-worker".to_string())
        .spawn(move || {
            let mut worker = Worker::open(coils, options);
            let _ = ready_tx.send(());
            worker.run(&inbox);
        })
        .map_err(|e| DriveError::Communication(format!("cannot start the Phidget worker thread: {e}")))?;
    let handle = WorkerHandle {
        requests: Some(requests),
        thread: Some(thread),
    };
    ready_rx
        .recv()
        .map_err(|_| DriveError::Communication("the Phidget worker thread stopped while opening".to_string()))?;
    Ok(handle)
}

struct Worker {
    coils: Vec<Coil>,
    options: PhidgetOptions,
    last_feed: Instant,
    last_retry: Instant,
    last_refresh: Instant,
}

impl Worker {
    fn open(coils: Vec<(PhidgetAddress, Arc<CoilState>)>, options: PhidgetOptions) -> Self {
        let mut coils: Vec<Coil> = coils.into_iter().map(|(a, s)| Coil::new(a, s)).collect();
        for coil in &mut coils {
            coil.open_wait(options.open_timeout);
        }
        for coil in &mut coils {
            coil.set_up_if_reattached(&options);
        }
        let now = Instant::now();
        Worker {
            coils,
            options,
            last_feed: now,
            last_retry: now,
            last_refresh: now,
        }
    }

    fn run(&mut self, inbox: &mpsc::Receiver<Request>) {
        let tick = self.options.poll_period.min(self.options.failsafe_reset_period);
        loop {
            match inbox.recv_timeout(tick) {
                Ok(request) => {
                    let result = match self.coils.get_mut(request.coil) {
                        Some(coil) => coil.execute(request.command, &self.options),
                        None => Err(DriveError::Communication(format!("no coil {}", request.coil))),
                    };
                    // The caller may have given up waiting.
                    let _ = request.reply.send(result);
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => return,
            }
            self.housekeeping();
        }
    }

    /// The periodic duties, each when due: set up re-attached channels, feed the failsafes, reopen channels
    /// the library closed, refresh the cached status.
    fn housekeeping(&mut self) {
        let now = Instant::now();
        for coil in &mut self.coils {
            coil.set_up_if_reattached(&self.options);
        }
        if due(&mut self.last_feed, now, self.options.failsafe_reset_period) {
            for coil in &self.coils {
                coil.feed_failsafe();
            }
        }
        if due(&mut self.last_retry, now, self.options.retry_period) {
            for coil in &mut self.coils {
                coil.open_in_background();
            }
        }
        if due(&mut self.last_refresh, now, self.options.poll_period) {
            for coil in &self.coils {
                coil.refresh();
            }
        }
    }
}

fn due(last: &mut Instant, now: Instant, period: Duration) -> bool {
    if now.duration_since(*last) >= period {
        *last = now;
        true
    } else {
        false
    }
}

/// One channel. Field order matters: `stepper` drops (closing and deleting the channel) before `handlers`,
/// the context its raw handlers point to.
struct Coil {
    stepper: Stepper,
    _handlers: sys::Handlers,
    address: PhidgetAddress,
    state: Arc<CoilState>,
    /// The attach count this channel was last set up for.
    set_up_for: u64,
    /// The failsafe is enabled on the board (it has one): feed it.
    failsafe: bool,
    /// The step-mode velocity limit asked by the last `set_motion_limits` (or the library's default).
    speed: f64,
}

impl Coil {
    fn new(address: PhidgetAddress, state: Arc<CoilState>) -> Self {
        let mut stepper = Stepper::new();
        if let Err(code) = set_address(&mut stepper, &address) {
            tracing::error!("Phidget {address}: cannot set the address: {code}");
        }
        let handlers = sys::Handlers::new(Arc::clone(&state));
        if let Err(code) = handlers.register(&stepper) {
            tracing::error!("Phidget {address}: cannot register the stopped/velocity/error handlers: {code}");
        }
        if let Err(code) = register_crate_handlers(&mut stepper, &state) {
            tracing::error!("Phidget {address}: cannot register the attach/detach/position handlers: {code}");
        }
        Coil {
            stepper,
            _handlers: handlers,
            address,
            state,
            set_up_for: 0,
            failsafe: false,
            speed: 0.0,
        }
    }

    /// Opens and waits a little for the board; without one, leaves the channel open so the library attaches
    /// it whenever the board is plugged in.
    fn open_wait(&mut self, timeout: Duration) {
        match self.stepper.open_wait(timeout) {
            Ok(()) => tracing::info!("Phidget {}: attached", self.address),
            Err(code) => {
                tracing::warn!(
                    "Phidget {}: {code} ({}): waiting for the board",
                    self.address,
                    code as u32
                );
                self.open_in_background();
            }
        }
    }

    /// Opens the channel without waiting if it is closed (after a timeout the library closes it).
    fn open_in_background(&mut self) {
        if matches!(self.stepper.is_open(), Ok(true)) {
            return;
        }
        if let Err(code) = self.stepper.open() {
            tracing::warn!("Phidget {}: open failed: {code}", self.address);
        }
    }

    /// After an attach the library has reset the channel: ask again for what the app needs.
    fn set_up_if_reattached(&mut self, options: &PhidgetOptions) {
        let attaches = self.state.attaches();
        if attaches == self.set_up_for {
            return;
        }
        self.set_up_for = attaches;
        self.failsafe = false;
        self.speed = self.stepper.velocity_limit().map(f64::abs).unwrap_or(0.0);
        if let Some(interval) = options.data_interval {
            let ms = u32::try_from(interval.as_millis()).unwrap_or(u32::MAX);
            let low = self.stepper.min_data_interval().unwrap_or(ms);
            let high = self.stepper.max_data_interval().unwrap_or(ms);
            if let Err(code) = self.stepper.set_data_interval(ms.clamp(low, high.max(low))) {
                tracing::warn!("Phidget {}: cannot set the data interval: {code}", self.address);
            }
        }
        if let Some(time) = options.failsafe {
            let low = self.stepper.min_failsafe_time().unwrap_or(time);
            let high = self.stepper.max_failsafe_time().unwrap_or(time);
            match self.stepper.enable_failsafe(time.clamp(low, high.max(low))) {
                Ok(()) => self.failsafe = true,
                Err(ReturnCode::Unsupported) => {}
                Err(code) => tracing::warn!("Phidget {}: cannot enable the failsafe: {code}", self.address),
            }
        }
        self.refresh();
    }

    fn feed_failsafe(&self) {
        if !self.failsafe || self.state.failsafe_expired() {
            return;
        }
        if let Err(code) = self.stepper.reset_failsafe() {
            tracing::debug!("Phidget {}: failsafe reset failed: {code}", self.address);
        }
    }

    fn refresh(&self) {
        self.state.refresh(readings(&self.stepper));
    }

    fn execute(&mut self, command: Command, options: &PhidgetOptions) -> Result<(), DriveError> {
        self.set_up_if_reattached(options);
        if self.state.failsafe_expired() {
            match command {
                // Only reopening clears a failsafe; the user asks for it by engaging again.
                Command::Engage(true) => self.reopen(options)?,
                // The board already released the motor.
                Command::Engage(false) => return Ok(()),
                _ => return Err(DriveError::Failsafe(FAILSAFE_EXPIRED.to_string())),
            }
        }
        let result = self.command(command);
        self.refresh();
        result
    }

    fn command(&mut self, command: Command) -> Result<(), DriveError> {
        let s = &self.stepper;
        match command {
            Command::Engage(engaged) => s.set_engaged(engaged).map_err(|c| drive_error("engage", c)),
            Command::MotionLimits { velocity, acceleration } => {
                s.set_acceleration(acceleration)
                    .map_err(|c| drive_error("set the acceleration", c))?;
                if self.mode()? == ControlMode::Step {
                    s.set_velocity_limit(velocity.abs())
                        .map_err(|c| drive_error("set the velocity limit", c))?;
                }
                self.speed = velocity.abs();
                Ok(())
            }
            Command::MoveTo(target) => {
                if self.mode()? == ControlMode::Step {
                    return s
                        .set_target_position(target)
                        .map_err(|c| drive_error("set the target position", c));
                }
                // From run mode: the target first (run mode left it at the end of the range), then the
                // step-mode speed in place of the signed run velocity.
                s.set_control_mode(ControlMode::Step)
                    .map_err(|c| drive_error("set step mode", c))?;
                s.set_target_position(target)
                    .map_err(|c| drive_error("set the target position", c))?;
                s.set_velocity_limit(self.speed)
                    .map_err(|c| drive_error("set the velocity limit", c))
            }
            Command::Run(velocity) => {
                if self.mode()? != ControlMode::Run {
                    s.set_control_mode(ControlMode::Run)
                        .map_err(|c| drive_error("set run mode", c))?;
                }
                s.set_velocity_limit(velocity)
                    .map_err(|c| drive_error("set the velocity", c))
            }
            Command::Stop => match self.mode()? {
                ControlMode::Step => {
                    let here = s.position().map_err(|c| drive_error("read the position", c))?;
                    s.set_target_position(here).map_err(|c| drive_error("stop", c))
                }
                ControlMode::Run => s.set_velocity_limit(0.0).map_err(|c| drive_error("stop", c)),
            },
            Command::Zero(position) => {
                let current = s.position().map_err(|c| drive_error("read the position", c))?;
                s.add_position_offset(position - current)
                    .map_err(|c| drive_error("set the zero", c))?;
                self.state.zeroed(readings(s));
                Ok(())
            }
        }
    }

    fn mode(&self) -> Result<ControlMode, DriveError> {
        self.stepper
            .control_mode()
            .map_err(|c| drive_error("read the control mode", c))
    }

    /// Closes and reopens the channel (after a failsafe): the library resets it, so the zero is lost.
    fn reopen(&mut self, options: &PhidgetOptions) -> Result<(), DriveError> {
        self.stepper.close().map_err(|c| drive_error("close the channel", c))?;
        self.state.closed();
        match self.stepper.open_wait(options.open_timeout) {
            Ok(()) => {
                self.set_up_if_reattached(options);
                Ok(())
            }
            Err(code) => {
                self.open_in_background();
                Err(drive_error("reopen the channel", code))
            }
        }
    }
}

fn set_address(stepper: &mut Stepper, address: &PhidgetAddress) -> Result<(), ReturnCode> {
    stepper.set_serial_number(address.serial.unwrap_or(PHIDGET_SERIALNUMBER_ANY))?;
    stepper.set_hub_port(address.hub_port.unwrap_or(PHIDGET_HUBPORT_ANY))?;
    stepper.set_channel(address.channel)?;
    stepper.set_is_hub_port_device(address.is_hub_port_device)
}

/// Attach, detach and position change through the crate (its only motion handler: see `sys` for the others).
fn register_crate_handlers(stepper: &mut Stepper, state: &Arc<CoilState>) -> Result<(), ReturnCode> {
    let on_attach = Arc::clone(state);
    stepper.set_on_attach_handler(move |s: &mut Stepper| on_attach.attached(readings(s)))?;
    let on_detach = Arc::clone(state);
    stepper.set_on_detach_handler(move |_: &mut Stepper| on_detach.detached())?;
    let on_position = Arc::clone(state);
    stepper.set_on_position_change_handler(move |_: &Stepper, position| on_position.position_changed(position))
}

/// The library's cached values (getters do not wait for the board); `None` where it has none.
fn readings(stepper: &Stepper) -> Readings {
    Readings {
        position: stepper.position().ok(),
        velocity: sys::velocity(stepper).ok(),
        engaged: stepper.engaged().ok(),
        moving: stepper.is_moving().ok(),
    }
}
