//! Shared helpers for the integration tests: a lock that serialises the tests of one binary (the double's state
//! is global to the process, like the real library's), and handlers the `phidget` crate cannot register.
#![allow(unsafe_code)] // registering C handlers through phidget_sys, as the app will have to
#![allow(dead_code)] // each test binary uses a different subset

use cablebot_phidget_double as double;
use phidget::devices::stepper::Stepper;
use phidget::{ffi, Phidget, ReturnCode};
use std::ffi::{c_char, c_void, CStr};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// Generous bound for anything that should happen "soon": never reached when the double works.
pub const WAIT: Duration = Duration::from_secs(10);

static SERIAL: Mutex<()> = Mutex::new(());

/// Run one test at a time with a clean double: no boards, time scale 1.
pub fn begin() -> MutexGuard<'static, ()> {
    let guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    double::reset();
    double::wait_idle(WAIT).expect("events of the previous test drain");
    guard
}

/// A stepper channel addressed to `addr`, not yet open.
pub fn stepper_for(addr: double::Address) -> Stepper {
    let mut s = Stepper::new();
    s.set_serial_number(addr.serial).expect("serial");
    s.set_hub_port(addr.hub_port).expect("hub port");
    s.set_channel(addr.channel).expect("channel");
    s
}

/// Plug `kind` at `addr` and open a channel on it.
pub fn open_on(addr: double::Address, kind: double::BoardKind) -> Stepper {
    double::plug(addr, kind).expect("plug");
    let mut s = stepper_for(addr);
    s.open_wait(Duration::from_secs(5))
        .expect("open_wait on a plugged board");
    s
}

/// Advance the simulation (time scale 0) by `total` in `chunk` steps, delivering events after each chunk.
pub fn run_for(total: Duration, chunk: Duration) {
    let mut left = total;
    while !left.is_zero() {
        let d = left.min(chunk);
        double::advance(d);
        double::wait_idle(WAIT).expect("events delivered");
        left -= d;
    }
}

unsafe extern "C" fn stopped_cb(_ch: ffi::PhidgetStepperHandle, ctx: *mut c_void) {
    // SAFETY: ctx is the leaked Sender registered in `on_stopped`.
    let tx = unsafe { &*(ctx as *const Sender<Instant>) };
    let _ = tx.send(Instant::now());
}

/// Stopped events of `s`, through phidget_sys: the crate shares one slot between the motion handlers.
pub fn on_stopped(s: &Stepper) -> Receiver<Instant> {
    let (tx, rx) = mpsc::channel();
    // Leaked on purpose: the handler may run until the channel is deleted.
    let ctx = Box::into_raw(Box::new(tx)) as *mut c_void;
    // SAFETY: valid handle and a callback/context pair that stays valid for the process.
    let rc = unsafe { ffi::PhidgetStepper_setOnStoppedHandler(*s.as_channel(), Some(stopped_cb), ctx) };
    ReturnCode::result(rc).expect("set stopped handler");
    rx
}

unsafe extern "C" fn error_cb(_ch: ffi::PhidgetHandle, ctx: *mut c_void, code: u32, desc: *const c_char) {
    // SAFETY: ctx is the leaked Sender registered in `on_error`; desc is a NUL-terminated string.
    let tx = unsafe { &*(ctx as *const Sender<(u32, String)>) };
    let desc = unsafe { CStr::from_ptr(desc) }.to_string_lossy().into_owned();
    let _ = tx.send((code, desc));
}

/// Error events of `s` (failsafe, …): the crate has no error handler.
pub fn on_error(s: &Stepper) -> Receiver<(u32, String)> {
    let (tx, rx) = mpsc::channel();
    let ctx = Box::into_raw(Box::new(tx)) as *mut c_void;
    // SAFETY: as in `on_stopped`.
    let rc = unsafe { ffi::Phidget_setOnErrorHandler(s.as_handle(), Some(error_cb), ctx) };
    ReturnCode::result(rc).expect("set error handler");
    rx
}

/// PhidgetStepper_getVelocity, missing from the crate.
pub fn velocity(s: &Stepper) -> Result<f64, ReturnCode> {
    let mut v = 0.0;
    // SAFETY: valid handle and out-pointer.
    ReturnCode::result(unsafe { ffi::PhidgetStepper_getVelocity(*s.as_channel(), &mut v) })?;
    Ok(v)
}

/// Phidget_getLastError: (code, detail) of this thread's last failed call.
pub fn last_error() -> (u32, String) {
    let mut code = 0u32;
    let mut desc: *const c_char = std::ptr::null();
    let mut buf = [0 as c_char; 256];
    let mut len = buf.len();
    // SAFETY: all pointers are valid for the call; len is the buffer's size.
    let rc = unsafe { ffi::Phidget_getLastError(&mut code, &mut desc, buf.as_mut_ptr(), &mut len) };
    ReturnCode::result(rc).expect("getLastError");
    // SAFETY: the library NUL-terminates within `len`.
    let detail = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_string_lossy().into_owned();
    (code, detail)
}
