//! Checks each sample before anything uses it: finite, of plausible size, later than the previous one,
//! not part of a flood. A refused sample changes nothing but its counter. Only this module makes a
//! [`ValidSample`], so the ring and the detector cannot be fed a refused one.

use std::ops::Deref;

use serde::{Deserialize, Serialize};

use super::rate_limit::{RateLimiter, MAX_SAMPLES_PER_S};
use super::refusal::{SampleCounts, SampleField, SampleRefusal};
use super::sample::{Axes, MotionSample};
use crate::error::{positive, GeometryError};

/// The validation limits, part of the sensor configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SampleLimits {
    /// Largest acceleration component accepted (m/s²), default 200 (≈ 20 g: no phone on a platform
    /// reads more; a phone's accelerometer saturates at 8–16 g).
    pub max_accel_m_s2: f64,
    /// Largest rotation rate component accepted (°/s), default 2000 (a gyroscope's usual full scale).
    pub max_rotation_deg_s: f64,
    /// Most samples accepted from one phone in any second, default 250 (phones send 60–200 Hz).
    pub max_samples_per_s: u32,
}

impl Default for SampleLimits {
    fn default() -> Self {
        Self {
            max_accel_m_s2: 200.0,
            max_rotation_deg_s: 2000.0,
            max_samples_per_s: 250,
        }
    }
}

impl SampleLimits {
    /// Every limit finite and > 0, the rate at most [`MAX_SAMPLES_PER_S`].
    pub fn validate(&self) -> Result<(), GeometryError> {
        positive("max_accel_m_s2", self.max_accel_m_s2)?;
        positive("max_rotation_deg_s", self.max_rotation_deg_s)?;
        positive("max_samples_per_s", f64::from(self.max_samples_per_s))?;
        if self.max_samples_per_s > MAX_SAMPLES_PER_S {
            return Err(GeometryError::OutOfRange {
                field: "max_samples_per_s".into(),
                value: f64::from(self.max_samples_per_s),
                min: 1.0,
                max: f64::from(MAX_SAMPLES_PER_S),
            });
        }
        Ok(())
    }
}

/// Orientation angles stay within one turn either way (the spec's ranges are narrower; a browser that
/// reports 365° is odd but harmless).
const MAX_ANGLE_DEG: f64 = 360.0;

/// A sample that passed [`SampleValidator::check`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ValidSample(MotionSample);

impl ValidSample {
    /// The sample.
    pub fn sample(&self) -> &MotionSample {
        &self.0
    }
}

impl Deref for ValidSample {
    type Target = MotionSample;

    fn deref(&self) -> &MotionSample {
        &self.0
    }
}

/// One phone's validator: its previous timestamp, its rate window and its counters.
#[derive(Debug, Clone)]
pub struct SampleValidator {
    limits: SampleLimits,
    previous_ms: Option<f64>,
    rate: RateLimiter,
    counts: SampleCounts,
}

fn bounded(field: SampleField, value: f64, limit: f64) -> Result<(), SampleRefusal> {
    if !value.is_finite() {
        return Err(SampleRefusal::NonFinite { field });
    }
    if value.abs() > limit {
        return Err(SampleRefusal::OutOfRange { field, value, limit });
    }
    Ok(())
}

fn bounded_axes(fields: [SampleField; 3], a: &Axes, limit: f64) -> Result<(), SampleRefusal> {
    bounded(fields[0], a.x, limit)?;
    bounded(fields[1], a.y, limit)?;
    bounded(fields[2], a.z, limit)
}

fn bounded_angles(fields: [SampleField; 3], (a, b, c): (f64, f64, f64), limit: f64) -> Result<(), SampleRefusal> {
    bounded(fields[0], a, limit)?;
    bounded(fields[1], b, limit)?;
    bounded(fields[2], c, limit)
}

impl SampleValidator {
    /// A validator for a phone that has sent nothing yet.
    pub fn new(limits: SampleLimits) -> Self {
        Self {
            limits,
            previous_ms: None,
            rate: RateLimiter::new(limits.max_samples_per_s),
            counts: SampleCounts::default(),
        }
    }

    /// Accepted and refused samples so far.
    pub fn counts(&self) -> SampleCounts {
        self.counts
    }

    /// Checks `sample`, received at `now_ms` on the caller's clock. Values first (a garbled sample says
    /// what is wrong with it), then order, then rate. Counts the outcome; only an accepted sample moves
    /// the previous timestamp and fills the rate window.
    pub fn check(&mut self, sample: &MotionSample, now_ms: f64) -> Result<ValidSample, SampleRefusal> {
        let verdict = self.judge(sample, now_ms);
        match verdict {
            Ok(()) => {
                self.previous_ms = Some(sample.t_ms);
                self.rate.admit(now_ms);
                self.counts.accepted = self.counts.accepted.saturating_add(1);
                Ok(ValidSample(*sample))
            }
            Err(r) => {
                self.counts.count(r.code());
                Err(r)
            }
        }
    }

    fn judge(&mut self, s: &MotionSample, now_ms: f64) -> Result<(), SampleRefusal> {
        use SampleField as F;
        if !s.t_ms.is_finite() {
            return Err(SampleRefusal::NonFinite { field: F::TMs });
        }
        let a = self.limits.max_accel_m_s2;
        if let Some(acc) = &s.acceleration {
            bounded_axes([F::AccelerationX, F::AccelerationY, F::AccelerationZ], acc, a)?;
        }
        bounded_axes(
            [
                F::AccelerationIncludingGravityX,
                F::AccelerationIncludingGravityY,
                F::AccelerationIncludingGravityZ,
            ],
            &s.acceleration_including_gravity,
            a,
        )?;
        if let Some(r) = &s.rotation_rate {
            bounded_angles(
                [F::RotationRateAlpha, F::RotationRateBeta, F::RotationRateGamma],
                (r.alpha, r.beta, r.gamma),
                self.limits.max_rotation_deg_s,
            )?;
        }
        if let Some(o) = &s.orientation {
            bounded_angles(
                [F::OrientationAlpha, F::OrientationBeta, F::OrientationGamma],
                (o.alpha, o.beta, o.gamma),
                MAX_ANGLE_DEG,
            )?;
        }
        if let Some(previous_ms) = self.previous_ms {
            if s.t_ms <= previous_ms {
                return Err(SampleRefusal::NotAfterPrevious {
                    t_ms: s.t_ms,
                    previous_ms,
                });
            }
        }
        if !self.rate.allows(now_ms) {
            return Err(SampleRefusal::Flood {
                limit_per_s: self.rate.limit(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::sample::{Orientation, RotationRate};
    use super::*;

    fn still(t_ms: f64) -> MotionSample {
        MotionSample {
            t_ms,
            acceleration: Some(Axes::new(0.01, -0.02, 0.0)),
            acceleration_including_gravity: Axes::new(0.1, 0.2, 9.8),
            rotation_rate: Some(RotationRate {
                alpha: 0.5,
                beta: -0.2,
                gamma: 0.1,
            }),
            orientation: Some(Orientation {
                alpha: 350.0,
                beta: 1.0,
                gamma: -2.0,
            }),
        }
    }

    #[test]
    fn each_reason_is_named_with_its_field_and_counted() {
        let mut v = SampleValidator::new(SampleLimits::default());
        assert!(v.check(&still(0.0), 0.0).is_ok());

        let mut s = still(10.0);
        s.acceleration_including_gravity.y = f64::NAN;
        assert_eq!(
            v.check(&s, 10.0),
            Err(SampleRefusal::NonFinite {
                field: SampleField::AccelerationIncludingGravityY
            })
        );
        let mut s = still(10.0);
        s.acceleration = Some(Axes::new(0.0, 0.0, f64::INFINITY));
        assert_eq!(v.check(&s, 10.0).unwrap_err().field(), Some(SampleField::AccelerationZ));
        let mut s = still(10.0);
        s.acceleration_including_gravity.x = -200.5;
        assert_eq!(
            v.check(&s, 10.0),
            Err(SampleRefusal::OutOfRange {
                field: SampleField::AccelerationIncludingGravityX,
                value: -200.5,
                limit: 200.0
            })
        );
        let mut s = still(10.0);
        s.rotation_rate = Some(RotationRate {
            alpha: 0.0,
            beta: 2000.1,
            gamma: 0.0,
        });
        assert_eq!(
            v.check(&s, 10.0),
            Err(SampleRefusal::OutOfRange {
                field: SampleField::RotationRateBeta,
                value: 2000.1,
                limit: 2000.0
            })
        );
        let mut s = still(10.0);
        s.orientation = Some(Orientation {
            alpha: 0.0,
            beta: 0.0,
            gamma: f64::NAN,
        });
        assert_eq!(
            v.check(&s, 10.0).unwrap_err().field(),
            Some(SampleField::OrientationGamma)
        );
        let s = still(f64::NAN);
        assert_eq!(v.check(&s, 10.0).unwrap_err().field(), Some(SampleField::TMs));
        // Same timestamp as the accepted one, then an earlier one.
        assert_eq!(
            v.check(&still(0.0), 10.0),
            Err(SampleRefusal::NotAfterPrevious {
                t_ms: 0.0,
                previous_ms: 0.0
            })
        );
        assert!(matches!(
            v.check(&still(-5.0), 10.0),
            Err(SampleRefusal::NotAfterPrevious { .. })
        ));
        // The limits themselves are accepted.
        let mut s = still(16.0);
        s.acceleration_including_gravity.x = 200.0;
        s.rotation_rate = Some(RotationRate {
            alpha: -2000.0,
            beta: 0.0,
            gamma: 0.0,
        });
        assert!(v.check(&s, 16.0).is_ok());
        assert_eq!(
            v.counts(),
            SampleCounts {
                accepted: 2,
                non_finite: 4,
                out_of_range: 2,
                not_after_previous: 2,
                flood: 0
            }
        );
    }

    #[test]
    fn limits_are_checked_by_name() {
        SampleLimits::default().validate().unwrap();
        let e = SampleLimits {
            max_samples_per_s: 5000,
            ..SampleLimits::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("max_samples_per_s"), "{e}");
        let e = SampleLimits {
            max_accel_m_s2: f64::NAN,
            ..SampleLimits::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("max_accel_m_s2"), "{e}");
    }

    #[test]
    fn a_refused_sample_does_not_move_the_previous_timestamp() {
        let mut v = SampleValidator::new(SampleLimits::default());
        v.check(&still(100.0), 0.0).unwrap();
        // A garbled sample far in the future must not lock out the next good one.
        let mut s = still(1e9);
        s.acceleration_including_gravity.z = 1e6;
        assert!(v.check(&s, 1.0).is_err());
        assert!(v.check(&still(116.0), 2.0).is_ok());
    }

    #[test]
    fn a_flood_is_refused_beyond_the_rate_and_counted() {
        let limits = SampleLimits {
            max_samples_per_s: 250,
            ..SampleLimits::default()
        };
        let mut v = SampleValidator::new(limits);
        // 1000 samples arriving within 0.5 s on the server's clock (the phone's timestamps look fine).
        let results: Vec<_> = (0..1000).map(|k| v.check(&still(k as f64), k as f64 * 0.5)).collect();
        assert!(results[..250].iter().all(Result::is_ok));
        assert!(results[250..]
            .iter()
            .all(|r| *r == Err(SampleRefusal::Flood { limit_per_s: 250 })));
        assert_eq!(v.counts().accepted, 250);
        assert_eq!(v.counts().flood, 750);
        // A second later the phone is heard again.
        assert!(v.check(&still(2000.0), 1000.0).is_ok());
    }
}
