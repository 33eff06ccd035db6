//! One WebSocket message from the phone: a sample, or a list of at most [`MAX_BATCH`]. JSON has no NaN: a
//! page's `NaN` arrives as `null` (that is what `JSON.stringify` makes of it), so a number that is `null` or
//! missing is read as NaN here and the validator refuses the sample naming the field (`non_finite`), rather
//! than the whole message being thrown away unexplained.

use cablebot_shared::sensors::{Axes, MotionSample, Orientation, RotationRate};
use serde::Deserialize;

/// Most samples in one message (a phone batching 60 Hz samples over a slow link sends a few).
pub const MAX_BATCH: usize = 100;

/// Why a message held no samples (in English: only a script can send one).
pub type Malformed = String;

/// The samples of one message, in order.
pub fn parse(text: &str) -> Result<Vec<MotionSample>, Malformed> {
    let batch = text.trim_start().starts_with('[');
    let samples = if batch {
        let samples: Vec<Sample> = from_json(text)?;
        if samples.len() > MAX_BATCH {
            return Err(format!("{} samples in one message, at most {MAX_BATCH}", samples.len()));
        }
        samples
    } else {
        vec![from_json(text)?]
    };
    Ok(samples.into_iter().map(Sample::into_sample).collect())
}

fn from_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, Malformed> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut deserializer).map_err(|error| {
        let path = error.path().to_string();
        if path == "." {
            error.inner().to_string()
        } else {
            format!("{path}: {}", error.inner())
        }
    })
}

/// A number that may be `null` (NaN, infinity) or missing.
type Number = Option<f64>;

fn number(value: Number) -> f64 {
    value.unwrap_or(f64::NAN)
}

/// [`MotionSample`] as it travels, with nullable numbers.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Sample {
    t_ms: Number,
    #[serde(default)]
    acceleration: Option<Vector>,
    acceleration_including_gravity: Vector,
    #[serde(default)]
    rotation_rate: Option<Angles>,
    #[serde(default)]
    orientation: Option<Angles>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Vector {
    x: Number,
    y: Number,
    z: Number,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Angles {
    alpha: Number,
    beta: Number,
    gamma: Number,
}

impl Vector {
    fn axes(self) -> Axes {
        Axes::new(number(self.x), number(self.y), number(self.z))
    }
}

impl Sample {
    fn into_sample(self) -> MotionSample {
        MotionSample {
            t_ms: number(self.t_ms),
            acceleration: self.acceleration.map(Vector::axes),
            acceleration_including_gravity: self.acceleration_including_gravity.axes(),
            rotation_rate: self.rotation_rate.map(|a| RotationRate {
                alpha: number(a.alpha),
                beta: number(a.beta),
                gamma: number(a.gamma),
            }),
            orientation: self.orientation.map(|a| Orientation {
                alpha: number(a.alpha),
                beta: number(a.beta),
                gamma: number(a.gamma),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    #[test]
    fn one_sample_or_a_list_and_a_null_number_is_nan() {
        let one = parse(r#"{"t_ms": 1, "acceleration_including_gravity": {"x": null, "y": 0, "z": 9.8}}"#).unwrap();
        assert_eq!(one.len(), 1);
        assert!(one[0].acceleration_including_gravity.x.is_nan());
        assert_eq!(one[0].acceleration_including_gravity.z, 9.8);
        let two = parse(
            r#"[{"t_ms": 1, "acceleration_including_gravity": {"x": 0, "y": 0, "z": 9.8}},
                {"t_ms": 2, "acceleration": null, "acceleration_including_gravity": {"x": 0, "y": 0, "z": 9.8},
                 "rotation_rate": {"alpha": 1, "beta": 2, "gamma": 3}}]"#,
        )
        .unwrap();
        assert_eq!(
            (two[1].t_ms, two[1].acceleration, two[1].rotation_rate.unwrap().gamma),
            (2.0, None, 3.0)
        );
    }

    #[test]
    fn a_misspelt_field_or_a_long_batch_is_malformed_naming_it() {
        let typo =
            parse(r#"{"t_ms": 1, "acceleration_including_gravity": {"x": 0, "y": 0, "z": 9.8}, "rotationRate": {}}"#);
        assert!(typo.unwrap_err().contains("rotationRate"));
        let text = parse(r#"{"t_ms": 1, "acceleration_including_gravity": {"x": "a", "y": 0, "z": 9.8}}"#);
        assert!(text.unwrap_err().starts_with("acceleration_including_gravity.x"));
        let sample = r#"{"t_ms": 1, "acceleration_including_gravity": {"x": 0, "y": 0, "z": 9.8}}"#;
        let long = format!("[{}]", vec![sample; MAX_BATCH + 1].join(","));
        assert!(parse(&long).unwrap_err().contains("at most 100"));
        assert!(parse("not json").is_err());
    }
}
