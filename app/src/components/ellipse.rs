//! A coil's 95 % uncertainty ellipsoid as the picture draws it: its shadow on the top or the front view,
//! enlarged by a round factor so that millimetres show on a picture of metres.

/// The shadow of the ellipsoid {x : xᵀC⁻¹x ≤ k²} on the plane of coordinates `(u, v)`: the ellipse of the
/// 2×2 block of C, with semi-axes k·√λ (the eigenvalues of that block) and the angle of the major axis
/// from the u axis, counter-clockwise (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shadow {
    pub major: f64,
    pub minor: f64,
    pub angle_rad: f64,
}

pub fn shadow(covariance: &[[f64; 3]; 3], (u, v): (usize, usize), k: f64) -> Shadow {
    let (a, b, c) = (covariance[u][u], covariance[u][v], covariance[v][v]);
    let mean = (a + c) / 2.0;
    let spread = (((a - c) / 2.0).powi(2) + b * b).sqrt();
    Shadow {
        major: k * (mean + spread).max(0.0).sqrt(),
        minor: k * (mean - spread).max(0.0).sqrt(),
        angle_rad: 0.5 * (2.0 * b).atan2(a - c),
    }
}

/// Round enlargements, smallest first.
const FACTORS: [f64; 13] = [
    1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0,
];

/// The largest round factor that draws a semi-axis of `largest_m` at most `room_m` long (1 when even that
/// is too long, or nothing is uncertain).
pub fn enlargement(largest_m: f64, room_m: f64) -> f64 {
    if !largest_m.is_finite() || largest_m <= 0.0 {
        return 1.0;
    }
    FACTORS
        .iter()
        .copied()
        .rfind(|f| f * largest_m <= room_m)
        .unwrap_or(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_round_ellipsoid_casts_a_round_shadow() {
        let c = [[4e-6, 0.0, 0.0], [0.0, 4e-6, 0.0], [0.0, 0.0, 4e-6]];
        let s = shadow(&c, (0, 1), 2.0);
        assert!(
            (s.major - 0.004).abs() < 1e-12 && (s.minor - 0.004).abs() < 1e-12,
            "{s:?}"
        );
    }

    #[test]
    fn the_shadow_follows_the_tilt_of_the_covariance() {
        // Variance 9 along the diagonal x = y, 1 across it.
        let (l1, l2) = (9.0, 1.0);
        let a = (l1 + l2) / 2.0;
        let b = (l1 - l2) / 2.0;
        let c = [[a, b, 0.0], [b, a, 0.0], [0.0, 0.0, 5.0]];
        let s = shadow(&c, (0, 1), 1.0);
        assert!((s.major - 3.0).abs() < 1e-12 && (s.minor - 1.0).abs() < 1e-12, "{s:?}");
        assert!((s.angle_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-12, "{s:?}");
        // Seen from the front (x, z): the x variance is a, the z one 5, no correlation.
        let front = shadow(&c, (0, 2), 1.0);
        assert!((front.major - 5.0_f64.sqrt()).abs() < 1e-12 && (front.minor - 5.0_f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_zero_variance_axis_is_a_flat_shadow() {
        // Coil B: its y is fixed by the frame.
        let c = [[1e-6, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 4e-6]];
        let s = shadow(&c, (0, 1), 1.0);
        assert_eq!(s.minor, 0.0);
        assert!((s.major - 0.001).abs() < 1e-12 && s.angle_rad.abs() < 1e-12);
    }

    #[test]
    fn the_enlargement_is_round_and_fits_the_room() {
        assert_eq!(enlargement(0.002, 0.3), 100.0);
        assert_eq!(enlargement(0.005, 0.3), 50.0);
        assert_eq!(enlargement(0.05, 0.3), 5.0);
        assert_eq!(enlargement(1.0, 0.3), 1.0);
        assert_eq!(enlargement(0.0, 0.3), 1.0);
        assert_eq!(enlargement(f64::NAN, 0.3), 1.0);
    }
}
