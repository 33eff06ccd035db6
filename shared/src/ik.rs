//! Inverse kinematics: from a platform point to cable lengths and motor orders (Pythagoras per cable).

use crate::error::GeometryError;
use crate::per_cable::PerCable;
use crate::point::{finite_point, Vec3, TARGET};
use crate::winch::WinchModel;

/// Length of one cable: l = |p − a| = √((x − aₓ)² + (y − a_y)² + (z − a_z)²).
pub fn cable_length(coil: &Vec3, p: &Vec3) -> f64 {
    (p - coil).norm()
}

/// All cable lengths for platform point p: lᵢ = √((x − aᵢₓ)² + (y − aᵢ_y)² + (z − aᵢ_z)²).
///
/// Refuses a non-finite or absurdly large target. Does not allocate.
pub fn cable_lengths(coils: &[Vec3], p: &Vec3) -> Result<PerCable<f64>, GeometryError> {
    finite_point(TARGET, p)?;
    Ok(PerCable::from_fn(coils.len(), |i| (p - coils[i]).norm()))
}

/// Rows of the Jacobian J of the lengths: ∂lᵢ/∂p = (p − aᵢ)ᵀ/lᵢ, the unit vector from coil i to the
/// platform. A zero-length cable gives a zero row.
pub fn jacobian_rows(coils: &[Vec3], p: &Vec3) -> PerCable<Vec3> {
    PerCable::from_fn(coils.len(), |i| {
        let d = p - coils[i];
        let l = d.norm();
        if l > 0.0 {
            d / l
        } else {
            Vec3::zeros()
        }
    })
}

fn check_count(what: &'static str, expected: usize, got: usize) -> Result<(), GeometryError> {
    if expected == got {
        Ok(())
    } else {
        Err(GeometryError::WrongCount {
            what: what.into(),
            expected,
            got,
        })
    }
}

/// Exact (real-valued) motor positions for given lengths, one winch per cable:
/// ρᵢ = (lᵢ − l₀)/(2πr)·N for constant radius (see [`WinchModel::length_to_steps`]).
pub fn motor_steps(winches: &[WinchModel], lengths: &[f64]) -> Result<PerCable<f64>, GeometryError> {
    check_count("cable lengths", winches.len(), lengths.len())?;
    PerCable::try_from_fn(lengths.len(), |i| winches[i].length_to_steps(lengths[i]))
}

/// Motor orders (whole counts) for given lengths: ρᵢ = round((lᵢ − l₀)/(2πr)·N).
pub fn motor_orders(winches: &[WinchModel], lengths: &[f64]) -> Result<PerCable<i64>, GeometryError> {
    check_count("cable lengths", winches.len(), lengths.len())?;
    PerCable::try_from_fn(lengths.len(), |i| winches[i].motor_order(lengths[i]))
}

/// Cable lengths back from motor positions: the inverse of [`motor_steps`].
pub fn lengths_from_steps(winches: &[WinchModel], steps: &[f64]) -> Result<PerCable<f64>, GeometryError> {
    check_count("motor positions", winches.len(), steps.len())?;
    PerCable::try_from_fn(steps.len(), |i| winches[i].steps_to_length(steps[i]))
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::layouts::square;
    use crate::point::vec3;

    #[test]
    fn pythagoras_at_the_centre() {
        // p = (1.5, 1.5, 1.0), every coil 1.5 m away in x and y and 1 m higher: l = √(1.5² + 1.5² + 1²) = √5.5.
        let l = cable_lengths(&square(), &vec3(1.5, 1.5, 1.0)).unwrap();
        assert_eq!(l.len(), 4);
        for li in l.iter() {
            assert!((li - 5.5_f64.sqrt()).abs() < 1e-15);
            assert!((li - 2.345_207_879_911_715).abs() < 1e-12);
        }
    }

    #[test]
    fn pythagoras_under_coil_a() {
        // Straight below A: l_A = 1; to B: √(3² + 1²) = √10; to C: √(3² + 3² + 1²) = √19.
        let l = cable_lengths(&square(), &vec3(0.0, 0.0, 1.0)).unwrap();
        assert!((l[0] - 1.0).abs() < 1e-15);
        assert!((l[1] - 10_f64.sqrt()).abs() < 1e-15);
        assert!((l[2] - 19_f64.sqrt()).abs() < 1e-15);
        assert!((l[3] - 10_f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn motor_orders_follow_the_seed_formula() {
        // ρ = (l − l₀)/(2πr)·N = (√5.5 − 1)/(2π·0.02)·3200 ≈ 34255.44 → 34255 (a 2 cm drum, not the default).
        let w = [WinchModel {
            drum_radius_m: 0.02,
            ..WinchModel::default()
        }; 4];
        let l = cable_lengths(&square(), &vec3(1.5, 1.5, 1.0)).unwrap();
        let steps = motor_steps(&w, &l).unwrap();
        assert!((steps[0] - 34_255.437_371_858_9).abs() < 1e-6);
        assert_eq!(motor_orders(&w, &l).unwrap().as_slice(), &[34_255; 4]);
        let back = lengths_from_steps(&w, &steps).unwrap();
        for (a, b) in back.iter().zip(l.iter()) {
            assert!((a - b).abs() < 1e-14);
        }
    }

    #[test]
    fn bad_input_is_named() {
        let e = cable_lengths(&square(), &vec3(f64::NAN, 0.0, 1.0)).unwrap_err();
        assert_eq!(e, GeometryError::non_finite("target.x"));
        assert_eq!(e.to_string(), "target.x is not a finite number");
        let e = cable_lengths(&square(), &vec3(0.0, 1e300, 1.0)).unwrap_err();
        assert!(matches!(e, GeometryError::OutOfRange { .. }), "{e}");
        let e = motor_orders(&[WinchModel::default(); 3], &[1.0; 4]).unwrap_err();
        assert!(matches!(
            e,
            GeometryError::WrongCount {
                expected: 3,
                got: 4,
                ..
            }
        ));
    }
}
