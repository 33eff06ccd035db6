//! Failsafe on a VINT board: expiry disengages, reports an error event, and blocks commands until reopened.

mod common;

use cablebot_phidget_double::{self as double, Address, BoardKind};
use common::{begin, on_error, on_stopped, open_on, run_for};
use phidget::{Phidget, ReturnCode};
use std::time::Duration;

const EEPHIDGET_FAILSAFE: u32 = phidget::ffi::Phidget_ErrorEventCode_EEPHIDGET_FAILSAFE;

#[test]
fn expiry_disengages_reports_and_blocks_until_reopen() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(4001, 0);
    let mut s = open_on(addr, BoardKind::Stc1005);
    let err_rx = on_error(&s);
    let stop_rx = on_stopped(&s);
    s.set_engaged(true).unwrap();
    s.enable_failsafe(Duration::from_millis(500)).unwrap();
    s.set_target_position(100000.0).unwrap();
    // Commands do not feed the failsafe; reset_failsafe does.
    for _ in 0..4 {
        run_for(Duration::from_millis(300), Duration::from_millis(50));
        s.reset_failsafe().unwrap();
    }
    assert!(err_rx.try_recv().is_err(), "fed every 300 ms: no expiry");
    run_for(Duration::from_millis(300), Duration::from_millis(50));
    s.set_target_position(100000.0).unwrap();
    run_for(Duration::from_millis(300), Duration::from_millis(50));

    let (code, desc) = err_rx.try_recv().expect("error event on expiry");
    assert_eq!(code, EEPHIDGET_FAILSAFE, "{desc}");
    stop_rx.try_recv().expect("the motor stopped");
    assert!(!s.engaged().unwrap(), "disengaged");
    let shaft = double::true_position(addr).unwrap();
    run_for(Duration::from_millis(500), Duration::from_millis(50));
    assert_eq!(double::true_position(addr).unwrap(), shaft);
    assert_eq!(s.set_engaged(true), Err(ReturnCode::Failsafe));
    assert_eq!(s.set_target_position(0.0), Err(ReturnCode::Failsafe));
    assert_eq!(s.reset_failsafe(), Err(ReturnCode::Failsafe));
    assert!(s.position().is_ok(), "getters still read the cache");

    s.close().unwrap();
    s.open_wait(Duration::from_secs(5)).unwrap();
    s.set_engaged(true).expect("reopened: commands work again");
    run_for(Duration::from_secs(1), Duration::from_millis(50));
    assert!(err_rx.try_recv().is_err(), "failsafe is off after reopening");
}

#[test]
fn failsafe_time_is_range_checked() {
    let _g = begin();
    let s = open_on(Address::new(4010, 0), BoardKind::Stc1005);
    assert_eq!(
        s.enable_failsafe(Duration::from_millis(499)),
        Err(ReturnCode::InvalidArg)
    );
    assert_eq!(
        s.enable_failsafe(Duration::from_millis(30001)),
        Err(ReturnCode::InvalidArg)
    );
    s.enable_failsafe(Duration::from_millis(30000)).unwrap();
}
