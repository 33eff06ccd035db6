//! A test double of libphidget22 for stepper boards, at the C ABI.
//!
//! Linking this crate into a binary that also uses `phidget` / `phidget-sys` makes `-lphidget22` resolve to a
//! simulated library (`csrc/phidget22_double.c`) instead of the real one: channels open, attach, move on a
//! trapezoidal profile and fire their handlers as on the hardware, on boards that tests plug in and pull out with
//! the hooks below. See `README.md` for what is simulated and what is not.
//!
//! All state is global to the process (like the real library): tests in one binary share it. Give each test its
//! own serial numbers, or serialise the tests, and call [`reset`] only when no other test is running.
#![allow(unsafe_code)] // FFI to the C double; each call passes plain values or a valid out-pointer.

use std::ffi::CString;
use std::fmt;
use std::time::Duration;

mod ffi {
    use std::ffi::c_char;

    extern "C" {
        pub fn cbdouble_plug(serial: i32, hub_port: i32, channel: i32, kind: i32) -> u32;
        pub fn cbdouble_unplug(serial: i32, hub_port: i32, channel: i32) -> u32;
        pub fn cbdouble_set_time_scale(scale: f64);
        pub fn cbdouble_time_scale() -> f64;
        pub fn cbdouble_sim_time() -> f64;
        pub fn cbdouble_advance(ms: f64);
        pub fn cbdouble_fail_next(function_name: *const c_char, code: u32) -> u32;
        pub fn cbdouble_reset();
        pub fn cbdouble_true_position(serial: i32, hub_port: i32, channel: i32, counts: *mut f64) -> u32;
        pub fn cbdouble_slip(serial: i32, hub_port: i32, channel: i32, counts: f64) -> u32;
        pub fn cbdouble_wait_idle(timeout_ms: u32) -> u32;
    }
}

/// A Phidget22 return code from a hook (same numbering as `phidget::ReturnCode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HookError(pub u32);

impl HookError {
    /// No such board.
    pub const NO_ENTITY: HookError = HookError(2);
    /// A wait ran out of time.
    pub const TIMEOUT: HookError = HookError(3);
    /// Bad argument.
    pub const INVALID_ARG: HookError = HookError(21);
    /// That board is already plugged in.
    pub const DUPLICATE: HookError = HookError(27);
}

impl fmt::Display for HookError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "phidget double hook failed with code {}", self.0)
    }
}

impl std::error::Error for HookError {}

fn check(code: u32) -> Result<(), HookError> {
    match code {
        0 => Ok(()),
        c => Err(HookError(c)),
    }
}

/// Which board to simulate: limits and defaults are those libphidget22 uses for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoardKind {
    /// 1063 PhidgetStepper Bipolar 1-Motor (USB): data interval 8–60000 ms, ≤ 32768 counts/s,
    /// 4000–1 020 000 counts/s², keeps its count across close/open, no failsafe, no holding current.
    Phidget1063 = 1,
    /// STC1005-like VINT board (STC100x limits): data interval 100–60000 ms, ≤ 115 000 counts/s,
    /// 2–10 000 000 counts/s², count back to 0 on every attach, failsafe 500–30000 ms, holding current.
    Stc1005 = 2,
}

/// Where a board is plugged: what a channel matches on with its serial number, hub port and channel.
/// For a 1063 (USB, no hub) use hub port 0 and leave the channel's hub port at "any" or 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Address {
    /// Device serial number (for VINT boards, the hub's).
    pub serial: i32,
    /// VINT hub port.
    pub hub_port: i32,
    /// Channel index on the board (0 for both kinds).
    pub channel: i32,
}

impl Address {
    /// Board `serial` on `hub_port`, channel 0.
    pub const fn new(serial: i32, hub_port: i32) -> Self {
        Address {
            serial,
            hub_port,
            channel: 0,
        }
    }
}

/// Plug a board in; an open channel that matches attaches and its attach handler fires.
/// Errors: [`HookError::DUPLICATE`] if it is already plugged.
pub fn plug(addr: Address, kind: BoardKind) -> Result<(), HookError> {
    // SAFETY: plain values.
    check(unsafe { ffi::cbdouble_plug(addr.serial, addr.hub_port, addr.channel, kind as i32) })
}

/// Pull a board out: its channel detaches (detach handler) and stays open, so [`plug`] re-attaches it, reset.
/// Errors: [`HookError::NO_ENTITY`] if it is not plugged.
pub fn unplug(addr: Address) -> Result<(), HookError> {
    // SAFETY: plain values.
    check(unsafe { ffi::cbdouble_unplug(addr.serial, addr.hub_port, addr.channel) })
}

/// Simulated seconds per wall-clock second (default 1). 0 freezes the boards; then only [`advance`] moves them.
pub fn set_time_scale(scale: f64) {
    // SAFETY: plain value.
    unsafe { ffi::cbdouble_set_time_scale(scale) }
}

/// The current time scale.
pub fn time_scale() -> f64 {
    // SAFETY: no arguments.
    unsafe { ffi::cbdouble_time_scale() }
}

/// Simulated time since the library started (or since [`reset`]).
pub fn sim_time() -> Duration {
    // SAFETY: no arguments.
    Duration::from_secs_f64(unsafe { ffi::cbdouble_sim_time() }.max(0.0))
}

/// Run the simulation for `d` of simulated time now, on this thread. Events are queued; see [`wait_idle`].
pub fn advance(d: Duration) {
    // SAFETY: plain value.
    unsafe { ffi::cbdouble_advance(d.as_secs_f64() * 1000.0) }
}

/// Make the next call of the C function `function` (e.g. `"PhidgetStepper_setTargetPosition"`, or `"*"` for
/// any API call) return `code` (a `phidget::ReturnCode` value) without effect. Failures queue up.
pub fn fail_next(function: &str, code: u32) -> Result<(), HookError> {
    let name = CString::new(function).map_err(|_| HookError::INVALID_ARG)?;
    // SAFETY: `name` is a valid NUL-terminated string for the duration of the call; the C side copies it.
    check(unsafe { ffi::cbdouble_fail_next(name.as_ptr(), code) })
}

/// Unplug and forget every board, drop pending failures, time scale 1, simulated time 0.
pub fn reset() {
    // SAFETY: no arguments.
    unsafe { ffi::cbdouble_reset() }
}

/// Where the shaft really is, in 1/16 steps: the board's count plus any [`slip`], and unlike the board's
/// count it survives unplugging and resets.
pub fn true_position(addr: Address) -> Result<f64, HookError> {
    let mut counts = 0.0;
    // SAFETY: `counts` is a valid, writable f64 for the duration of the call.
    check(unsafe { ffi::cbdouble_true_position(addr.serial, addr.hub_port, addr.channel, &mut counts) })?;
    Ok(counts)
}

/// Turn the shaft by `counts` behind the controller's back (missed steps, a back-driven drum).
pub fn slip(addr: Address, counts: f64) -> Result<(), HookError> {
    // SAFETY: plain values.
    check(unsafe { ffi::cbdouble_slip(addr.serial, addr.hub_port, addr.channel, counts) })
}

/// Wait until every queued event has been delivered to its handler. `Duration::ZERO` waits forever.
pub fn wait_idle(timeout: Duration) -> Result<(), HookError> {
    let ms = u32::try_from(timeout.as_millis()).unwrap_or(u32::MAX);
    // SAFETY: plain value.
    check(unsafe { ffi::cbdouble_wait_idle(ms) })
}
