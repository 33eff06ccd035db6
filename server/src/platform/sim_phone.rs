//! The simulator's virtual phone, lying on the simulated platform (`--backend sim`, unless `--sim-phone
//! false`): about 60 times a second it reads the simulated platform's true position, makes its acceleration
//! (the second difference), and feeds the hub what a phone lying there would send — gravity, a little
//! noise, a fixed yaw of 33° — in process, through the same validation and detector as a real phone.
//! `POST /api/sim/signal {"signal": "bump"}` asks it for a knock.
//!
//! Its clock is the wall clock, like a real phone's; the accelerations are the simulated robot's own (per
//! simulated second), so with `--sim-time-scale` ≠ 1 a move's steps come faster but no bigger, and a knock
//! lasts its 50 ms whatever the scale.

use super::hub::{Hub, SIMULATED_CLIENT};
use crate::backend::SimRobot;
use cablebot_app::wire::Role;
use cablebot_shared::sensors::{SimPhoneConfig, SimulatedPhone};
use cablebot_shared::Vec3;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// One sample every 1/60 s.
const PERIOD: Duration = Duration::from_micros(16_667);
/// Largest platform acceleration the virtual phone feels (m/s²), ten times the planner's: the simulator
/// moves the platform at once when it is reset or winds a slack cable taut, which no phone would feel.
pub const MAX_PLATFORM_ACCEL_M_S2: f64 = 2.0;

/// Lays the virtual phone on the platform and feeds the hub for as long as the server runs.
pub fn spawn(hub: Hub, robot: Arc<SimRobot>) -> Result<(), String> {
    let claim = hub
        .claim(SIMULATED_CLIENT, Role::Demo, true)
        .map_err(|said| format!("the simulated phone cannot lie on the platform: {said}"))?;
    let knocks = Arc::new(AtomicUsize::new(0));
    hub.set_knocks(knocks.clone());
    tokio::spawn(async move {
        let config = SimPhoneConfig::default();
        let mut phone = SimulatedPhone::new(config);
        let mut acceleration = SecondDifference::default();
        let started = Instant::now();
        let mut tick = tokio::time::interval(PERIOD);
        tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        loop {
            tick.tick().await;
            let t_s = started.elapsed().as_secs_f64();
            let position = robot.true_platform().map(|solution| solution.position);
            let platform = acceleration.push(robot.clock.now(), position);
            if knocks
                .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| n.checked_sub(1))
                .is_ok()
            {
                // The knock's peak falls on this very sample, however late the task runs.
                phone.knock(t_s - config.knock_duration_s / 2.0);
            }
            let sample = phone.sample(t_s, &platform);
            if hub.receive(claim.connection, &[sample]).await.is_err() {
                tracing::warn!("the simulated phone is no longer the platform phone");
                return;
            }
        }
    });
    Ok(())
}

/// The acceleration of a point from its last three positions (simulated time, s).
#[derive(Debug, Default)]
struct SecondDifference {
    last: Vec<(f64, Vec3)>,
}

impl SecondDifference {
    /// Takes the position at `t_s` (none: the cables cannot meet, or the simulator stands still) and gives the
    /// acceleration (m/s²), at most [`MAX_PLATFORM_ACCEL_M_S2`].
    fn push(&mut self, t_s: f64, position: Option<Vec3>) -> Vec3 {
        let Some(position) = position else {
            self.last.clear();
            return Vec3::zeros();
        };
        if self.last.last().is_some_and(|&(t, _)| t_s <= t) {
            return Vec3::zeros();
        }
        self.last.push((t_s, position));
        if self.last.len() > 3 {
            self.last.remove(0);
        }
        let [(t0, p0), (t1, p1), (t2, p2)] = self.last[..] else {
            return Vec3::zeros();
        };
        let a = ((p2 - p1) / (t2 - t1) - (p1 - p0) / (t1 - t0)) * (2.0 / (t2 - t0));
        if a.norm() > MAX_PLATFORM_ACCEL_M_S2 {
            a.normalize() * MAX_PLATFORM_ACCEL_M_S2
        } else {
            a
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_second_difference_of_a_parabola_is_its_acceleration_and_a_jump_is_clamped() {
        let mut d = SecondDifference::default();
        let p = |t: f64| Vec3::new(0.1 * t * t, 0.0, 1.0);
        assert_eq!(d.push(0.0, Some(p(0.0))), Vec3::zeros());
        d.push(0.017, Some(p(0.017)));
        // Uneven intervals, as a late task gives them.
        let a = d.push(0.040, Some(p(0.040)));
        assert!((a - Vec3::new(0.2, 0.0, 0.0)).norm() < 1e-9, "{a:?}");
        let jump = d.push(0.057, Some(Vec3::new(1.0, 1.0, 1.0)));
        assert!((jump.norm() - MAX_PLATFORM_ACCEL_M_S2).abs() < 1e-12);
        // A frozen clock gives no acceleration rather than a division by zero.
        assert_eq!(d.push(0.057, Some(p(0.057))), Vec3::zeros());
    }
}
