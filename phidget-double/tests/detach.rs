//! Unplugging and re-plugging, closing and reopening: what the app must survive.

mod common;

use cablebot_phidget_double::{self as double, Address, BoardKind};
use common::{begin, on_stopped, open_on, run_for, stepper_for, WAIT};
use phidget::devices::stepper::Stepper;
use phidget::{Phidget, ReturnCode};
use std::sync::mpsc;
use std::time::Duration;

#[test]
fn unplug_mid_move_detaches_and_replug_resets_the_channel() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(3001, 1);
    let mut s = stepper_for(addr);
    let (att_tx, att_rx) = mpsc::channel();
    let (det_tx, det_rx) = mpsc::channel();
    s.set_on_attach_handler(move |_: &mut Stepper| {
        let _ = att_tx.send(());
    })
    .unwrap();
    s.set_on_detach_handler(move |st: &mut Stepper| {
        // Addressing is still readable while detaching; board state is not.
        let _ = det_tx.send((st.serial_number().unwrap(), st.position().err()));
    })
    .unwrap();
    double::plug(addr, BoardKind::Stc1005).unwrap();
    s.open_wait(Duration::from_secs(5)).unwrap();
    att_rx.recv_timeout(WAIT).expect("first attach");

    s.set_rescale_factor(0.5).unwrap();
    s.set_engaged(true).unwrap();
    s.set_target_position(20000.0).unwrap();
    run_for(Duration::from_millis(1500), Duration::from_millis(50));
    s.add_position_offset(100.0).unwrap();
    double::unplug(addr).unwrap();
    let (serial, pos_err) = det_rx.recv_timeout(WAIT).expect("detach handler fired");
    assert_eq!((serial, pos_err), (3001, Some(ReturnCode::NotAttached)));
    assert!(s.is_open().unwrap(), "an unplug does not close the channel");
    assert!(!s.is_attached().unwrap());
    assert_eq!(s.position(), Err(ReturnCode::NotAttached));
    assert_eq!(s.set_target_position(0.0), Err(ReturnCode::NotAttached));
    assert_eq!(s.engaged(), Err(ReturnCode::NotAttached));
    let shaft = double::true_position(addr).unwrap();
    assert!(shaft > 0.0 && shaft < 40000.0, "stopped part-way: {shaft}");
    run_for(Duration::from_secs(1), Duration::from_millis(50));
    assert_eq!(
        double::true_position(addr).unwrap(),
        shaft,
        "an unpowered board does not move"
    );

    double::plug(addr, BoardKind::Stc1005).unwrap();
    att_rx.recv_timeout(WAIT).expect("re-attach without reopening");
    double::wait_idle(WAIT).unwrap();
    assert!(s.is_attached().unwrap());
    assert_eq!(s.rescale_factor().unwrap(), 1.0, "rescale lost");
    assert!(!s.engaged().unwrap(), "disengaged after attach");
    assert_eq!(s.position().unwrap(), 0.0, "STC count restarts at 0: the zero is lost");
    assert_eq!(s.target_position().unwrap(), 0.0);
    assert_eq!(
        double::true_position(addr).unwrap(),
        shaft,
        "the shaft itself did not move"
    );
}

#[test]
fn close_resets_the_board_and_reopen_resets_the_channel() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(3010, 0);
    let mut s = open_on(addr, BoardKind::Stc1005);
    let stop_rx = on_stopped(&s);
    s.set_engaged(true).unwrap();
    s.set_target_position(3000.0).unwrap();
    run_for(Duration::from_secs(2), Duration::from_millis(50));
    stop_rx.try_recv().expect("arrived");
    s.set_target_position(90000.0).unwrap();
    run_for(Duration::from_millis(500), Duration::from_millis(50));
    s.close().unwrap();
    let shaft = double::true_position(addr).unwrap();
    run_for(Duration::from_secs(1), Duration::from_millis(50));
    assert_eq!(
        double::true_position(addr).unwrap(),
        shaft,
        "close stops and disengages the board"
    );
    assert!(stop_rx.try_recv().is_err(), "no events after close");

    s.open_wait(Duration::from_secs(5)).unwrap();
    assert!(!s.engaged().unwrap());
    assert_eq!(s.position().unwrap(), 0.0);
}

#[test]
fn a_1063_keeps_its_count_across_close_but_not_across_unplug() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(3020, 0);
    let mut s = open_on(addr, BoardKind::Phidget1063);
    let stop_rx = on_stopped(&s);
    s.set_engaged(true).unwrap();
    s.set_target_position(4000.0).unwrap();
    run_for(Duration::from_secs(2), Duration::from_millis(50));
    stop_rx.try_recv().expect("arrived");
    s.add_position_offset(-4000.0).unwrap();
    s.close().unwrap();
    s.open_wait(Duration::from_secs(5)).unwrap();
    assert_eq!(s.position().unwrap(), 4000.0, "board count kept, library offset lost");
    double::unplug(addr).unwrap();
    double::plug(addr, BoardKind::Phidget1063).unwrap();
    double::wait_idle(WAIT).unwrap();
    assert!(s.is_attached().unwrap());
    assert_eq!(s.position().unwrap(), 0.0, "power cycle restarts the count");
}

#[test]
fn dropping_a_stepper_releases_the_board() {
    let _g = begin();
    let addr = Address::new(3030, 0);
    let s = open_on(addr, BoardKind::Stc1005);
    drop(s);
    let mut again = stepper_for(addr);
    again
        .open_wait(Duration::from_secs(5))
        .expect("the board is free again after drop");
    assert_eq!(
        double::plug(addr, BoardKind::Stc1005),
        Err(double::HookError::DUPLICATE)
    );
    assert_eq!(double::unplug(Address::new(3031, 0)), Err(double::HookError::NO_ENTITY));
}
