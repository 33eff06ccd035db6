//! The sensor hub's settings in one table (the server's configuration `[sensors]`), every figure with a
//! documented default.

use serde::{Deserialize, Serialize};

use super::align::AlignOptions;
use super::detector_config::DetectorConfig;
use super::ring::DEFAULT_SPAN_S;
use super::validator::SampleLimits;
use crate::error::{positive, GeometryError};

/// Longest history kept per phone (s): bounds the ring's memory.
pub const MAX_SPAN_S: f64 = 600.0;

/// Everything the hub needs to know.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SensorConfig {
    /// What samples are accepted.
    pub limits: SampleLimits,
    /// The derived signals' thresholds.
    pub detector: DetectorConfig,
    /// When an alignment is trusted.
    pub align: AlignOptions,
    /// History kept per phone (s), default 60.
    pub history: History,
}

/// The ring's span, in its own type so that its default is 60 s rather than 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct History {
    /// Seconds of samples kept per phone, default 60, at most 600.
    pub span_s: f64,
}

impl Default for History {
    fn default() -> Self {
        Self { span_s: DEFAULT_SPAN_S }
    }
}

impl SensorConfig {
    /// Every part valid.
    pub fn validate(&self) -> Result<(), GeometryError> {
        self.limits.validate()?;
        self.detector.validate()?;
        positive("min_accel_m_s2", self.align.min_accel_m_s2)?;
        positive("min_pairs", self.align.min_pairs as f64)?;
        positive("min_spread", self.align.min_spread)?;
        positive("max_relative_residual", self.align.max_relative_residual)?;
        positive("span_s", self.history.span_s)?;
        if self.history.span_s > MAX_SPAN_S {
            return Err(GeometryError::OutOfRange {
                field: "span_s".into(),
                value: self.history.span_s,
                min: 0.0,
                max: MAX_SPAN_S,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn an_empty_table_is_the_defaults_and_bad_figures_are_named() {
        let c: SensorConfig = serde_json::from_str("{}").unwrap();
        assert_eq!(c, SensorConfig::default());
        c.validate().unwrap();
        assert_eq!(c.history.span_s, 60.0);
        assert_eq!(c.detector.bump_threshold_m_s2, 3.0);
        let c: SensorConfig = serde_json::from_str(r#"{"history": {"span_s": 3600}}"#).unwrap();
        assert!(c.validate().unwrap_err().to_string().contains("span_s"));
        let c: SensorConfig = serde_json::from_str(r#"{"align": {"min_spread": 0}}"#).unwrap();
        assert!(c.validate().unwrap_err().to_string().contains("min_spread"));
        assert!(serde_json::from_str::<SensorConfig>(r#"{"detectors": {}}"#).is_err());
    }
}
