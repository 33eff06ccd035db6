//! Argument checking, injected failures and Phidget_getLastError.

mod common;

use cablebot_phidget_double::{self as double, Address, BoardKind};
use common::{begin, last_error, open_on};
use phidget::devices::stepper::ControlMode;
use phidget::{Phidget, ReturnCode};
use std::time::Duration;

#[test]
fn out_of_range_values_are_rejected_and_leave_settings_alone() {
    let _g = begin();
    let s = open_on(Address::new(5001, 0), BoardKind::Stc1005);
    assert_eq!(s.set_velocity_limit(115001.0), Err(ReturnCode::InvalidArg));
    assert_eq!(
        s.set_velocity_limit(-1.0),
        Err(ReturnCode::InvalidArg),
        "negative only in RUN"
    );
    assert_eq!(s.velocity_limit().unwrap(), 10000.0);
    assert_eq!(s.set_acceleration(1.0), Err(ReturnCode::InvalidArg));
    assert_eq!(s.set_acceleration(1.1e7), Err(ReturnCode::InvalidArg));
    assert_eq!(s.set_data_interval(99), Err(ReturnCode::InvalidArg));
    assert_eq!(s.set_data_interval(60001), Err(ReturnCode::InvalidArg));
    assert_eq!(s.set_current_limit(4.5), Err(ReturnCode::InvalidArg));
    assert_eq!(s.set_holding_current_limit(-0.1), Err(ReturnCode::InvalidArg));
    assert_eq!(s.set_rescale_factor(0.0), Err(ReturnCode::InvalidArg));
    assert_eq!(s.set_target_position(2e15), Err(ReturnCode::InvalidArg));
    assert_eq!(s.target_position().unwrap(), 0.0);
    let (code, detail) = last_error();
    assert_eq!(code, ReturnCode::InvalidArg as u32);
    assert!(detail.contains("target"), "{detail}");
    s.set_control_mode(ControlMode::Run).unwrap();
    s.set_velocity_limit(-115000.0).unwrap();
    // Limits follow the rescale factor: 1 unit = 10 counts.
    s.set_rescale_factor(10.0).unwrap();
    assert_eq!(s.set_velocity_limit(1_150_001.0), Err(ReturnCode::InvalidArg));
    s.set_velocity_limit(1_150_000.0).unwrap();
}

#[test]
fn the_1063_limits_apply_to_a_1063() {
    let _g = begin();
    let s = open_on(Address::new(5010, 0), BoardKind::Phidget1063);
    assert_eq!(s.set_acceleration(3999.0), Err(ReturnCode::InvalidArg));
    assert_eq!(s.set_velocity_limit(32769.0), Err(ReturnCode::InvalidArg));
    s.set_data_interval(8).unwrap();
    assert_eq!(s.set_data_interval(7), Err(ReturnCode::InvalidArg));
}

#[test]
fn injected_failures_hit_the_named_call_once() {
    let _g = begin();
    let s = open_on(Address::new(5020, 0), BoardKind::Stc1005);
    double::fail_next("PhidgetStepper_setTargetPosition", ReturnCode::Timeout as u32).unwrap();
    s.set_engaged(true).expect("other calls are not affected");
    assert_eq!(s.set_target_position(100.0), Err(ReturnCode::Timeout));
    assert_eq!(s.target_position().unwrap(), 0.0, "the failed call had no effect");
    s.set_target_position(100.0).expect("only the next call fails");
    double::fail_next("*", ReturnCode::Io as u32).unwrap();
    assert_eq!(s.engaged(), Err(ReturnCode::Io));
    assert!(s.engaged().unwrap());
    assert_eq!(double::fail_next("x", 0), Err(double::HookError::INVALID_ARG));
}

#[test]
fn open_can_be_made_to_fail() {
    let _g = begin();
    let addr = Address::new(5030, 0);
    double::plug(addr, BoardKind::Stc1005).unwrap();
    double::fail_next("Phidget_openWaitForAttachment", ReturnCode::Access as u32).unwrap();
    let mut s = common::stepper_for(addr);
    assert_eq!(s.open_wait(Duration::from_secs(1)), Err(ReturnCode::Access));
    assert!(!s.is_open().unwrap());
    s.open_wait(Duration::from_secs(5)).unwrap();
}
