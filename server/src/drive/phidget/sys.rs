//! The few libphidget22 calls the `phidget` crate lacks, through `phidget_sys`: the stopped, velocity and error
//! handlers (the crate shares one slot between its motion handlers and has no error handler) and
//! `PhidgetStepper_getVelocity`. The only unsafe code of the backend.
#![allow(unsafe_code)]

use super::state::CoilState;
use phidget::devices::stepper::Stepper;
use phidget::{Phidget, ReturnCode};
use phidget_sys as ffi;
use std::ffi::{c_char, c_void, CStr};
use std::sync::Arc;

/// The context of a channel's raw handlers: one strong count of the coil's state, kept until this is dropped.
///
/// Drop it only after the `Stepper` it was registered on: dropping a `Stepper` closes and deletes the channel,
/// and `PhidgetStepper_delete` waits for a running handler and calls none afterwards.
pub struct Handlers {
    state: *const CoilState,
}

impl Handlers {
    pub fn new(state: Arc<CoilState>) -> Self {
        Handlers {
            state: Arc::into_raw(state),
        }
    }

    /// Registers the stopped, velocity change and error handlers of `stepper`, all pointing at this context.
    pub fn register(&self, stepper: &Stepper) -> Result<(), ReturnCode> {
        let ctx = self.state as *mut c_void;
        let channel = *stepper.as_channel();
        // SAFETY: `channel` is a live handle owned by `stepper`; `ctx` points to a `CoilState` kept alive by
        // this `Handlers` until after the channel is deleted (see the type's documentation), and the callbacks
        // only read it through `&CoilState`, which is `Sync`.
        ReturnCode::result(unsafe { ffi::PhidgetStepper_setOnStoppedHandler(channel, Some(on_stopped), ctx) })?;
        // SAFETY: as above.
        ReturnCode::result(unsafe {
            ffi::PhidgetStepper_setOnVelocityChangeHandler(channel, Some(on_velocity_change), ctx)
        })?;
        // SAFETY: as above; the stepper's handle is also a valid `PhidgetHandle`.
        ReturnCode::result(unsafe { ffi::Phidget_setOnErrorHandler(stepper.as_handle(), Some(on_error), ctx) })
    }
}

impl Drop for Handlers {
    fn drop(&mut self) {
        // SAFETY: `state` came from `Arc::into_raw` in `new` and is released exactly once, here.
        drop(unsafe { Arc::from_raw(self.state) });
    }
}

/// The current velocity (counts/s, signed), from the library's cache.
pub fn velocity(stepper: &Stepper) -> Result<f64, ReturnCode> {
    let mut velocity = 0.0;
    // SAFETY: a live handle and a valid out-pointer for the duration of the call.
    ReturnCode::result(unsafe { ffi::PhidgetStepper_getVelocity(*stepper.as_channel(), &mut velocity) })?;
    Ok(velocity)
}

unsafe extern "C" fn on_stopped(_channel: ffi::PhidgetStepperHandle, ctx: *mut c_void) {
    // SAFETY: `ctx` is the `CoilState` of a live `Handlers` (see `Handlers::register`).
    let state = unsafe { &*(ctx as *const CoilState) };
    state.stopped();
}

unsafe extern "C" fn on_velocity_change(_channel: ffi::PhidgetStepperHandle, ctx: *mut c_void, velocity: f64) {
    // SAFETY: as in `on_stopped`.
    let state = unsafe { &*(ctx as *const CoilState) };
    state.velocity_changed(velocity);
}

unsafe extern "C" fn on_error(_channel: ffi::PhidgetHandle, ctx: *mut c_void, code: u32, description: *const c_char) {
    // SAFETY: as in `on_stopped`.
    let state = unsafe { &*(ctx as *const CoilState) };
    if code == ffi::Phidget_ErrorEventCode_EEPHIDGET_FAILSAFE {
        state.failsafe();
        return;
    }
    let description = if description.is_null() {
        format!("board error {code}")
    } else {
        // SAFETY: the library passes a NUL-terminated string valid for the duration of the callback.
        unsafe { CStr::from_ptr(description) }.to_string_lossy().into_owned()
    };
    // Lost or late data packets are worth an event, not a red coil.
    let lasting = !matches!(
        code,
        ffi::Phidget_ErrorEventCode_EEPHIDGET_OVERRUN | ffi::Phidget_ErrorEventCode_EEPHIDGET_PACKETLOST
    );
    state.error(description, lasting);
}
