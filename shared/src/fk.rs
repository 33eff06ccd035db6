//! Forward kinematics: from N cable lengths to the platform point.
//!
//! A closed-form seed from three spheres (the root with the smaller world z: the platform hangs below the
//! coils), then Newton on all N cables (Gauss–Newton with Levenberg–Marquardt damping where Newton fails). The closed form works in the
//! plane of three coils, so it stays exact when all coils are at one height (the usual case), where the
//! linear "difference of spheres" system is rank-deficient and cannot give z.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::GeometryError;
use crate::linalg::sym3_smallest_eigenvalue;
use crate::per_cable::PerCable;
use crate::point::{check_coils, coil_name, Vec3, COORD_LIMIT_M, MAX_COILS};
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

/// `[xx, xy, xz, yy, yz, zz]`: the upper triangle of a symmetric 3×3 matrix.
type Sym3 = [f64; 6];

/// Solves M·x = b for a symmetric positive definite 3×3 M by its adjugate (cofactors, one division: no
/// chain of square roots and divisions as in Cholesky); `None` unless Sylvester's criterion holds
/// (m₁₁ > 0, m₁₁m₂₂ − m₁₂² > 0, det > 0).
fn solve_spd3(m: &Sym3, b: &[f64; 3]) -> Option<Vector3<f64>> {
    let [xx, xy, xz, yy, yz, zz] = *m;
    let c11 = yy * zz - yz * yz;
    let c12 = xz * yz - xy * zz;
    let c13 = xy * yz - xz * yy;
    let c22 = xx * zz - xz * xz;
    let c23 = xy * xz - xx * yz;
    let c33 = xx * yy - xy * xy;
    let det = xx * c11 + xy * c12 + xz * c13;
    if !(xx > 0.0 && c33 > 0.0 && det > 0.0 && det.is_finite()) {
        return None;
    }
    let inv = 1.0 / det;
    let [bx, by, bz] = *b;
    Some(Vector3::new(
        (c11 * bx + c12 * by + c13 * bz) * inv,
        (c12 * bx + c22 * by + c23 * bz) * inv,
        (c13 * bx + c23 * by + c33 * bz) * inv,
    ))
}

/// δᵀ·M·δ for a symmetric 3×3 M.
fn quadratic_form(m: &Sym3, d: &Vector3<f64>) -> f64 {
    let [xx, xy, xz, yy, yz, zz] = *m;
    xx * d.x * d.x + yy * d.y * d.y + zz * d.z * d.z + 2.0 * (xy * d.x * d.y + xz * d.x * d.z + yz * d.y * d.z)
}

/// The length residuals and their derivatives at one point, accumulated by hand.
#[derive(Clone, Copy, Default)]
struct Evaluation {
    /// JᵀJ = Σ uᵢuᵢᵀ (uᵢ = (p − aᵢ)/dᵢ): the Gauss–Newton matrix, and σ_min(J)² is its smallest eigenvalue.
    jtj: Sym3,
    /// The true Hessian of ½Σrᵢ²: JᵀJ + Σ (rᵢ/dᵢ)(I − uᵢuᵢᵀ). With it the iteration converges
    /// quadratically even when the lengths disagree (Gauss–Newton only linearly, at a rate ∝ |r|).
    hessian: Sym3,
    /// Jᵀr, the gradient of ½Σrᵢ².
    jtr: [f64; 3],
    /// Σrᵢ².
    cost: f64,
    /// rᵢ = dᵢ − lᵢ, A first.
    residuals: [f64; MAX_COILS],
}

impl Evaluation {
    /// −Jᵀr.
    fn descent(&self) -> [f64; 3] {
        self.jtr.map(|g| -g)
    }

    /// The Levenberg–Marquardt step (JᵀJ + μI)·δ = −Jᵀr.
    fn damped_step(&self, mu: f64) -> Option<Vector3<f64>> {
        let mut m = self.jtj;
        for k in [0, 3, 5] {
            m[k] += mu;
        }
        solve_spd3(&m, &self.descent())
    }

    fn trace(&self) -> f64 {
        self.jtj[0] + self.jtj[3] + self.jtj[5]
    }
}

/// How much rounding blurs the cost: each residual carries ≈ ε·scale of error, so
/// Σrᵢ² wobbles by ≈ 2·|r|·ε·scale·√N.
fn noise_floor(cost: f64, scale: f64, count: f64) -> f64 {
    2.0 * cost.sqrt() * f64::EPSILON * scale * count.sqrt() + (f64::EPSILON * scale).powi(2)
}

/// Position error left, relative to the longest length (at least 1 m), below which forward kinematics
/// stops early: 10⁻¹⁰, a tenth of a nanometre per metre.
pub const TOLERANCE: f64 = 1e-10;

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

    /// One pass over the cables, one square root and one division each, into `out`: residuals, cost and
    /// JᵀJ, and with `DERIVATIVES` also the gradient and the Hessian.
    fn evaluate<const DERIVATIVES: bool>(&self, p: &Vec3, lengths: &[f64], out: &mut Evaluation) {
        let mut jtj = [0.0; 6];
        // Σ (lᵢ/dᵢ)·uᵢuᵢᵀ and Σ rᵢ/dᵢ: the Hessian is the first plus the second times I.
        let mut curved = [0.0; 6];
        let mut bend = 0.0;
        let mut jtr = [0.0; 3];
        let mut cost = 0.0;
        for ((a, &l), res) in self.coils.iter().zip(lengths).zip(&mut out.residuals) {
            let (dx, dy, dz) = (p.x - a.x, p.y - a.y, p.z - a.z);
            let dist = (dx * dx + dy * dy + dz * dz).sqrt();
            let r = dist - l;
            *res = r;
            cost += r * r;
            if dist > 0.0 {
                let inv = 1.0 / dist;
                let (ux, uy, uz) = (dx * inv, dy * inv, dz * inv);
                let uu = [ux * ux, ux * uy, ux * uz, uy * uy, uy * uz, uz * uz];
                for k in 0..6 {
                    jtj[k] += uu[k];
                }
                if DERIVATIVES {
                    let w = l * inv;
                    for k in 0..6 {
                        curved[k] += w * uu[k];
                    }
                    bend += r * inv;
                    jtr[0] += ux * r;
                    jtr[1] += uy * r;
                    jtr[2] += uz * r;
                }
            }
        }
        for k in [0, 3, 5] {
            curved[k] += bend;
        }
        out.jtj = jtj;
        out.hessian = curved;
        out.jtr = jtr;
        out.cost = cost;
    }

    /// Forward kinematics: seed from the closed-form intersection of three spheres (lower root), then
    /// Newton on ½Σrᵢ(p)², rᵢ(p) = |p − aᵢ| − lᵢ for all cables: H·δ = −Jᵀr with
    /// H = JᵀJ + Σ (rᵢ/dᵢ)(I − uᵢuᵢᵀ), J rows uᵢᵀ = (p − aᵢ)ᵀ/|p − aᵢ|; where H is not positive definite or
    /// the step does not lower the cost, Gauss–Newton / Levenberg–Marquardt (JᵀJ + μI)·δ = −Jᵀr.
    ///
    /// Stops when a step is below rounding, or when two Newton steps in a row (from the seed, with no
    /// fallback) show quadratic convergence leaving an error below [`TOLERANCE`] × the longest length after
    /// the second one; that last step is taken without evaluating the cost again. The residuals and
    /// σ_min = √λ_min(JᵀJ) are those of the returned point.
    pub fn solve(&self, lengths: &[f64]) -> Result<ForwardSolution, GeometryError> {
        check_lengths(self.coils.len(), lengths)?;
        let [i, j, k] = self.frame.indices;
        let roots = self.frame.intersect(lengths[i], lengths[j], lengths[k]);
        let scale = lengths.iter().fold(1.0_f64, |s, &l| s.max(l));
        let count = lengths.len() as f64;
        let seed_inconsistent = roots.h_squared < -1e-12 * scale * scale;
        let mut p = roots.lower;
        // Two slots, the current point's evaluation and a candidate's, swapped by index (no copies).
        let mut slots = [Evaluation::default(); 2];
        let mut cur = 0;
        self.evaluate::<true>(&p, lengths, &mut slots[cur]);
        // Whether slots[cur] was computed at p (an early exit moves p without re-evaluating).
        let mut evaluated_at_p = true;
        let mut mu = 0.0_f64;
        // Newton is tried at each new point; a failure there falls back to Gauss–Newton until a step is taken.
        let mut try_newton = true;
        // |δ|² of the Newton step that led to p, while every step so far was an accepted Newton step
        // (after a fallback the iteration may not be in its quadratic regime: then no early exit).
        let mut newton_arrival: Option<f64> = None;
        let mut only_newton = true;
        let mut iterations = 0;
        let tiny_squared = (1e-10 * scale).powi(2);
        let tolerance_squared = (TOLERANCE * scale).powi(2);
        // Consistent lengths: the closed form is already exact to rounding.
        let mut converged = slots[cur].cost <= (1e-13 * scale).powi(2);
        while !converged && iterations < MAX_ITERATIONS {
            iterations += 1;
            let ev = &slots[cur];
            let newton = try_newton && mu == 0.0;
            let step = if newton {
                solve_spd3(&ev.hessian, &ev.descent())
            } else {
                ev.damped_step(mu)
            };
            let Some(delta) = step else {
                only_newton = false;
                if newton {
                    try_newton = false;
                } else {
                    mu = (mu * 10.0).max(1e-9 * (1.0 + ev.trace()));
                }
                continue;
            };
            let candidate = p + delta;
            // Squared lengths throughout: no square root on the way to the decision.
            let size2 = delta.norm_squared();
            let tiny = size2 <= tiny_squared;
            let model = if newton { &ev.hessian } else { &ev.jtj };
            let below_rounding = quadratic_form(model, &delta) <= 16.0 * noise_floor(ev.cost, scale, count);
            // Quadratic convergence: eₖ₊₁ ≈ K·eₖ², and the steps measure the errors, so K ≈ |δ|/|δ_prev|²
            // and the error left after this step ≈ |δ|³/|δ_prev|². Exit when 10 times that is below the
            // tolerance and the step shrank at least a hundredfold (squared: ×100, ×10⁻⁴).
            let quadratic_done = newton
                && newton_arrival.is_some_and(|prev2| {
                    size2 <= 1e-4 * prev2 && 100.0 * size2 * size2 * size2 <= tolerance_squared * prev2 * prev2
                });
            if mu == 0.0 && (tiny || below_rounding || quadratic_done) {
                // The step would lower the cost by less than rounding can show, or leaves an error far
                // below the tolerance: take it and stop.
                p = candidate;
                evaluated_at_p = false;
                converged = true;
                break;
            }
            let (cost, trace) = (ev.cost, ev.trace());
            self.evaluate::<true>(&candidate, lengths, &mut slots[1 - cur]);
            let next_cost = slots[1 - cur].cost;
            if tiny && next_cost > cost {
                // A step of a tenth of a nanometre that does not lower the cost: converged (the cost can no
                // longer tell; convergence is quadratic or fast linear, so the error left is far smaller).
                converged = true;
                break;
            }
            if next_cost <= cost * (1.0 + 1e-12) + 1e-30 {
                p = candidate;
                cur = 1 - cur;
                newton_arrival = (newton && only_newton).then_some(size2);
                try_newton = true;
                mu = if mu < 1e-12 { 0.0 } else { mu / 10.0 };
            } else if newton {
                try_newton = false;
                only_newton = false;
            } else {
                if mu > 1e12 * (1.0 + trace) {
                    converged = true; // no step improves the cost: p is a minimum to working precision
                    break;
                }
                mu = (mu * 10.0).max(1e-9 * (1.0 + trace));
            }
        }
        if !converged || !p.iter().all(|v| v.is_finite()) {
            return Err(GeometryError::NotConverged {
                what: "forward kinematics".into(),
                iterations,
            });
        }
        if !evaluated_at_p {
            self.evaluate::<false>(&p, lengths, &mut slots[cur]);
        }
        let ev = &slots[cur];
        let sigma_min = sym3_smallest_eigenvalue(&ev.jtj).max(0.0).sqrt();
        let residuals_mm = PerCable::from_fn(self.coils.len(), |c| ev.residuals[c] * 1000.0);
        let residual_mm = ev.cost.sqrt() * 1000.0;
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
    let mut jtj = [0.0; 6];
    for a in coils {
        let d = p - a;
        let n = d.norm();
        if n > 0.0 {
            let u = d / n;
            let uu = [u.x * u.x, u.x * u.y, u.x * u.z, u.y * u.y, u.y * u.z, u.z * u.z];
            for (s, v) in jtj.iter_mut().zip(uu) {
                *s += v;
            }
        }
    }
    sym3_smallest_eigenvalue(&jtj).max(0.0).sqrt()
}

/// One-shot forward kinematics (prepares a [`ForwardSolver`] and solves once).
pub fn forward_kinematics(coils: &[Vec3], lengths: &[f64]) -> Result<ForwardSolution, GeometryError> {
    ForwardSolver::new(coils)?.solve(lengths)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use nalgebra::Matrix3;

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

    /// The least-squares minimum polished far past the solver's tolerance: plain Newton steps on ½Σrᵢ²
    /// (nalgebra matrices, LU) from `p`, as long as they keep shrinking.
    fn polished_minimum(coils: &[Vec3], l: &[f64], mut p: Vec3) -> Vec3 {
        let mut last = f64::INFINITY;
        for _ in 0..20 {
            let (mut h, mut g) = (Matrix3::zeros(), Vector3::zeros());
            for (a, &li) in coils.iter().zip(l) {
                let d = p - a;
                let n = d.norm();
                let u = d / n;
                let r = n - li;
                h += u * u.transpose() + (Matrix3::identity() - u * u.transpose()) * (r / n);
                g += u * r;
            }
            let step = h.lu().solve(&g).unwrap();
            if step.norm() >= last {
                break;
            }
            last = step.norm();
            p -= step;
        }
        p
    }

    #[test]
    fn the_early_exit_lands_on_the_least_squares_minimum_with_noisy_lengths() {
        // xorshift64*, deterministic.
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        for coils in [square(), tilted()] {
            let solver = ForwardSolver::new(&coils).unwrap();
            for noise in [0.0001, 0.0005, 0.002, 0.005] {
                let (mut worst, mut iterations) = (0.0_f64, 0);
                for _ in 0..300 {
                    let p = vec3(0.2 + 2.6 * next(), 0.2 + 2.6 * next(), 0.2 + 1.4 * next());
                    let mut l = cable_lengths(&coils, &p).unwrap();
                    for v in l.iter_mut() {
                        *v += noise * (2.0 * next() - 1.0);
                    }
                    let s = solver.solve(&l).unwrap();
                    let best = polished_minimum(&coils, &l, s.position);
                    worst = worst.max((s.position - best).norm());
                    iterations += s.iterations;
                    // Residuals and conditioning are those of the returned point.
                    for (c, a) in coils.iter().enumerate() {
                        let r_mm = ((s.position - a).norm() - l[c]) * 1000.0;
                        assert!(
                            (s.residuals_mm[c] - r_mm).abs() < 1e-12,
                            "{} vs {r_mm}",
                            s.residuals_mm[c]
                        );
                    }
                    assert!((s.sigma_min - sigma_min_at(&coils, &s.position)).abs() < 1e-12);
                }
                assert!(worst <= 1e-9, "noise {noise}: {worst:e} m from the minimum");
                // Two Newton steps and no third evaluation for most inputs with up to a millimetre of noise.
                if noise <= 0.0005 {
                    assert!(
                        iterations <= 300 * 5 / 2,
                        "noise {noise}: {iterations} iterations for 300 points"
                    );
                }
            }
        }
    }

    #[test]
    fn half_a_millimetre_of_noise_takes_two_newton_steps() {
        for coils in [square(), tilted()] {
            let mut l = cable_lengths(&coils, &vec3(1.2, 1.7, 0.9)).unwrap();
            for (v, e) in l.iter_mut().zip([0.0004, -0.0003, 0.0005, -0.0002]) {
                *v += e;
            }
            let s = forward_kinematics(&coils, &l).unwrap();
            assert_eq!(s.iterations, 2);
            let best = polished_minimum(&coils, &l, s.position);
            assert!((s.position - best).norm() < 1e-11, "{:e}", (s.position - best).norm());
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
