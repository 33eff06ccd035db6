//! Which way the phone lies on the platform: the rotation R (phone → robot frame) that best maps the
//! accelerations the phone measured onto those the planner commanded, by least squares on rotations
//! (Kabsch, 1976): minimise Σ|R·mᵢ − cᵢ|² over proper rotations. With H = Σ mᵢ·cᵢᵀ = U·Σ·Vᵀ (SVD),
//! R = V·diag(1, 1, d)·Uᵀ, d = sign det(V·Uᵀ) (so R is a rotation, never a mirror).
//!
//! Moves along x then y command accelerations in two directions of the horizontal plane: enough for
//! all three angles, since a rotation that maps two directions is fixed. A constant offset of the phone's
//! accelerometer cancels over a complete move (its speeding-up and braking steps sum to zero).
//!
//! The planner's accelerations are small (0.2 m/s²), so the phone's tilt comes out of them only to about
//! a degree. Gravity measured at rest knows the vertical far better: given, it enters as one more pair
//! (the phone's gravity ↔ the robot's up, with its full weight of g² ≈ 96 against 0.04 per move pair), and
//! the moves are left to fix the heading. It does not enter the residual, which stays that of the moves.

use nalgebra::{Matrix3, Rotation3, SymmetricEigen};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::sample::STANDARD_GRAVITY_M_S2;
use crate::point::Vec3;

/// One instant of an alignment run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AlignmentPair {
    /// What the planner commanded, robot frame (m/s²).
    pub commanded_robot_m_s2: Vec3,
    /// What the phone measured at that instant, without gravity, phone frame (m/s²).
    pub measured_phone_m_s2: Vec3,
}

/// When the data is good enough to trust a rotation; part of the sensor configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AlignOptions {
    /// A pair counts when its commanded acceleration is at least this (m/s²), default 0.05.
    pub min_accel_m_s2: f64,
    /// Fewest such pairs, default 20 (an x-then-y run at 60 Hz gives about 100).
    pub min_pairs: usize,
    /// The commanded accelerations' spread, √(λ₂/λ₁) of their scatter matrix (0: all along one line, 1:
    /// as much in a second direction), at least this, default 0.2.
    pub min_spread: f64,
    /// Largest RMS residual relative to the commanded RMS, default 0.5: beyond it the phone does not
    /// follow the platform (held in a hand, lying off it, timestamps far off).
    pub max_relative_residual: f64,
}

impl Default for AlignOptions {
    fn default() -> Self {
        Self {
            min_accel_m_s2: 0.05,
            min_pairs: 20,
            min_spread: 0.2,
            max_relative_residual: 0.5,
        }
    }
}

/// The rotation found, and how well it fits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Alignment {
    /// Phone frame → robot frame.
    pub phone_to_robot: Rotation3<f64>,
    /// √(mean |R·mᵢ − cᵢ|²) over all pairs (m/s²): noise, vibration and timing error.
    pub rms_residual_m_s2: f64,
    /// The residual over the commanded RMS (0: perfect).
    pub relative_residual: f64,
    /// Pairs with a commanded acceleration of at least the minimum.
    pub pairs_used: usize,
    /// The phone's heading on the platform: the angle from the robot's x to the phone's x seen from above (°).
    pub yaw_deg: f64,
    /// The angle between the phone's z and the robot's vertical (°).
    pub tilt_deg: f64,
}

impl Alignment {
    /// A phone-frame vector in the robot frame.
    pub fn to_robot(&self, phone: &Vec3) -> Vec3 {
        self.phone_to_robot * phone
    }
}

crate::tagged_enum! {
    #[serde(tag = "code", rename_all = "snake_case")]
    /// Why no rotation could be trusted. Serialised with a `code` tag.
    #[derive(Debug, Clone, Copy, PartialEq, Error)]
    pub enum AlignRefusal {
        /// A pair holds NaN or infinity.
        #[error("pair {index} is not made of finite numbers")]
        NonFinite {
            /// Its index.
            index: usize,
        },
        /// The platform hardly accelerated: nothing to compare.
        #[error("the largest commanded acceleration, {largest_m_s2} m/s², is below {min_m_s2} m/s²")]
        TooSmall {
            /// The largest commanded acceleration (m/s²).
            largest_m_s2: f64,
            /// The minimum.
            min_m_s2: f64,
        },
        /// Too few pairs with a usable acceleration.
        #[error("{got} pairs with a usable acceleration, at least {min} needed")]
        TooFewPairs {
            /// How many there were.
            got: usize,
            /// How many are needed.
            min: usize,
        },
        /// The gravity given as the vertical is not about g long (not taken at rest, or not a gravity).
        #[error("the vertical given is {magnitude_m_s2} m/s² long, not about 9.81")]
        BadVertical {
            /// Its length (m/s²).
            magnitude_m_s2: f64,
        },
        /// The commanded accelerations all lie along one line: the rotation about it is unknown.
        #[error("the commanded accelerations lie along one line (spread {spread:.3}, at least {min_spread} needed)")]
        Collinear {
            /// √(λ₂/λ₁).
            spread: f64,
            /// The minimum.
            min_spread: f64,
        },
        /// The best rotation still leaves most of the commanded acceleration unexplained.
        #[error(
            "the phone does not follow the platform (residual {relative_residual:.2} of the commanded, at most {max})"
        )]
        NotFollowing {
            /// Residual over commanded RMS.
            relative_residual: f64,
            /// The maximum.
            max: f64,
        },
    }
}

fn finite(v: &Vec3) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// A vertical is accepted within this fraction of standard gravity.
const VERTICAL_TOLERANCE: f64 = 0.2;

/// Finds the rotation phone → robot from the pairs of an alignment run and, if known, the gravity the
/// phone read at rest (phone frame, m/s²: the detector's reference), which pins the vertical.
pub fn align(
    pairs: &[AlignmentPair],
    gravity_at_rest: Option<&Vec3>,
    options: &AlignOptions,
) -> Result<Alignment, AlignRefusal> {
    if let Some(g) = gravity_at_rest {
        let magnitude = g.norm();
        if !magnitude.is_finite() || (magnitude / STANDARD_GRAVITY_M_S2 - 1.0).abs() > VERTICAL_TOLERANCE {
            return Err(AlignRefusal::BadVertical {
                magnitude_m_s2: magnitude,
            });
        }
    }
    if let Some(index) = pairs
        .iter()
        .position(|p| !finite(&p.commanded_robot_m_s2) || !finite(&p.measured_phone_m_s2))
    {
        return Err(AlignRefusal::NonFinite { index });
    }
    let largest = pairs.iter().map(|p| p.commanded_robot_m_s2.norm()).fold(0.0, f64::max);
    if largest < options.min_accel_m_s2 {
        return Err(AlignRefusal::TooSmall {
            largest_m_s2: largest,
            min_m_s2: options.min_accel_m_s2,
        });
    }
    let used = pairs
        .iter()
        .filter(|p| p.commanded_robot_m_s2.norm() >= options.min_accel_m_s2)
        .count();
    if used < options.min_pairs {
        return Err(AlignRefusal::TooFewPairs {
            got: used,
            min: options.min_pairs,
        });
    }
    let scatter: Matrix3<f64> = pairs
        .iter()
        .map(|p| p.commanded_robot_m_s2 * p.commanded_robot_m_s2.transpose())
        .sum();
    let mut eigen = SymmetricEigen::new(scatter).eigenvalues;
    eigen.as_mut_slice().sort_by(|a, b| b.total_cmp(a));
    let spread = (eigen[1].max(0.0) / eigen[0]).sqrt();
    if spread.is_nan() || spread < options.min_spread {
        return Err(AlignRefusal::Collinear {
            spread,
            min_spread: options.min_spread,
        });
    }
    let mut h: Matrix3<f64> = pairs
        .iter()
        .map(|p| p.measured_phone_m_s2 * p.commanded_robot_m_s2.transpose())
        .sum();
    if let Some(g) = gravity_at_rest {
        // At rest the phone reads +g along the robot's up.
        h += g * Vec3::new(0.0, 0.0, g.norm()).transpose();
    }
    let svd = h.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        // nalgebra computes both when asked; kept as a refusal rather than a panic.
        return Err(AlignRefusal::Collinear {
            spread,
            min_spread: options.min_spread,
        });
    };
    let v = v_t.transpose();
    let d = (v * u.transpose()).determinant().signum();
    let r = v * Matrix3::from_diagonal(&Vec3::new(1.0, 1.0, d)) * u.transpose();
    let rotation = Rotation3::from_matrix_unchecked(r);
    let n = pairs.len() as f64;
    let residual = (pairs
        .iter()
        .map(|p| (rotation * p.measured_phone_m_s2 - p.commanded_robot_m_s2).norm_squared())
        .sum::<f64>()
        / n)
        .sqrt();
    let commanded_rms = (pairs.iter().map(|p| p.commanded_robot_m_s2.norm_squared()).sum::<f64>() / n).sqrt();
    let relative = residual / commanded_rms;
    if relative > options.max_relative_residual {
        return Err(AlignRefusal::NotFollowing {
            relative_residual: relative,
            max: options.max_relative_residual,
        });
    }
    let x = rotation * Vec3::x();
    let z = rotation * Vec3::z();
    Ok(Alignment {
        phone_to_robot: rotation,
        rms_residual_m_s2: residual,
        relative_residual: relative,
        pairs_used: used,
        yaw_deg: x.y.atan2(x.x).to_degrees(),
        tilt_deg: z.z.clamp(-1.0, 1.0).acos().to_degrees(),
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::noise::Noise;
    use super::*;
    use crate::point::vec3;
    use nalgebra::Unit;

    /// The angle between two rotations (rad), from ‖R₁ − R₂‖_F = 2√2·sin(θ/2): exact near zero, where
    /// an arccosine of the trace would round to NaN.
    fn angle_between(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
        let f = (a.matrix() - b.matrix()).norm();
        2.0 * (f / (2.0 * 2f64.sqrt())).min(1.0).asin()
    }

    fn random_rotation(n: &mut Noise) -> Rotation3<f64> {
        let axis = Unit::new_normalize(n.normal_vector(1.0));
        Rotation3::from_axis_angle(&axis, std::f64::consts::PI * (2.0 * n.uniform() - 1.0))
    }

    /// Measured = Rᵀ·commanded + noise: what a phone turned by R would read.
    fn pairs_for(r: &Rotation3<f64>, commanded: &[Vec3], sigma: f64, n: &mut Noise) -> Vec<AlignmentPair> {
        commanded
            .iter()
            .map(|c| AlignmentPair {
                commanded_robot_m_s2: *c,
                measured_phone_m_s2: r.inverse() * c + n.normal_vector(sigma),
            })
            .collect()
    }

    #[test]
    fn a_known_rotation_is_recovered_exactly_without_noise() {
        let mut n = Noise::new(1);
        for _ in 0..20 {
            let r = random_rotation(&mut n);
            let commanded: Vec<Vec3> = (0..30).map(|_| n.normal_vector(0.3)).collect();
            let a = align(&pairs_for(&r, &commanded, 0.0, &mut n), None, &AlignOptions::default()).unwrap();
            let err = angle_between(&a.phone_to_robot, &r);
            assert!(err < 1e-9, "{err}");
            assert!(a.rms_residual_m_s2 < 1e-9);
        }
    }

    #[test]
    fn x_then_y_with_noise_is_recovered_within_the_expected_angle() {
        // Steps of ±0.2 m/s² along x then y, 30 samples each (0.5 s at 60 Hz), noise σ = 0.03 m/s² per axis.
        // Each pair pins an angle to about σ/|a| = 0.15 rad; the heading sees all 120 pairs (≈ 0.8°), each
        // tilt only the 60 across it (≈ 1.1°): ≈ 1.8° in all, typically. Over 20 rotations accept 4.5°,
        // two and a half times that.
        let mut n = Noise::new(2);
        let mut commanded = Vec::new();
        for axis in [Vec3::x(), Vec3::y()] {
            for sign in [1.0, -1.0] {
                commanded.extend(std::iter::repeat_n(axis * 0.2 * sign, 30));
            }
            // Cruise: commanded zero, measured only noise; these pairs enter the residual.
            commanded.extend(std::iter::repeat_n(Vec3::zeros(), 30));
        }
        let mut worst: f64 = 0.0;
        for _ in 0..20 {
            let r = random_rotation(&mut n);
            let a = align(&pairs_for(&r, &commanded, 0.03, &mut n), None, &AlignOptions::default()).unwrap();
            worst = worst.max(angle_between(&a.phone_to_robot, &r).to_degrees());
            assert_eq!(a.pairs_used, 120);
            // The residual is the noise: √3·σ per pair.
            assert!(
                (a.rms_residual_m_s2 - 0.03 * 3f64.sqrt()).abs() < 0.01,
                "{}",
                a.rms_residual_m_s2
            );
        }
        assert!(worst < 4.5, "worst error {worst}°");
    }

    #[test]
    fn gravity_at_rest_pins_the_tilt_that_small_moves_barely_show() {
        // Horizontal steps of 0.2 m/s² with noise 0.05 m/s²: without the vertical the tilt is off by about
        // σ/(|a|·√N) ≈ 0.25/√60 rad ≈ 1.8° per horizontal axis; gravity, read at rest to within
        // 0.005 m/s², knows it to ≈ 0.03°, and the moves still pull with their weight (120 · 0.04 = 4.8
        // against g² ≈ 96): ≈ 1.8° · 4.8/96 ≈ 0.1° typically.
        let mut n = Noise::new(6);
        let commanded: Vec<Vec3> = (0..120)
            .map(|k| {
                if k % 2 == 0 {
                    vec3(0.2, 0.0, 0.0)
                } else {
                    vec3(0.0, 0.2, 0.0)
                }
            })
            .collect();
        let (mut tilt_without, mut tilt_with, mut worst_with): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for _ in 0..20 {
            let r = random_rotation(&mut n);
            let pairs = pairs_for(&r, &commanded, 0.05, &mut n);
            let g = r.inverse() * Vec3::new(0.0, 0.0, STANDARD_GRAVITY_M_S2) + n.normal_vector(0.005);
            let o = AlignOptions::default();
            let without = align(&pairs, None, &o).unwrap();
            let with = align(&pairs, Some(&g), &o).unwrap();
            let up_error = |a: &Alignment| {
                (a.phone_to_robot * (r.inverse() * Vec3::z()))
                    .angle(&Vec3::z())
                    .to_degrees()
            };
            tilt_without = tilt_without.max(up_error(&without));
            tilt_with = tilt_with.max(up_error(&with));
            worst_with = worst_with.max(angle_between(&with.phone_to_robot, &r).to_degrees());
            // The residual is still that of the moves alone.
            assert!((with.rms_residual_m_s2 - without.rms_residual_m_s2).abs() < 0.01);
        }
        assert!(tilt_with < 0.3, "{tilt_with}°");
        assert!(tilt_without > 5.0 * tilt_with, "{tilt_without}° vs {tilt_with}°");
        // The heading still comes from the moves: ≈ 0.25/√120 rad ≈ 1.3°, accepted up to 3 standard errors.
        assert!(worst_with < 4.0, "{worst_with}°");
        let pairs = pairs_for(&Rotation3::identity(), &commanded, 0.0, &mut n);
        assert!(matches!(
            align(&pairs, Some(&vec3(0.0, 0.0, 3.0)), &AlignOptions::default()),
            Err(AlignRefusal::BadVertical { .. })
        ));
    }

    #[test]
    fn yaw_and_tilt_are_read_from_the_rotation() {
        let mut n = Noise::new(3);
        let r = Rotation3::from_axis_angle(&Vec3::z_axis(), 37f64.to_radians())
            * Rotation3::from_axis_angle(&Vec3::x_axis(), 4f64.to_radians());
        let commanded: Vec<Vec3> = (0..40)
            .map(|k| {
                if k % 2 == 0 {
                    vec3(0.2, 0.0, 0.0)
                } else {
                    vec3(0.0, -0.2, 0.0)
                }
            })
            .collect();
        let a = align(&pairs_for(&r, &commanded, 0.0, &mut n), None, &AlignOptions::default()).unwrap();
        assert!((a.yaw_deg - 37.0).abs() < 1e-6, "{}", a.yaw_deg);
        assert!((a.tilt_deg - 4.0).abs() < 1e-6, "{}", a.tilt_deg);
        let v = vec3(0.1, 0.2, 0.3);
        assert!((a.to_robot(&(r.inverse() * v)) - v).norm() < 1e-9);
        // It travels (to the page, to be stored until the phone leaves) without losing a digit.
        let back: Alignment = serde_json::from_value(serde_json::to_value(a).unwrap()).unwrap();
        assert_eq!(back, a);
    }

    #[test]
    fn data_that_cannot_determine_the_rotation_is_refused_with_its_reason() {
        let mut n = Noise::new(4);
        let r = random_rotation(&mut n);
        let o = AlignOptions::default();
        let along_x: Vec<Vec3> = (0..60)
            .map(|k| vec3(if k % 2 == 0 { 0.2 } else { -0.2 }, 0.0, 0.0))
            .collect();
        assert!(matches!(
            align(&pairs_for(&r, &along_x, 0.01, &mut n), None, &o),
            Err(AlignRefusal::Collinear { spread, .. }) if spread < 1e-9
        ));
        let tiny: Vec<Vec3> = (0..60).map(|_| n.normal_vector(0.01)).collect();
        assert!(matches!(
            align(&pairs_for(&r, &tiny, 0.0, &mut n), None, &o),
            Err(AlignRefusal::TooSmall { largest_m_s2, .. }) if largest_m_s2 < 0.05
        ));
        let few: Vec<Vec3> = (0..10).map(|_| n.normal_vector(0.3)).collect();
        assert_eq!(
            align(&pairs_for(&r, &few, 0.0, &mut n), None, &o),
            Err(AlignRefusal::TooFewPairs { got: 10, min: 20 })
        );
        let mut bad = pairs_for(
            &r,
            &(0..30).map(|_| n.normal_vector(0.3)).collect::<Vec<_>>(),
            0.0,
            &mut n,
        );
        bad[7].measured_phone_m_s2.y = f64::NAN;
        assert_eq!(align(&bad, None, &o), Err(AlignRefusal::NonFinite { index: 7 }));
        // A phone lying beside the robot: it measures only noise.
        let good: Vec<Vec3> = (0..60).map(|_| n.normal_vector(0.3)).collect();
        let still: Vec<AlignmentPair> = good
            .iter()
            .map(|c| AlignmentPair {
                commanded_robot_m_s2: *c,
                measured_phone_m_s2: n.normal_vector(0.03),
            })
            .collect();
        assert!(
            matches!(align(&still, None, &o), Err(AlignRefusal::NotFollowing { relative_residual, .. }) if relative_residual > 0.9)
        );
        // The refusals travel as codes.
        assert_eq!(
            serde_json::to_value(AlignRefusal::TooFewPairs { got: 10, min: 20 }).unwrap(),
            serde_json::json!({"code": "too_few_pairs", "got": 10, "min": 20})
        );
    }
}
