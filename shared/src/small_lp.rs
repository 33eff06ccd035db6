//! A tiny exact linear-programme solver by vertex enumeration, for the statics of 5 to 8 cables.
//!
//! maximise c·x subject to gₖ·x ≤ hₖ, with at most [`SMALL`] unknowns and a bounded optimum. Every choice
//! of m constraints made tight is solved; the best feasible vertex is the optimum. At most C(16, 6) = 8008
//! small solves, no allocation: slow next to a simplex for large problems, but short, exact and easy to
//! check.

use crate::linalg::{solve_small, SMALL};

/// Most constraints accepted.
pub const MAX_CONSTRAINTS: usize = 16;

/// One constraint g·x ≤ h.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    /// Coefficients g (first m used).
    pub g: [f64; SMALL],
    /// Right-hand side h.
    pub h: f64,
}

/// Maximises c·x over x ∈ ℝᵐ subject to `constraints`; `None` when no vertex is feasible (empty set,
/// or too many constraints / unknowns).
pub fn maximize(m: usize, c: &[f64; SMALL], constraints: &[Constraint]) -> Option<[f64; SMALL]> {
    let k = constraints.len();
    if m == 0 || m > SMALL || k < m || k > MAX_CONSTRAINTS {
        return None;
    }
    let mut idx = [0usize; SMALL];
    for (i, v) in idx.iter_mut().enumerate().take(m) {
        *v = i;
    }
    let mut best: Option<(f64, [f64; SMALL])> = None;
    loop {
        let mut a = [[0.0; SMALL]; SMALL];
        let mut b = [0.0; SMALL];
        for r in 0..m {
            let con = &constraints[idx[r]];
            a[r] = con.g;
            b[r] = con.h;
        }
        if let Some(x) = solve_small(m, a, b, 1e-12) {
            let feasible = constraints.iter().all(|con| {
                let lhs: f64 = (0..m).map(|q| con.g[q] * x[q]).sum();
                lhs <= con.h + 1e-9 * (1.0 + con.h.abs())
            });
            if feasible {
                let value: f64 = (0..m).map(|q| c[q] * x[q]).sum();
                if value.is_finite() && best.is_none_or(|(v, _)| value > v) {
                    best = Some((value, x));
                }
            }
        }
        // Next combination of m indices out of k, in lexicographic order.
        let mut pos = m;
        loop {
            if pos == 0 {
                return best.map(|(_, x)| x);
            }
            pos -= 1;
            if idx[pos] < k - m + pos {
                break;
            }
        }
        idx[pos] += 1;
        for q in pos + 1..m {
            idx[q] = idx[q - 1] + 1;
        }
    }
}
