//! Motion: the trapezoidal profile, position/stopped events, zeroing, RUN mode and rescaling.
//! Most tests freeze the clock (time scale 0) and step it by hand, so the timings checked are exact.

mod common;

use cablebot_phidget_double::{self as double, Address, BoardKind};
use common::{begin, on_stopped, open_on, run_for, velocity, WAIT};
use phidget::devices::stepper::{ControlMode, Stepper};
use std::sync::mpsc;
use std::time::Duration;

const MS10: Duration = Duration::from_millis(10);

/// Position events of `s` through the crate's (single) motion handler slot.
fn positions(s: &mut Stepper) -> mpsc::Receiver<f64> {
    let (tx, rx) = mpsc::channel();
    s.set_on_position_change_handler(move |_, p| {
        let _ = tx.send(p);
    })
    .expect("position handler");
    rx
}

#[test]
fn step_move_follows_the_trapezoid_and_reports_arrival() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(2001, 0);
    let mut s = open_on(addr, BoardKind::Stc1005);
    let pos_rx = positions(&mut s);
    let stop_rx = on_stopped(&s);
    s.set_velocity_limit(10000.0).unwrap();
    s.set_acceleration(20000.0).unwrap();
    s.set_data_interval(100).unwrap();
    s.set_engaged(true).unwrap();
    assert!(!s.is_moving().unwrap(), "engaged on its target: nothing to do");
    s.set_target_position(32000.0).unwrap();
    assert!(s.is_moving().unwrap(), "the library marks a commanded move at once");

    let t0 = double::sim_time().as_secs_f64();
    let mut trace = vec![double::true_position(addr).unwrap()];
    let mut stopped_at = None;
    for _ in 0..600 {
        run_for(MS10, MS10);
        trace.push(double::true_position(addr).unwrap());
        if stop_rx.try_recv().is_ok() {
            stopped_at = Some(double::sim_time().as_secs_f64() - t0);
            break;
        }
    }
    // 32000 counts at 10000 counts/s, 20000 counts/s² ramps: 3.2 s cruise-equivalent + 0.5 s for the ramps.
    let t = stopped_at.expect("Stopped fired");
    assert!((t - 3.7).abs() <= 0.02, "move took {t} s, expected 3.7 s");

    let v: Vec<f64> = trace.windows(2).map(|w| (w[1] - w[0]) / 0.01).collect();
    let vmax = v.iter().cloned().fold(f64::MIN, f64::max);
    assert!(vmax <= 10000.0 * 1.001, "velocity limit exceeded: {vmax}");
    assert!(vmax >= 9990.0, "never reached cruise: {vmax}");
    assert!(v.iter().all(|&x| x >= 0.0), "no overshoot or reversal");
    for w in v.windows(2) {
        assert!(
            (w[1] - w[0]).abs() / 0.01 <= 20000.0 * 1.05,
            "acceleration exceeded: {w:?}"
        );
    }
    // Still accelerating 0.25 s in, cruising in the middle, braking near the end.
    assert!((v[24] - 5000.0).abs() < 300.0, "{}", v[24]);
    assert!((v[180] - 10000.0).abs() < 1.0);
    assert!(v[v.len() - 10] < 2500.0);

    let events: Vec<f64> = pos_rx.try_iter().collect();
    assert!(
        events.windows(2).all(|w| w[1] > w[0]),
        "one event per change, increasing"
    );
    assert_eq!(
        events.last().copied(),
        Some(32000.0),
        "final position reported before Stopped"
    );
    // One event per 100 ms data interval plus the final report.
    assert!((36..=39).contains(&events.len()), "{} position events", events.len());
    assert_eq!(s.position().unwrap(), 32000.0);
    assert!(!s.is_moving().unwrap());
    assert_eq!(velocity(&s).unwrap(), 0.0);
    assert_eq!(double::true_position(addr).unwrap(), 32000.0);
}

#[test]
fn the_simulation_thread_runs_on_its_own_at_the_time_scale() {
    let _g = begin();
    let addr = Address::new(2010, 0);
    let s = open_on(addr, BoardKind::Stc1005);
    let stop_rx = on_stopped(&s);
    double::set_time_scale(20.0);
    s.set_acceleration(20000.0).unwrap();
    s.set_engaged(true).unwrap();
    let t0 = double::sim_time();
    s.set_target_position(32000.0).unwrap();
    stop_rx
        .recv_timeout(WAIT)
        .expect("Stopped fired from the simulation thread");
    let took = (double::sim_time() - t0).as_secs_f64();
    assert!((3.6..4.2).contains(&took), "simulated {took} s");
    assert_eq!(double::true_position(addr).unwrap(), 32000.0);
}

#[test]
fn zeroing_with_add_position_offset_keeps_the_board_count() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(2020, 0);
    let s = open_on(addr, BoardKind::Stc1005);
    let stop_rx = on_stopped(&s);
    s.set_engaged(true).unwrap();
    s.set_target_position(5000.0).unwrap();
    run_for(Duration::from_secs(3), Duration::from_millis(50));
    stop_rx.try_recv().expect("arrived");
    assert_eq!(s.position().unwrap(), 5000.0);

    s.add_position_offset(-s.position().unwrap()).unwrap();
    assert_eq!(s.position().unwrap(), 0.0);
    assert_eq!(s.target_position().unwrap(), 0.0);
    assert_eq!(s.max_position().unwrap(), 1e15 - 5000.0);
    s.set_target_position(-1000.0).unwrap();
    run_for(Duration::from_secs(3), Duration::from_millis(50));
    stop_rx.try_recv().expect("arrived");
    assert_eq!(s.position().unwrap(), -1000.0);
    assert_eq!(
        double::true_position(addr).unwrap(),
        4000.0,
        "the board still counts from its own zero"
    );
}

#[test]
fn run_mode_turns_both_ways_and_stops_on_zero_velocity() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(2030, 0);
    let s = open_on(addr, BoardKind::Stc1005);
    let stop_rx = on_stopped(&s);
    s.set_data_interval(100).unwrap();
    s.set_control_mode(ControlMode::Run).unwrap();
    assert_eq!(s.min_velocity_limit().unwrap(), -115000.0, "RUN allows negative limits");
    s.set_engaged(true).unwrap();
    s.set_velocity_limit(5000.0).unwrap();
    assert!(s.is_moving().unwrap());
    assert_eq!(
        s.target_position().unwrap(),
        1e15,
        "RUN is a move to the end of the range"
    );
    run_for(Duration::from_secs(1), Duration::from_millis(50));
    assert_eq!(
        velocity(&s).unwrap(),
        5000.0,
        "reached 5000 counts/s after 0.5 s at 10000 counts/s²"
    );
    let forward = double::true_position(addr).unwrap();
    // 0.5 s ramp (1250 counts) + 0.5 s at speed (2500 counts).
    assert!((forward - 3750.0).abs() < 10.0, "{forward}");

    s.set_velocity_limit(-5000.0).unwrap();
    assert_eq!(s.velocity_limit().unwrap(), -5000.0, "sign kept in RUN");
    assert_eq!(s.target_position().unwrap(), -1e15);
    run_for(Duration::from_secs(2), Duration::from_millis(50));
    assert_eq!(velocity(&s).unwrap(), -5000.0);
    assert!(double::true_position(addr).unwrap() < forward, "turning backwards");
    assert!(stop_rx.try_recv().is_err(), "reversing is not a stop");

    s.set_velocity_limit(0.0).unwrap();
    run_for(Duration::from_millis(600), Duration::from_millis(50));
    stop_rx.try_recv().expect("Stopped after braking to 0");
    assert!(!s.is_moving().unwrap());
    assert_eq!(velocity(&s).unwrap(), 0.0);
    let rest = double::true_position(addr).unwrap();
    run_for(Duration::from_millis(500), Duration::from_millis(50));
    assert_eq!(double::true_position(addr).unwrap(), rest);
}

#[test]
fn rescale_turns_counts_into_metres_of_cable() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(2040, 0);
    let s = open_on(addr, BoardKind::Stc1005);
    let stop_rx = on_stopped(&s);
    let metres_per_count = 0.1 / 3200.0; // 10 cm drum circumference, 1.8° motor
    s.set_rescale_factor(metres_per_count).unwrap();
    s.set_velocity_limit(0.2).unwrap();
    s.set_acceleration(0.4).unwrap();
    assert!((s.velocity_limit().unwrap() - 0.2).abs() < 1e-12);
    assert!((s.acceleration().unwrap() - 0.4).abs() < 1e-12);
    assert!((s.max_velocity_limit().unwrap() - 115000.0 * metres_per_count).abs() < 1e-9);
    s.set_engaged(true).unwrap();
    s.set_target_position(0.5).unwrap();
    run_for(Duration::from_secs(5), Duration::from_millis(50));
    stop_rx.try_recv().expect("arrived");
    assert_eq!(
        double::true_position(addr).unwrap(),
        16000.0,
        "sent round(0.5 / rescale)"
    );
    assert!((s.position().unwrap() - 0.5).abs() < 1e-12);

    // A negative factor reverses the direction; offsets are in the scaled unit.
    s.set_rescale_factor(-1.0).unwrap();
    assert_eq!(s.position().unwrap(), -16000.0);
    s.add_position_offset(-s.position().unwrap()).unwrap();
    assert_eq!(s.position().unwrap(), 0.0);
    s.set_target_position(100.0).unwrap();
    run_for(Duration::from_secs(2), Duration::from_millis(50));
    stop_rx.try_recv().expect("arrived");
    assert_eq!(double::true_position(addr).unwrap(), 15900.0);
    assert_eq!(s.position().unwrap(), 100.0);
}

#[test]
fn disengaging_mid_move_stops_at_once() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(2050, 0);
    let s = open_on(addr, BoardKind::Stc1005);
    let stop_rx = on_stopped(&s);
    s.set_engaged(true).unwrap();
    s.set_target_position(50000.0).unwrap();
    run_for(Duration::from_secs(1), Duration::from_millis(50));
    s.set_engaged(false).unwrap();
    run_for(Duration::from_millis(100), Duration::from_millis(50));
    stop_rx.try_recv().expect("Stopped");
    let here = double::true_position(addr).unwrap();
    run_for(Duration::from_secs(1), Duration::from_millis(50));
    assert_eq!(
        double::true_position(addr).unwrap(),
        here,
        "a disengaged motor does not move"
    );
    assert!(here > 0.0 && here < 50000.0);
    assert!(!s.is_moving().unwrap());
}

#[test]
fn slip_moves_the_shaft_but_not_the_count() {
    let _g = begin();
    double::set_time_scale(0.0);
    let addr = Address::new(2060, 0);
    let s = open_on(addr, BoardKind::Stc1005);
    double::slip(addr, -250.0).unwrap();
    run_for(Duration::from_millis(500), Duration::from_millis(50));
    assert_eq!(
        s.position().unwrap(),
        0.0,
        "open loop: the controller cannot see a missed step"
    );
    assert_eq!(double::true_position(addr).unwrap(), -250.0);
}
