//! Opening, attaching and the getters, through the real `phidget` crate.

mod common;

use cablebot_phidget_double::{self as double, Address, BoardKind};
use common::{begin, open_on, stepper_for, WAIT};
use phidget::devices::stepper::{ControlMode, Stepper};
use phidget::{Phidget, ReturnCode};
use std::sync::mpsc;
use std::time::{Duration, Instant};

#[test]
fn open_wait_without_a_board_times_out_and_closes() {
    let _g = begin();
    let mut s = stepper_for(Address::new(1001, 0));
    let start = Instant::now();
    let err = s.open_wait(Duration::from_millis(200)).expect_err("no board plugged");
    assert_eq!(err, ReturnCode::Timeout);
    assert!(
        start.elapsed() >= Duration::from_millis(200),
        "returned before the timeout"
    );
    assert_eq!(
        err.to_string(),
        "Timed Out",
        "description comes from Phidget_getErrorDescription"
    );
    assert!(!s.is_open().unwrap(), "the library closes the channel on timeout");
    assert_eq!(s.position(), Err(ReturnCode::NotAttached));
    assert_eq!(s.set_engaged(true), Err(ReturnCode::NotAttached));
    // A board plugged after the timeout does not attach the closed channel.
    double::plug(Address::new(1001, 0), BoardKind::Stc1005).unwrap();
    double::wait_idle(WAIT).unwrap();
    assert!(!s.is_attached().unwrap());
}

#[test]
fn a_board_on_another_port_does_not_match() {
    let _g = begin();
    double::plug(Address::new(1002, 1), BoardKind::Stc1005).unwrap();
    let mut s = stepper_for(Address::new(1002, 0));
    assert_eq!(s.open_wait(Duration::from_millis(100)), Err(ReturnCode::Timeout));
    let mut s = stepper_for(Address::new(1003, 1));
    assert_eq!(
        s.open_wait(Duration::from_millis(100)),
        Err(ReturnCode::Timeout),
        "other serial"
    );
}

#[test]
fn plug_fires_attach_and_the_handler_can_call_the_library() {
    let _g = begin();
    let addr = Address::new(1010, 2);
    let mut s = stepper_for(addr);
    let (tx, rx) = mpsc::channel();
    s.set_on_attach_handler(move |st: &mut Stepper| {
        // No lock is held in a handler: getters and setters work here, as the app's attach code needs.
        Stepper::set_data_interval(st, 120).expect("setter inside attach handler");
        let _ = tx.send((
            st.serial_number().unwrap(),
            st.hub_port().unwrap(),
            st.data_interval().unwrap(),
        ));
    })
    .unwrap();
    s.open().expect("open returns at once");
    assert!(
        rx.recv_timeout(Duration::from_millis(100)).is_err(),
        "no board yet, no attach"
    );
    assert!(!s.is_attached().unwrap());
    double::plug(addr, BoardKind::Stc1005).unwrap();
    let (serial, port, interval) = rx.recv_timeout(WAIT).expect("attach handler fired");
    assert_eq!((serial, port, interval), (1010, 2, 120));
    double::wait_idle(WAIT).unwrap();
    assert!(s.is_attached().unwrap());
    assert_eq!(s.data_interval().unwrap(), 120);
}

#[test]
fn stc_defaults_and_limits_after_attach() {
    let _g = begin();
    let s = open_on(Address::new(1020, 3), BoardKind::Stc1005);
    assert!(s.is_attached().unwrap(), "open_wait returns once the attach has run");
    assert_eq!(s.device_sku().unwrap(), "STC1005");
    assert_eq!(s.channel_class().unwrap(), phidget::ChannelClass::Stepper);
    assert_eq!(s.serial_number().unwrap(), 1020);
    assert_eq!(s.hub_port().unwrap(), 3);
    assert_eq!(s.channel().unwrap(), 0);
    assert_eq!(s.position().unwrap(), 0.0);
    assert_eq!(s.target_position().unwrap(), 0.0);
    assert_eq!(s.rescale_factor().unwrap(), 1.0);
    assert!(!s.engaged().unwrap());
    assert!(!s.is_moving().unwrap());
    assert_eq!(s.control_mode().unwrap(), ControlMode::Step);
    assert_eq!(s.velocity_limit().unwrap(), 10000.0);
    assert_eq!(s.acceleration().unwrap(), 10000.0);
    assert_eq!(s.data_interval().unwrap(), 250);
    assert_eq!(
        (s.min_data_interval().unwrap(), s.max_data_interval().unwrap()),
        (100, 60000)
    );
    assert_eq!(s.max_velocity_limit().unwrap(), 115000.0);
    assert_eq!(s.min_velocity_limit().unwrap(), 0.0);
    assert_eq!(
        (s.min_acceleration().unwrap(), s.max_acceleration().unwrap()),
        (2.0, 10_000_000.0)
    );
    assert_eq!((s.min_position().unwrap(), s.max_position().unwrap()), (-1e15, 1e15));
    assert_eq!(s.current_limit().unwrap(), 1.0);
    assert_eq!(s.max_current_limit().unwrap(), 4.0);
    assert_eq!(
        s.holding_current_limit(),
        Err(ReturnCode::UnknownVal),
        "unknown until set"
    );
    s.set_holding_current_limit(0.5).unwrap();
    assert_eq!(s.holding_current_limit().unwrap(), 0.5);
    assert_eq!(s.min_failsafe_time().unwrap(), Duration::from_millis(500));
    assert_eq!(s.max_failsafe_time().unwrap(), Duration::from_millis(30000));
    assert_eq!(common::velocity(&s).unwrap(), 0.0);
}

#[test]
fn the_1063_has_its_own_limits_and_lacks_failsafe_and_holding_current() {
    let _g = begin();
    let s = open_on(Address::new(1030, 0), BoardKind::Phidget1063);
    assert_eq!(s.device_sku().unwrap(), "1063");
    assert_eq!(s.data_interval().unwrap(), 256);
    assert_eq!(s.min_data_interval().unwrap(), 8);
    assert_eq!(s.max_velocity_limit().unwrap(), 32768.0);
    assert_eq!(
        (s.min_acceleration().unwrap(), s.max_acceleration().unwrap()),
        (4000.0, 1_020_000.0)
    );
    assert_eq!(s.max_position().unwrap(), 549_755_813_887.0);
    assert_eq!(s.max_current_limit().unwrap(), 2.492);
    assert_eq!(s.holding_current_limit(), Err(ReturnCode::Unsupported));
    assert_eq!(s.set_holding_current_limit(0.5), Err(ReturnCode::Unsupported));
    assert_eq!(s.min_failsafe_time(), Err(ReturnCode::Unsupported));
    assert_eq!(
        s.enable_failsafe(Duration::from_millis(1000)),
        Err(ReturnCode::Unsupported)
    );
    assert_eq!(s.reset_failsafe(), Err(ReturnCode::Unsupported));
}

#[test]
fn one_board_serves_one_channel_and_passes_on_after_close() {
    let _g = begin();
    let addr = Address::new(1040, 0);
    let mut first = open_on(addr, BoardKind::Stc1005);
    let mut second = stepper_for(addr);
    assert_eq!(
        second.open_wait(Duration::from_millis(100)),
        Err(ReturnCode::Timeout),
        "board already taken"
    );
    second.open().unwrap();
    first.close().unwrap();
    assert_eq!(first.position(), Err(ReturnCode::NotAttached));
    double::wait_idle(WAIT).unwrap();
    assert!(second.is_attached().unwrap(), "the waiting channel gets the board");
}

#[test]
fn library_version_is_reported() {
    let _g = begin();
    let v = phidget::library_version().unwrap();
    assert!(v.starts_with("Phidget22 - Version 1.26"), "{v}");
    assert_eq!(phidget::library_version_number().unwrap(), "1.26");
}
