//! One reading of the phone's motion sensors, as the browser's `devicemotion` and `deviceorientation`
//! events give it (the page copies the fields; it does not convert units).
//!
//! Phone frame (W3C DeviceOrientation spec): x to the right of the screen, y up the screen, z out of the
//! screen, as the phone lies face up. Accelerations are *specific force*: lying still face up the phone
//! reads `acceleration_including_gravity` ≈ (0, 0, +9.81) m/s².

use serde::{Deserialize, Serialize};

use crate::point::Vec3;

/// Standard gravity (m/s²), what a phone at rest reads along its vertical.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;

/// A vector along the phone's x, y, z axes (m/s²), as in `DeviceMotionEvent.acceleration`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axes {
    /// Along x (m/s²).
    pub x: f64,
    /// Along y (m/s²).
    pub y: f64,
    /// Along z (m/s²).
    pub z: f64,
}

impl Axes {
    /// The three components.
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Self { x, y, z }
    }

    /// As a column vector, for the linear algebra.
    pub fn to_vector(self) -> Vec3 {
        Vec3::new(self.x, self.y, self.z)
    }

    /// From a column vector.
    pub fn from_vector(v: &Vec3) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

/// Angular speeds about the phone's axes (°/s), as in `DeviceMotionEvent.rotationRate`: `alpha` about z,
/// `beta` about x, `gamma` about y.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotationRate {
    /// About z (°/s).
    pub alpha: f64,
    /// About x (°/s).
    pub beta: f64,
    /// About y (°/s).
    pub gamma: f64,
}

/// The phone's attitude (°), as in `DeviceOrientationEvent`: the rotation phone → Earth is
/// Rz(alpha)·Rx(beta)·Ry(gamma); alpha in [0, 360), beta in [−180, 180), gamma in [−90, 90).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Orientation {
    /// Heading about the vertical (°).
    pub alpha: f64,
    /// Front-back tilt, about the phone's x (°).
    pub beta: f64,
    /// Left-right tilt, about the phone's y (°).
    pub gamma: f64,
}

/// One sample from the phone. Fields a phone does not provide are `None` (a laptop has no gyroscope,
/// some phones give no gravity-free acceleration, orientation arrives in its own event).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSample {
    /// The phone's own clock (ms, the event's `timeStamp`): only differences between samples mean anything.
    pub t_ms: f64,
    /// Acceleration without gravity (m/s²), computed by the phone's sensor fusion, if it has one.
    #[serde(default)]
    pub acceleration: Option<Axes>,
    /// Acceleration including gravity (m/s²): the raw accelerometer, which every phone has.
    pub acceleration_including_gravity: Axes,
    /// Rotation rate (°/s), if the phone has a gyroscope.
    #[serde(default)]
    pub rotation_rate: Option<RotationRate>,
    /// Attitude (°), from the latest `deviceorientation` event, if any.
    #[serde(default)]
    pub orientation: Option<Orientation>,
}

impl MotionSample {
    /// A sample with only the raw accelerometer, the one field every phone gives.
    pub fn raw(t_ms: f64, acceleration_including_gravity: Axes) -> Self {
        Self {
            t_ms,
            acceleration: None,
            acceleration_including_gravity,
            rotation_rate: None,
            orientation: None,
        }
    }
}

impl MotionSample {
    /// The acceleration without gravity, phone frame (m/s²): the phone's own if it gives one, else the raw
    /// reading minus `gravity` (e.g. the detector's estimate), else nothing.
    pub fn dynamic_acceleration(&self, gravity: Option<&Vec3>) -> Option<Vec3> {
        match (&self.acceleration, gravity) {
            (Some(a), _) => Some(a.to_vector()),
            (None, Some(g)) => Some(self.acceleration_including_gravity.to_vector() - g),
            (None, None) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn absent_fields_may_be_left_out_of_the_json() {
        let s: MotionSample =
            serde_json::from_str(r#"{"t_ms": 12.5, "acceleration_including_gravity": {"x": 0, "y": 0.1, "z": 9.8}}"#)
                .unwrap();
        assert_eq!(s, MotionSample::raw(12.5, Axes::new(0.0, 0.1, 9.8)));
        let back: MotionSample = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
        // A misspelt field is an error, not a silently absent sensor.
        assert!(serde_json::from_str::<MotionSample>(
            r#"{"t_ms": 1, "acceleration_including_gravity": {"x": 0, "y": 0, "z": 9.8}, "rotationRate": null}"#
        )
        .is_err());
    }

    #[test]
    fn without_the_phones_own_gravity_free_reading_gravity_is_subtracted() {
        let g = Vec3::new(0.0, 0.0, 9.8);
        let mut s = MotionSample::raw(0.0, Axes::new(0.5, 0.0, 9.8));
        assert_eq!(s.dynamic_acceleration(None), None);
        assert_eq!(s.dynamic_acceleration(Some(&g)), Some(Vec3::new(0.5, 0.0, 0.0)));
        s.acceleration = Some(Axes::new(0.4, 0.1, 0.0));
        assert_eq!(s.dynamic_acceleration(Some(&g)), Some(Vec3::new(0.4, 0.1, 0.0)));
    }
}
