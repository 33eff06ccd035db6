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
