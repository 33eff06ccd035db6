//! Forward kinematics: from N cable lengths to the platform point.
//!
//! A closed-form seed from three spheres (the root with the smaller world z: the platform hangs below the
//! coils), then Gauss–Newton with Levenberg–Marquardt damping on all N cables. The closed form works in the
//! plane of three coils, so it stays exact when all coils are at one height (the usual case), where the
//! linear "difference of spheres" system is rank-deficient and cannot give z.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::GeometryError;
use crate::linalg::sym3_eigenvalues;
use crate::per_cable::PerCable;
use crate::point::{check_coils, coil_name, Vec3, COORD_LIMIT_M};
use crate::spheres::ThreeSphereFrame;

/// Most Gauss–Newton / Levenberg–Marquardt iterations before giving up.
pub const MAX_ITERATIONS: u32 = 50;

/// The answer of forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForwardSolution {
    /// Least-squares platform point p minimising Σ(|p − aᵢ| − lᵢ)².
    pub position: Vec3,
    /// Residual |r| = √Σ(|p − aᵢ| − lᵢ)² in millimetres: 0 when the lengths agree. With 4 cables it is
    /// one "inconsistency" number; it flags a slack, slipped or mis-zeroed cable but cannot say which.
    pub residual_mm: f64,
    /// Per-cable residuals rᵢ = |p − aᵢ| − lᵢ in millimetres.
    pub residuals_mm: PerCable<f64>,
    /// Conditioning σ_min(J): 1 mm of length error moves the answer by up to about 1/σ_min mm.
    pub sigma_min: f64,
    /// Iterations used.
    pub iterations: u32,
    /// The three-sphere closed form found h² < 0: those three lengths cannot meet at a point.
    pub seed_inconsistent: bool,
}

impl ForwardSolution {
    /// First-order bound on the position error for length errors of at most `length_error_m` on each of
    /// the N cables: |δp| ≤ |δl|/σ_min ≤ √N·δl/σ_min.
    pub fn position_error_bound_m(&self, length_error_m: f64) -> f64 {
        (self.residuals_mm.len() as f64).sqrt() * length_error_m / self.sigma_min
    }

    /// Whether the lengths agree with each other within `tolerance_mm`.
    pub fn lengths_agree(&self, tolerance_mm: f64) -> bool {
        self.residual_mm <= tolerance_mm
    }
}

/// A forward-kinematics solver for one coil layout (the seed frame is prepared once).
#[derive(Debug, Clone, PartialEq)]
pub struct ForwardSolver {
    coils: PerCable<Vec3>,
    frame: ThreeSphereFrame,
}

/// Checks N lengths: the right count, finite, positive and not absurd.
pub fn check_lengths(n: usize, lengths: &[f64]) -> Result<(), GeometryError> {
    if lengths.len() != n {
        return Err(GeometryError::WrongCount {
            what: "cable lengths".into(),
            expected: n,
            got: lengths.len(),
        });
    }
    for (i, &l) in lengths.iter().enumerate() {
        if !l.is_finite() {
            return Err(GeometryError::non_finite(format!("length {}", coil_name(i))));
        }
        if l <= 0.0 {
            return Err(GeometryError::NonPositive {
                field: format!("length {}", coil_name(i)).into(),
                value: l,
            });
        }
        if l > COORD_LIMIT_M {
            return Err(GeometryError::OutOfRange {
                field: format!("length {}", coil_name(i)).into(),
                value: l,
                min: 0.0,
                max: COORD_LIMIT_M,
            });
        }
    }
    Ok(())
}

/// Normal equations of the length residuals at one point, accumulated by hand (symmetric 3×3).
struct Normal {
    /// JᵀJ upper triangle: xx, xy, xz, yy, yz, zz.
    jtj: [f64; 6],
    jtr: [f64; 3],
    cost: f64,
    /// Longest length (m), for rounding estimates.
    scale: f64,
    /// Number of cables, as f64.
    count: f64,
}

impl Normal {
    fn matrix(&self) -> Matrix3<f64> {
        let [xx, xy, xz, yy, yz, zz] = self.jtj;
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }

    /// Solves (JᵀJ + μI)·δ = −Jᵀr by a hand-written 3×3 Cholesky factorisation; `None` if not positive
    /// definite.
    fn step(&self, mu: f64) -> Option<Vector3<f64>> {
        let [xx, xy, xz, yy, yz, zz] = self.jtj;
        let l11 = (xx + mu).sqrt();
        if l11.is_nan() || l11 <= 0.0 {
            return None;
        }
        let l21 = xy / l11;
        let l31 = xz / l11;
        let d22 = yy + mu - l21 * l21;
        if d22.is_nan() || d22 <= 0.0 {
            return None;
        }
        let l22 = d22.sqrt();
        let l32 = (yz - l31 * l21) / l22;
        let d33 = zz + mu - l31 * l31 - l32 * l32;
        if d33.is_nan() || d33 <= 0.0 {
            return None;
        }
        let l33 = d33.sqrt();
        let [bx, by, bz] = self.jtr;
        // L·y = −Jᵀr, then Lᵀ·δ = y.
        let y1 = -bx / l11;
        let y2 = (-by - l21 * y1) / l22;
        let y3 = (-bz - l31 * y1 - l32 * y2) / l33;
        let z = y3 / l33;
        let y = (y2 - l32 * z) / l22;
        let x = (y1 - l21 * y - l31 * z) / l11;
        Some(Vector3::new(x, y, z))
    }

    /// δᵀ·JᵀJ·δ: the cost decrease a full Gauss–Newton step predicts.
    fn predicted_decrease(&self, d: &Vector3<f64>) -> f64 {
        let [xx, xy, xz, yy, yz, zz] = self.jtj;
        xx * d.x * d.x + yy * d.y * d.y + zz * d.z * d.z + 2.0 * (xy * d.x * d.y + xz * d.x * d.z + yz * d.y * d.z)
    }

    fn trace(&self) -> f64 {
        self.jtj[0] + self.jtj[3] + self.jtj[5]
    }
}

/// How much rounding blurs the cost: each residual carries ≈ ε·scale of error, so
/// Σrᵢ² wobbles by ≈ 2·|r|·ε·scale·√N.
fn noise_floor(ne: &Normal) -> f64 {
    2.0 * ne.cost.sqrt() * f64::EPSILON * ne.scale * ne.count.sqrt() + (f64::EPSILON * ne.scale).powi(2)
}

impl ForwardSolver {
    /// Prepares the solver: checks 3 ≤ N ≤ 8 finite coils, not all on one line, and picks the three coils
    /// with the largest triangle for the closed-form seed.
    pub fn new(coils: &[Vec3]) -> Result<Self, GeometryError> {
        check_coils(coils)?;
        let frame = ThreeSphereFrame::best(coils)?;
        Ok(Self {
            coils: PerCable::from_slice(coils)?,
            frame,
        })
    }

    /// The coils.
    pub fn coils(&self) -> &[Vec3] {
        &self.coils
    }

    fn normal_equations(&self, p: &Vec3, lengths: &[f64]) -> Normal {
        let mut jtj = [0.0; 6];
        let mut jtr = [0.0; 3];
        let mut cost = 0.0;
        let mut scale = 0.0_f64;
        for (a, &l) in self.coils.iter().zip(lengths) {
            scale = scale.max(l);
            let (dx, dy, dz) = (p.x - a.x, p.y - a.y, p.z - a.z);
            let dist = (dx * dx + dy * dy + dz * dz).sqrt();
            let r = dist - l;
            cost += r * r;
            if dist > 0.0 {
                let inv = 1.0 / dist;
                let (ux, uy, uz) = (dx * inv, dy * inv, dz * inv);
                jtj[0] += ux * ux;
                jtj[1] += ux * uy;
                jtj[2] += ux * uz;
                jtj[3] += uy * uy;
                jtj[4] += uy * uz;
                jtj[5] += uz * uz;
                jtr[0] += ux * r;
                jtr[1] += uy * r;
                jtr[2] += uz * r;
            }
        }
        Normal {
            jtj,
            jtr,
            cost,
            scale,
            count: lengths.len() as f64,
        }
    }

    /// Forward kinematics: seed from the closed-form intersection of three spheres (lower root), then
    /// Gauss–Newton / Levenberg–Marquardt on rᵢ(p) = |p − aᵢ| − lᵢ for all cables:
    /// (JᵀJ + μI)·δ = −Jᵀr, J rows (p − aᵢ)ᵀ/|p − aᵢ|; σ_min = √λ_min(JᵀJ).
    pub fn solve(&self, lengths: &[f64]) -> Result<ForwardSolution, GeometryError> {
        check_lengths(self.coils.len(), lengths)?;
        let [i, j, k] = self.frame.indices;
        let roots = self.frame.intersect(lengths[i], lengths[j], lengths[k]);
        let scale = lengths.iter().fold(1.0_f64, |s, &l| s.max(l));
        let seed_inconsistent = roots.h_squared < -1e-12 * scale * scale;
        let mut p = roots.lower;
        let mut ne = self.normal_equations(&p, lengths);
        let mut mu = 0.0_f64;
        let mut iterations = 0;
        // Consistent lengths: the closed form is already exact to rounding.
        let mut converged = ne.cost <= (1e-13 * scale).powi(2);
        while !converged && iterations < MAX_ITERATIONS {
            iterations += 1;
            let Some(delta) = ne.step(mu) else {
                mu = (mu * 10.0).max(1e-9 * (1.0 + ne.trace()));
                continue;
            };
            let candidate = p + delta;
            let tiny = delta.norm() <= 1e-10 * scale;
            if mu == 0.0 && (tiny || ne.predicted_decrease(&delta) <= 16.0 * noise_floor(&ne)) {
                // The Gauss–Newton step would lower the cost by less than rounding can show: take it
                // and stop (with consistent lengths convergence is quadratic, so the error left is far
                // below the step).
                p = candidate;
                converged = true;
                break;
            }
            let next = self.normal_equations(&candidate, lengths);
            if tiny && next.cost > ne.cost {
                // A step of a tenth of a nanometre: converged (the cost can no longer tell; with
                // consistent lengths convergence is quadratic, so the error left is far smaller).
                if next.cost <= ne.cost {
                    p = candidate;
                    ne = next;
                }
                converged = true;
                break;
            }
            if next.cost <= ne.cost * (1.0 + 1e-12) + 1e-30 {
                p = candidate;
                ne = next;
                mu = if mu < 1e-12 { 0.0 } else { mu / 10.0 };
            } else {
                if mu > 1e12 * (1.0 + ne.trace()) {
                    converged = true; // no step improves the cost: p is a minimum to working precision
                    break;
                }
                mu = (mu * 10.0).max(1e-9 * (1.0 + ne.trace()));
            }
        }
        if !converged || !p.iter().all(|v| v.is_finite()) {
            return Err(GeometryError::NotConverged {
                what: "forward kinematics".into(),
                iterations,
            });
        }
        let sigma_min = sym3_eigenvalues(&ne.matrix())[0].max(0.0).sqrt();
        let residuals_mm = PerCable::from_fn(self.coils.len(), |c| ((p - self.coils[c]).norm() - lengths[c]) * 1000.0);
        let residual_mm = residuals_mm.iter().map(|r| r * r).sum::<f64>().sqrt();
        Ok(ForwardSolution {
            position: p,
            residual_mm,
            residuals_mm,
            sigma_min,
            iterations,
            seed_inconsistent,
        })
    }
}

/// σ_min(J) at point p: the smallest singular value of the length Jacobian, √λ_min(Σ uᵢuᵢᵀ) with
/// uᵢ = (p − aᵢ)/|p − aᵢ|. Small near the coil plane: there the robot is weak and imprecise.
pub fn sigma_min_at(coils: &[Vec3], p: &Vec3) -> f64 {
    let mut jtj = Matrix3::zeros();
    for a in coils {
        let d = p - a;
        let n = d.norm();
        if n > 0.0 {
            let u = d / n;
            jtj += u * u.transpose();
        }
    }
    sym3_eigenvalues(&jtj)[0].max(0.0).sqrt()
}

/// One-shot forward kinematics (prepares a [`ForwardSolver`] and solves once).
pub fn forward_kinematics(coils: &[Vec3], lengths: &[f64]) -> Result<ForwardSolution, GeometryError> {
    ForwardSolver::new(coils)?.solve(lengths)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::ik::cable_lengths;
    use crate::layouts::{square, tilted};
    use crate::point::vec3;

    #[test]
    fn round_trip_on_coplanar_and_tilted_coils() {
        for coils in [square(), tilted()] {
            let solver = ForwardSolver::new(&coils).unwrap();
            for p in [vec3(1.5, 1.5, 1.0), vec3(0.3, 2.6, 0.2), vec3(2.9, 0.1, 1.7)] {
                let l = cable_lengths(&coils, &p).unwrap();
                let s = solver.solve(&l).unwrap();
                assert!((s.position - p).norm() < 1e-12, "{p:?} → {:?}", s.position);
                assert!(s.residual_mm < 1e-9);
                assert!(!s.seed_inconsistent);
                assert!(s.sigma_min > 0.0);
            }
        }
    }

    #[test]
    fn inconsistent_lengths_show_in_the_residual() {
        let coils = square();
        let mut l = cable_lengths(&coils, &vec3(1.5, 1.5, 1.0)).unwrap();
        l[3] += 0.010;
        let s = forward_kinematics(&coils, &l).unwrap();
        assert!(s.residual_mm > 1.0, "{}", s.residual_mm);
        assert!(!s.lengths_agree(1.0));
    }

    #[test]
    fn conditioning_is_worse_near_the_coil_plane() {
        let coils = square();
        let deep = sigma_min_at(&coils, &vec3(1.5, 1.5, 0.5));
        let shallow = sigma_min_at(&coils, &vec3(1.5, 1.5, 1.9));
        assert!(shallow < deep / 3.0, "{shallow} vs {deep}");
        let s = forward_kinematics(&coils, &cable_lengths(&coils, &vec3(1.5, 1.5, 1.9)).unwrap()).unwrap();
        assert!((s.sigma_min - shallow).abs() < 1e-9);
    }

    #[test]
    fn bad_lengths_are_named() {
        let coils = square();
        let e = forward_kinematics(&coils, &[1.0, 1.0, f64::NAN, 1.0]).unwrap_err();
        assert_eq!(e.to_string(), "length C is not a finite number");
        let e = forward_kinematics(&coils, &[1.0, 1.0, 1.0]).unwrap_err();
        assert!(matches!(
            e,
            GeometryError::WrongCount {
                expected: 4,
                got: 3,
                ..
            }
        ));
        let e = forward_kinematics(&coils, &[1.0, -1.0, 1.0, 1.0]).unwrap_err();
        assert!(matches!(e, GeometryError::NonPositive { .. }));
        let line = [vec3(0.0, 0.0, 2.0), vec3(1.0, 0.0, 2.0), vec3(2.0, 0.0, 2.0)];
        assert!(matches!(
            ForwardSolver::new(&line),
            Err(GeometryError::DegenerateLayout { .. })
        ));
    }
}
