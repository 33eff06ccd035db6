//! Small dense linear algebra written out by hand so that the hot paths never allocate.

// Index loops mirror the textbook formulas of elimination.
#![allow(clippy::needless_range_loop)]

use nalgebra::Matrix3;

/// Eigenvalues of a symmetric 3×3 matrix, smallest first (Smith's trigonometric closed form:
/// q = tr/3, p = √(tr((M − qI)²)/6), φ = acos(det((M − qI)/p)/2)/3, λ = q + 2p·cos(φ + 2πk/3)).
/// The smallest is recomputed as det(M)/(λ₂λ₃) to keep its relative accuracy when it is tiny.
pub fn sym3_eigenvalues(m: &Matrix3<f64>) -> [f64; 3] {
    let p1 = m[(0, 1)].powi(2) + m[(0, 2)].powi(2) + m[(1, 2)].powi(2);
    if p1 == 0.0 {
        let mut d = [m[(0, 0)], m[(1, 1)], m[(2, 2)]];
        d.sort_by(f64::total_cmp);
        return d;
    }
    let q = m.trace() / 3.0;
    let p2 = (m[(0, 0)] - q).powi(2) + (m[(1, 1)] - q).powi(2) + (m[(2, 2)] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let b = (m - Matrix3::identity() * q) / p;
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let largest = q + 2.0 * p * phi.cos();
    let mut smallest = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
    let middle = 3.0 * q - largest - smallest;
    if largest * middle > 0.0 {
        let refined = m.determinant() / (largest * middle);
        if refined.is_finite() {
            smallest = refined;
        }
    }
    [smallest, middle, largest]
}

/// Smallest eigenvalue of a symmetric 3×3 matrix given by its upper triangle `[xx, xy, xz, yy, yz, zz]`,
/// with one `acos` and one `cos` (the same closed form as [`sym3_eigenvalues`], using
/// q + 2p·cos(φ + 2π/3) = q − 2p·cos(acos(−r)/3)). It is then recomputed as det(M)/(λ₂λ₃), with
/// λ₂λ₃ = c₂ − λ₁(tr − λ₁) and c₂ the sum of the principal 2×2 minors, to keep its relative accuracy when
/// it is tiny.
pub fn sym3_smallest_eigenvalue(m: &[f64; 6]) -> f64 {
    let [xx, xy, xz, yy, yz, zz] = *m;
    let p1 = xy * xy + xz * xz + yz * yz;
    if p1 == 0.0 {
        return xx.min(yy).min(zz);
    }
    let trace = xx + yy + zz;
    let q = trace * (1.0 / 3.0);
    let (a, b, c) = (xx - q, yy - q, zz - q);
    // p² = tr((M − qI)²)/6; p and 1/p² are computed side by side (no square root before a division).
    let p_squared = (a * a + b * b + c * c + 2.0 * p1) * (1.0 / 6.0);
    let p = p_squared.sqrt();
    let inv_p_squared = 1.0 / p_squared;
    // r = det((M − qI)/p)/2 = det(M − qI)·p/(2p⁴).
    let det_shifted = a * (b * c - yz * yz) - xy * (xy * c - yz * xz) + xz * (xy * yz - b * xz);
    let r = (0.5 * det_shifted * p * inv_p_squared * inv_p_squared).clamp(-1.0, 1.0);
    let smallest = q - 2.0 * p * ((-r).acos() * (1.0 / 3.0)).cos();
    let minors = (xx * yy - xy * xy) + (xx * zz - xz * xz) + (yy * zz - yz * yz);
    let others = minors - smallest * (trace - smallest);
    if others > 0.0 {
        let det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
        let refined = det / others;
        if refined.is_finite() {
            return refined;
        }
    }
    smallest
}

/// Largest system [`solve_small`] handles.
pub const SMALL: usize = 6;

/// Solves the n×n system M·x = b (n ≤ [`SMALL`]) by Gaussian elimination with partial pivoting.
/// `None` if a pivot is below `tol` times the largest entry (singular or nearly so).
pub fn solve_small(n: usize, mut m: [[f64; SMALL]; SMALL], mut b: [f64; SMALL], tol: f64) -> Option<[f64; SMALL]> {
    let scale = m
        .iter()
        .take(n)
        .flat_map(|row| row.iter().take(n))
        .fold(0.0_f64, |s, v| s.max(v.abs()));
    if scale.is_nan() || scale == 0.0 {
        return None;
    }
    for col in 0..n {
        let mut piv = col;
        for r in col + 1..n {
            if m[r][col].abs() > m[piv][col].abs() {
                piv = r;
            }
        }
        if m[piv][col].abs() <= tol * scale {
            return None;
        }
        m.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..n {
            let f = m[r][col] / m[col][col];
            if f != 0.0 {
                for c in col..n {
                    m[r][c] -= f * m[col][c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    let mut x = [0.0; SMALL];
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= m[r][c] * x[c];
        }
        x[r] = s / m[r][r];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    fn upper(m: &Matrix3<f64>) -> [f64; 6] {
        [m[(0, 0)], m[(0, 1)], m[(0, 2)], m[(1, 1)], m[(1, 2)], m[(2, 2)]]
    }

    /// Q·diag(λ)·Qᵀ for a rotation Q built from three angles.
    fn with_eigenvalues(l: [f64; 3], angles: [f64; 3]) -> Matrix3<f64> {
        let q = nalgebra::Rotation3::from_euler_angles(angles[0], angles[1], angles[2]).into_inner();
        q * Matrix3::from_diagonal(&nalgebra::Vector3::from(l)) * q.transpose()
    }

    #[test]
    fn smallest_eigenvalue_agrees_with_the_full_closed_form_and_known_spectra() {
        let cases = [
            [0.3, 1.2, 2.5],
            [1.0, 1.0, 2.0],   // double smallest
            [0.5, 1.75, 1.75], // double largest
            [4.0 / 3.0; 3],
            [1e-9, 1.0, 3.0], // nearly singular: relative accuracy kept
            [0.0, 2.0, 2.0],
        ];
        for l in cases {
            for angles in [[0.0, 0.0, 0.0], [0.3, -1.1, 2.0], [1.4, 0.2, -0.7]] {
                let m = with_eigenvalues(l, angles);
                let got = sym3_smallest_eigenvalue(&upper(&m));
                let full = sym3_eigenvalues(&m)[0];
                // A double eigenvalue costs the closed forms ≈ √ε of relative accuracy.
                let tol = 1e-7 * l[2];
                assert!((got - l[0]).abs() <= tol, "{l:?} {angles:?}: {got} vs {}", l[0]);
                assert!((got - full).abs() <= tol, "{l:?} {angles:?}: {got} vs {full}");
                if l[0] > 0.0 && l[1] > 10.0 * l[0] {
                    assert!(((got - l[0]) / l[0]).abs() < 1e-6, "{l:?}: {got}");
                }
            }
        }
        assert_eq!(sym3_smallest_eigenvalue(&[3.0, 0.0, 0.0, 1.0, 0.0, 2.0]), 1.0);
    }
}
