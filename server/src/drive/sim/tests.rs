//! The simulated stepper against what a Phidget stepper does.

use super::{Faults, SimClock, SimStepper};
use crate::drive::{CoilDrive, DriveError, DriveEvent};
use std::time::Duration;

/// A stepper on a frozen clock, engaged, with the given limits.
async fn frozen(velocity: f64, acceleration: f64) -> (SimClock, SimStepper) {
    let clock = SimClock::new(0.0);
    let stepper = SimStepper::new(clock.clone(), 0.0, true);
    stepper.engage(true).await.unwrap();
    stepper.set_motion_limits(velocity, acceleration).await.unwrap();
    (clock, stepper)
}

#[tokio::test]
async fn a_move_is_a_trapezoid_that_keeps_its_limits_and_lands_exactly() {
    let (clock, stepper) = frozen(10_000.0, 20_000.0).await;
    let mut events = stepper.subscribe();
    stepper.move_to(32_000.0).await.unwrap();
    // 0.5 s to reach 10 000 counts/s (2 500 counts), 2.7 s at full speed, 0.5 s to brake: 3.7 s in all.
    let (mut last_velocity, mut arrived_at) = (0.0, None);
    for tick in 1..=450 {
        clock.advance(0.01);
        let status = stepper.status();
        assert!(status.velocity.abs() <= 10_000.0 + 1e-9, "speed {}", status.velocity);
        // Within the limit, give or take the last 1 ms integration tick that lands on the target.
        let allowed = 20_000.0 * (0.01 + 2.0 * 0.001);
        assert!(
            (status.velocity - last_velocity).abs() <= allowed,
            "acceleration at tick {tick}: {last_velocity} -> {} at {}",
            status.velocity,
            status.position
        );
        assert!(status.position <= 32_000.0, "no overshoot");
        last_velocity = status.velocity;
        if arrived_at.is_none() && !status.moving {
            arrived_at = Some(tick as f64 * 0.01);
        }
    }
    let arrived_at = arrived_at.expect("the move ends");
    assert!((arrived_at - 3.7).abs() <= 0.03, "arrived after {arrived_at} s");
    assert_eq!(stepper.status().position, 32_000.0);
    assert_eq!(events.try_recv().unwrap(), DriveEvent::Stopped);
}

#[tokio::test]
async fn a_released_motor_does_not_move() {
    let (clock, stepper) = frozen(10_000.0, 20_000.0).await;
    stepper.engage(false).await.unwrap();
    stepper.move_to(5_000.0).await.unwrap();
    clock.advance(2.0);
    assert_eq!(stepper.status().position, 0.0);
}

#[tokio::test]
async fn run_mode_turns_both_ways_until_stopped() {
    let (clock, stepper) = frozen(10_000.0, 50_000.0).await;
    stepper.run(-3_200.0).await.unwrap();
    clock.advance(1.0);
    let status = stepper.status();
    assert!(status.moving);
    assert_eq!(status.velocity, -3_200.0);
    assert!(
        status.position < -3_000.0,
        "unwound about one turn: {}",
        status.position
    );
    stepper.stop().await.unwrap();
    clock.advance(0.2);
    let stopped = stepper.status();
    assert!(!stopped.moving);
    assert_eq!(stopped.velocity, 0.0);
    stepper.run(3_200.0).await.unwrap();
    clock.advance(1.0);
    assert!(stepper.status().position > stopped.position + 3_000.0);
}

#[tokio::test]
async fn zeroing_sets_the_reported_count_whatever_the_shaft_truly_did() {
    let (clock, stepper) = frozen(10_000.0, 50_000.0).await;
    stepper.move_to(1_234.0).await.unwrap();
    clock.advance(1.0);
    stepper.zero(0.0).await.unwrap();
    assert_eq!(stepper.status().position, 0.0);
    assert_eq!(stepper.true_shaft(), 1_234.0);
    stepper.move_to(100.0).await.unwrap();
    clock.advance(1.0);
    assert_eq!(stepper.status().position, 100.0);
    assert_eq!(stepper.true_shaft(), 1_334.0);
}

#[tokio::test]
async fn a_detached_coil_refuses_commands_and_comes_back_unzeroed() {
    let (clock, stepper) = frozen(10_000.0, 50_000.0).await;
    let mut events = stepper.subscribe();
    stepper.move_to(30_000.0).await.unwrap();
    clock.advance(0.5);
    stepper.detach();
    let shaft = stepper.true_shaft();
    clock.advance(1.0);
    assert_eq!(stepper.true_shaft(), shaft, "a detached motor stops dead");
    let status = stepper.status();
    assert!(!status.attached);
    assert_eq!(status.error.as_deref(), Some("motor not detected"));
    assert!(matches!(stepper.move_to(0.0).await, Err(DriveError::NotDetected(_))));
    assert_eq!(events.try_recv().unwrap(), DriveEvent::Detached);

    stepper.attach();
    let status = stepper.status();
    assert!(status.attached && !status.zeroed && !status.engaged);
    assert_eq!(
        status.position, 0.0,
        "the count starts again from 0, as on an STC board"
    );
    assert_eq!(events.try_recv().unwrap(), DriveEvent::Attached);
}

#[tokio::test]
async fn an_injected_failure_fails_one_command_and_changes_nothing() {
    let (clock, stepper) = frozen(10_000.0, 50_000.0).await;
    let failure = DriveError::Communication("injected".into());
    stepper.inject(Faults {
        fail_next: Some(failure.clone()),
        ..Faults::default()
    });
    assert_eq!(stepper.move_to(5_000.0).await, Err(failure));
    clock.advance(1.0);
    assert_eq!(stepper.status().position, 0.0);
    stepper.move_to(5_000.0).await.unwrap();
    clock.advance(1.0);
    assert_eq!(stepper.status().position, 5_000.0);
}

#[tokio::test]
async fn a_slow_link_delays_the_reply() {
    let (_clock, stepper) = frozen(10_000.0, 50_000.0).await;
    stepper.inject(Faults {
        reply_delay: Duration::from_millis(80),
        ..Faults::default()
    });
    let started = std::time::Instant::now();
    stepper.stop().await.unwrap();
    assert!(started.elapsed() >= Duration::from_millis(80));
}

#[tokio::test]
async fn the_time_scale_speeds_the_simulation_up() {
    let clock = SimClock::new(20.0);
    let stepper = SimStepper::new(clock.clone(), 0.0, true);
    stepper.engage(true).await.unwrap();
    stepper.set_motion_limits(10_000.0, 1_000_000.0).await.unwrap();
    stepper.move_to(10_000.0).await.unwrap();
    // One simulated second is 50 ms of wall time at 20×.
    tokio::time::sleep(Duration::from_millis(150)).await;
    assert_eq!(stepper.status().position, 10_000.0);
}

#[tokio::test]
async fn a_reset_puts_the_stepper_back_as_at_start() {
    let (clock, stepper) = frozen(10_000.0, 50_000.0).await;
    stepper.move_to(3_000.0).await.unwrap();
    clock.advance(0.2);
    stepper.detach();
    stepper.update_faults(|faults| faults.reply_delay = Duration::from_millis(500));
    stepper.reset(1_000.0);
    let status = stepper.status();
    assert!(
        status.attached && status.zeroed && !status.engaged && !status.moving,
        "{status:?}"
    );
    assert_eq!((status.position, stepper.true_shaft()), (1_000.0, 1_000.0));
    let started = std::time::Instant::now();
    stepper.engage(true).await.unwrap();
    assert!(started.elapsed() < Duration::from_millis(400), "the delay is gone");
}
