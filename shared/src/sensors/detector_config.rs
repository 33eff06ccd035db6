//! The thresholds of the derived signals, part of the sensor configuration. Defaults are chosen for a
//! phone lying on a classroom cable robot moving at its default limits (0.2 m/s²).

use serde::{Deserialize, Serialize};

use crate::error::{positive, GeometryError};

/// Longest shake window accepted (s): keeps the detector's memory bounded.
pub const MAX_SHAKE_WINDOW_S: f64 = 5.0;

/// Thresholds and filters of [`Detector`](super::Detector).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectorConfig {
    /// Cut-off of the high-pass filter on the acceleration (Hz), default 2. Gravity, a slow tilt and the
    /// planner's accelerations (steps of 0.2 m/s², lasting ≥ 0.3 s) lie below; a knock (tens of ms) above.
    pub high_pass_cutoff_hz: f64,
    /// A bump: the high-passed acceleration's magnitude above this (m/s²), default 3.
    pub bump_threshold_m_s2: f64,
    /// After a bump no other for this long (s), default 0.5: one knock, with its rebounds, is one bump.
    pub bump_refractory_s: f64,
    /// Time constant of the low-pass that estimates gravity from the raw accelerometer (s), default 0.2.
    pub gravity_time_constant_s: f64,
    /// Tilted: the angle between the gravity at rest and the present gravity above this (°), default 10.
    pub tilt_threshold_deg: f64,
    /// Tilt left once the angle falls this far below the threshold (°), default 2, so that a platform
    /// swinging around the threshold does not chatter.
    pub tilt_hysteresis_deg: f64,
    /// The phone is at rest while the high-passed magnitude stays below this (m/s²), default 0.3.
    pub rest_max_m_s2: f64,
    /// At rest this long (s), default 0.5, the present gravity becomes the tilt reference.
    pub rest_duration_s: f64,
    /// Window of the shake energy (s), default 1, at most 5.
    pub shake_window_s: f64,
    /// A shake: the RMS over the window of the reading minus the gravity estimate above this (m/s²),
    /// default 2. Each sample counts at most twice this, so that one hard knock is a bump, not a shake.
    pub shake_rms_m_s2: f64,
}

impl Default for DetectorConfig {
    fn default() -> Self {
        Self {
            high_pass_cutoff_hz: 2.0,
            bump_threshold_m_s2: 3.0,
            bump_refractory_s: 0.5,
            gravity_time_constant_s: 0.2,
            tilt_threshold_deg: 10.0,
            tilt_hysteresis_deg: 2.0,
            rest_max_m_s2: 0.3,
            rest_duration_s: 0.5,
            shake_window_s: 1.0,
            shake_rms_m_s2: 2.0,
        }
    }
}

fn at_most(field: &'static str, v: f64, max: f64) -> Result<(), GeometryError> {
    if v > max {
        return Err(GeometryError::OutOfRange {
            field: field.into(),
            value: v,
            min: 0.0,
            max,
        });
    }
    Ok(())
}

impl DetectorConfig {
    /// Every figure finite and > 0 (the hysteresis ≥ 0 and below the threshold), angles below 180°, the
    /// shake window at most [`MAX_SHAKE_WINDOW_S`]. Named as in the configuration's `[sensors]` table.
    pub fn validate(&self) -> Result<(), GeometryError> {
        positive("high_pass_cutoff_hz", self.high_pass_cutoff_hz)?;
        positive("bump_threshold_m_s2", self.bump_threshold_m_s2)?;
        positive("bump_refractory_s", self.bump_refractory_s)?;
        positive("gravity_time_constant_s", self.gravity_time_constant_s)?;
        positive("tilt_threshold_deg", self.tilt_threshold_deg)?;
        at_most("tilt_threshold_deg", self.tilt_threshold_deg, 179.0)?;
        crate::error::finite("tilt_hysteresis_deg", self.tilt_hysteresis_deg)?;
        if self.tilt_hysteresis_deg < 0.0 || self.tilt_hysteresis_deg >= self.tilt_threshold_deg {
            return Err(GeometryError::OutOfRange {
                field: "tilt_hysteresis_deg".into(),
                value: self.tilt_hysteresis_deg,
                min: 0.0,
                max: self.tilt_threshold_deg,
            });
        }
        positive("rest_max_m_s2", self.rest_max_m_s2)?;
        positive("rest_duration_s", self.rest_duration_s)?;
        positive("shake_window_s", self.shake_window_s)?;
        at_most("shake_window_s", self.shake_window_s, MAX_SHAKE_WINDOW_S)?;
        positive("shake_rms_m_s2", self.shake_rms_m_s2)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn defaults_pass_and_a_bad_figure_is_named() {
        DetectorConfig::default().validate().unwrap();
        let c: DetectorConfig = serde_json::from_str(r#"{"bump_threshold_m_s2": 4.5}"#).unwrap();
        assert_eq!(c.bump_threshold_m_s2, 4.5);
        assert_eq!(c.tilt_threshold_deg, 10.0);
        let bad = DetectorConfig {
            bump_threshold_m_s2: -1.0,
            ..DetectorConfig::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("bump_threshold_m_s2"));
        let bad = DetectorConfig {
            tilt_hysteresis_deg: 10.0,
            ..DetectorConfig::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("tilt_hysteresis_deg"));
        let bad = DetectorConfig {
            shake_window_s: 60.0,
            ..DetectorConfig::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("shake_window_s"));
        assert!(serde_json::from_str::<DetectorConfig>(r#"{"bump_treshold_m_s2": 4.5}"#).is_err());
    }
}
