//! A virtual phone lying on the simulated platform, so that every phone feature runs with no phone: given
//! the platform's true acceleration at a time (the simulator knows it), the sample a real phone would
//! send. It lies at a fixed, arbitrary yaw (so the alignment has something to find) with a small tilt,
//! reads gravity, a little seeded noise, and knocks when asked.

use nalgebra::Rotation3;
use serde::{Deserialize, Serialize};

use super::noise::Noise;
use super::sample::{Axes, MotionSample, Orientation, RotationRate, STANDARD_GRAVITY_M_S2};
use crate::point::Vec3;

/// Most knocks waiting to happen; more requests are ignored (a knock lasts tens of ms).
pub const MAX_PENDING_KNOCKS: usize = 8;

/// How the virtual phone lies and reads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimPhoneConfig {
    /// Heading of the phone's x from the robot's x, seen from above (°), default 33.
    pub yaw_deg: f64,
    /// Tilt about the phone's x (°, `beta`), default 1.5: a platform is never quite level.
    pub beta_deg: f64,
    /// Tilt about the phone's y (°, `gamma`), default −1.
    pub gamma_deg: f64,
    /// Accelerometer noise, standard deviation per axis (m/s²), default 0.02 (a phone's is 0.01–0.05).
    pub accel_noise_m_s2: f64,
    /// Gyroscope noise per axis (°/s), default 0.1.
    pub gyro_noise_deg_s: f64,
    /// Peak of a knock (m/s²), default 8: a firm tap of a finger on the platform.
    pub knock_peak_m_s2: f64,
    /// Duration of a knock, a half sine (s), default 0.05: at 60 Hz at least two samples fall within it.
    pub knock_duration_s: f64,
    /// Seed of the noise, default 16.
    pub seed: u64,
}

impl Default for SimPhoneConfig {
    fn default() -> Self {
        Self {
            yaw_deg: 33.0,
            beta_deg: 1.5,
            gamma_deg: -1.0,
            accel_noise_m_s2: 0.02,
            gyro_noise_deg_s: 0.1,
            knock_peak_m_s2: 8.0,
            knock_duration_s: 0.05,
            seed: 16,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct PendingKnock {
    start_s: f64,
    direction: Vec3,
}

/// The virtual phone.
#[derive(Debug, Clone)]
pub struct SimulatedPhone {
    config: SimPhoneConfig,
    phone_to_robot: Rotation3<f64>,
    noise: Noise,
    knocks: Vec<PendingKnock>,
}

impl SimulatedPhone {
    /// A phone lying as `config` says.
    pub fn new(config: SimPhoneConfig) -> Self {
        // The DeviceOrientation convention, with the robot's frame as the "Earth" frame.
        let phone_to_robot = Rotation3::from_axis_angle(&Vec3::z_axis(), config.yaw_deg.to_radians())
            * Rotation3::from_axis_angle(&Vec3::x_axis(), config.beta_deg.to_radians())
            * Rotation3::from_axis_angle(&Vec3::y_axis(), config.gamma_deg.to_radians());
        Self {
            config,
            phone_to_robot,
            noise: Noise::new(config.seed),
            knocks: Vec::new(),
        }
    }

    /// The true rotation phone → robot (what an alignment should find).
    pub fn phone_to_robot(&self) -> Rotation3<f64> {
        self.phone_to_robot
    }

    /// Asks for a knock starting at `at_s` (the simulator's clock), in a horizontal direction drawn from
    /// the noise. False if [`MAX_PENDING_KNOCKS`] are already waiting.
    pub fn knock(&mut self, at_s: f64) -> bool {
        if self.knocks.len() >= MAX_PENDING_KNOCKS {
            return false;
        }
        let angle = std::f64::consts::TAU * self.noise.uniform();
        self.knocks.push(PendingKnock {
            start_s: at_s,
            direction: Vec3::new(angle.cos(), angle.sin(), 0.0),
        });
        true
    }

    fn knock_acceleration(&mut self, t_s: f64) -> Vec3 {
        let d = self.config.knock_duration_s;
        self.knocks.retain(|k| t_s < k.start_s + d);
        self.knocks
            .iter()
            .filter(|k| t_s >= k.start_s)
            .map(|k| k.direction * self.config.knock_peak_m_s2 * (std::f64::consts::PI * (t_s - k.start_s) / d).sin())
            .sum()
    }

    /// The sample the phone sends at `t_s` (its clock: the simulator's, in ms) while the platform
    /// accelerates by `platform_m_s2` (robot frame, m/s², gravity excluded).
    pub fn sample(&mut self, t_s: f64, platform_m_s2: &Vec3) -> MotionSample {
        let dynamic = platform_m_s2 + self.knock_acceleration(t_s);
        let to_phone = self.phone_to_robot.inverse();
        // An accelerometer reads specific force: acceleration minus gravity, i.e. +g upwards at rest.
        let up = Vec3::new(0.0, 0.0, STANDARD_GRAVITY_M_S2);
        let reading = to_phone * (dynamic + up) + self.noise.normal_vector(self.config.accel_noise_m_s2);
        // The phone's fusion knows its attitude: its gravity-free acceleration is the reading minus gravity.
        let without_gravity = reading - to_phone * up;
        let gyro = self.noise.normal_vector(self.config.gyro_noise_deg_s);
        MotionSample {
            t_ms: t_s * 1000.0,
            acceleration: Some(Axes::from_vector(&without_gravity)),
            acceleration_including_gravity: Axes::from_vector(&reading),
            rotation_rate: Some(RotationRate {
                alpha: gyro.z,
                beta: gyro.x,
                gamma: gyro.y,
            }),
            orientation: Some(Orientation {
                alpha: self.config.yaw_deg.rem_euclid(360.0),
                beta: self.config.beta_deg,
                gamma: self.config.gamma_deg,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::point::vec3;

    #[test]
    fn at_rest_it_reads_gravity_along_its_tilted_vertical() {
        let mut p = SimulatedPhone::new(SimPhoneConfig {
            accel_noise_m_s2: 0.0,
            ..SimPhoneConfig::default()
        });
        let s = p.sample(1.0, &Vec3::zeros());
        let g = s.acceleration_including_gravity.to_vector();
        assert!((g.norm() - STANDARD_GRAVITY_M_S2).abs() < 1e-12);
        // Tilted by beta 1.5° and gamma −1°: the reading's angle from the phone's z is about 1.8°.
        let off = (g.z / g.norm()).clamp(-1.0, 1.0).acos().to_degrees();
        assert!((off - (1.5f64.powi(2) + 1.0).sqrt()).abs() < 0.01, "{off}");
        assert!(s.acceleration.unwrap().to_vector().norm() < 1e-12);
        // An acceleration along the robot's x shows along the phone's axes turned by −33°.
        let s = p.sample(1.1, &vec3(0.2, 0.0, 0.0));
        let a = s.acceleration.unwrap().to_vector();
        assert!((a.x - 0.2 * 33f64.to_radians().cos()).abs() < 0.005, "{a:?}");
        assert!((a.y + 0.2 * 33f64.to_radians().sin()).abs() < 0.005, "{a:?}");
        assert_eq!(s.t_ms, 1100.0);
    }

    #[test]
    fn a_knock_is_a_half_sine_of_the_asked_peak_and_then_gone() {
        let mut p = SimulatedPhone::new(SimPhoneConfig {
            accel_noise_m_s2: 0.0,
            ..SimPhoneConfig::default()
        });
        assert!(p.knock(2.0));
        let mid = p.sample(2.025, &Vec3::zeros()).acceleration.unwrap().to_vector();
        assert!((mid.norm() - 8.0).abs() < 1e-9, "{mid:?}");
        assert!(
            mid.dot(&(p.phone_to_robot().inverse() * Vec3::z())).abs() < 1e-9,
            "horizontal"
        );
        let after = p.sample(2.06, &Vec3::zeros()).acceleration.unwrap().to_vector();
        assert!(after.norm() < 1e-12);
        for k in 0..MAX_PENDING_KNOCKS {
            assert!(p.knock(10.0 + k as f64));
        }
        assert!(!p.knock(20.0));
    }
}
