//! Why a sample was refused: a code, the field and the numbers, never an English sentence, so that the
//! page can say it in the reader's language. (`Display` is for the server's log only.)

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A field of [`MotionSample`](super::MotionSample), named as in its JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[allow(missing_docs)]
pub enum SampleField {
    #[serde(rename = "t_ms")]
    TMs,
    #[serde(rename = "acceleration.x")]
    AccelerationX,
    #[serde(rename = "acceleration.y")]
    AccelerationY,
    #[serde(rename = "acceleration.z")]
    AccelerationZ,
    #[serde(rename = "acceleration_including_gravity.x")]
    AccelerationIncludingGravityX,
    #[serde(rename = "acceleration_including_gravity.y")]
    AccelerationIncludingGravityY,
    #[serde(rename = "acceleration_including_gravity.z")]
    AccelerationIncludingGravityZ,
    #[serde(rename = "rotation_rate.alpha")]
    RotationRateAlpha,
    #[serde(rename = "rotation_rate.beta")]
    RotationRateBeta,
    #[serde(rename = "rotation_rate.gamma")]
    RotationRateGamma,
    #[serde(rename = "orientation.alpha")]
    OrientationAlpha,
    #[serde(rename = "orientation.beta")]
    OrientationBeta,
    #[serde(rename = "orientation.gamma")]
    OrientationGamma,
}

impl SampleField {
    /// Every field, e.g. for a table of translations.
    pub const ALL: [SampleField; 13] = [
        Self::TMs,
        Self::AccelerationX,
        Self::AccelerationY,
        Self::AccelerationZ,
        Self::AccelerationIncludingGravityX,
        Self::AccelerationIncludingGravityY,
        Self::AccelerationIncludingGravityZ,
        Self::RotationRateAlpha,
        Self::RotationRateBeta,
        Self::RotationRateGamma,
        Self::OrientationAlpha,
        Self::OrientationBeta,
        Self::OrientationGamma,
    ];

    /// The field's JSON path, e.g. `acceleration.x`.
    pub fn path(self) -> &'static str {
        match self {
            Self::TMs => "t_ms",
            Self::AccelerationX => "acceleration.x",
            Self::AccelerationY => "acceleration.y",
            Self::AccelerationZ => "acceleration.z",
            Self::AccelerationIncludingGravityX => "acceleration_including_gravity.x",
            Self::AccelerationIncludingGravityY => "acceleration_including_gravity.y",
            Self::AccelerationIncludingGravityZ => "acceleration_including_gravity.z",
            Self::RotationRateAlpha => "rotation_rate.alpha",
            Self::RotationRateBeta => "rotation_rate.beta",
            Self::RotationRateGamma => "rotation_rate.gamma",
            Self::OrientationAlpha => "orientation.alpha",
            Self::OrientationBeta => "orientation.beta",
            Self::OrientationGamma => "orientation.gamma",
        }
    }
}

/// Why a sample was refused. Serialised with a `code` tag, e.g.
/// `{"code": "out_of_range", "field": "acceleration.x", "value": 250.0, "limit": 200.0}`.
#[derive(Debug, Clone, Copy, PartialEq, Error, Serialize, Deserialize)]
#[serde(tag = "code", rename_all = "snake_case")]
pub enum SampleRefusal {
    /// NaN or infinite.
    #[error("{} is not a finite number", field.path())]
    NonFinite {
        /// The field.
        field: SampleField,
    },
    /// Beyond what a phone on a classroom robot can read (±200 m/s², ±2000 °/s, angles beyond ±360°).
    #[error("{} = {value} is beyond ±{limit}", field.path())]
    OutOfRange {
        /// The field.
        field: SampleField,
        /// The value sent.
        value: f64,
        /// The largest magnitude allowed.
        limit: f64,
    },
    /// The timestamp is not after the previous accepted sample's (replayed, reordered or a reset clock).
    #[error("t_ms = {t_ms} is not after the previous sample's {previous_ms}")]
    NotAfterPrevious {
        /// The sample's timestamp (ms).
        t_ms: f64,
        /// The previous accepted sample's (ms).
        previous_ms: f64,
    },
    /// More samples in the last second than a phone sends (a bug or a flood).
    #[error("more than {limit_per_s} samples in one second")]
    Flood {
        /// Samples per second allowed.
        limit_per_s: u32,
    },
}

/// The four reasons, for counting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RefusalCode {
    /// [`SampleRefusal::NonFinite`].
    NonFinite,
    /// [`SampleRefusal::OutOfRange`].
    OutOfRange,
    /// [`SampleRefusal::NotAfterPrevious`].
    NotAfterPrevious,
    /// [`SampleRefusal::Flood`].
    Flood,
}

impl SampleRefusal {
    /// The reason without its numbers.
    pub fn code(&self) -> RefusalCode {
        match self {
            Self::NonFinite { .. } => RefusalCode::NonFinite,
            Self::OutOfRange { .. } => RefusalCode::OutOfRange,
            Self::NotAfterPrevious { .. } => RefusalCode::NotAfterPrevious,
            Self::Flood { .. } => RefusalCode::Flood,
        }
    }

    /// The field at fault, if the refusal is about one field (a flood is about the phone).
    pub fn field(&self) -> Option<SampleField> {
        match self {
            Self::NonFinite { field } | Self::OutOfRange { field, .. } => Some(*field),
            Self::NotAfterPrevious { .. } => Some(SampleField::TMs),
            Self::Flood { .. } => None,
        }
    }
}

/// How many samples of one phone were accepted, and refused by reason (shown in the Control block).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct SampleCounts {
    /// Accepted samples.
    pub accepted: u64,
    /// Refused: not finite.
    pub non_finite: u64,
    /// Refused: out of range.
    pub out_of_range: u64,
    /// Refused: timestamp not after the previous one.
    pub not_after_previous: u64,
    /// Refused: beyond the rate limit.
    pub flood: u64,
}

impl SampleCounts {
    /// Counts one refusal.
    pub fn count(&mut self, code: RefusalCode) {
        let n = match code {
            RefusalCode::NonFinite => &mut self.non_finite,
            RefusalCode::OutOfRange => &mut self.out_of_range,
            RefusalCode::NotAfterPrevious => &mut self.not_after_previous,
            RefusalCode::Flood => &mut self.flood,
        };
        *n = n.saturating_add(1);
    }

    /// All refusals.
    pub fn refused(&self) -> u64 {
        self.non_finite + self.out_of_range + self.not_after_previous + self.flood
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn a_refusal_travels_as_a_code_with_its_field_and_numbers() {
        let r = SampleRefusal::OutOfRange {
            field: SampleField::AccelerationIncludingGravityY,
            value: 250.0,
            limit: 200.0,
        };
        let json = serde_json::to_value(r).unwrap();
        assert_eq!(
            json,
            serde_json::json!({"code": "out_of_range", "field": "acceleration_including_gravity.y",
                               "value": 250.0, "limit": 200.0})
        );
        assert_eq!(serde_json::from_value::<SampleRefusal>(json).unwrap(), r);
        // The serde name and the path agree for every field.
        for f in SampleField::ALL {
            assert_eq!(serde_json::to_value(f).unwrap(), serde_json::json!(f.path()));
        }
    }
}
