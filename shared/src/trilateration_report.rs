//! Honest trilateration for the Setup page: the least-squares coils from distances and heights, plus how
//! much to trust them — the sensitivity of every coil to the tape error on every distance, and a warning
//! when the distances alone could not have told the coils' heights apart (coils nearly coplanar).
//!
//! Sensitivity is first order: at the fitted layout x̂ (horizontal coordinates not fixed by the frame),
//! with J = ∂(fitted distances)/∂x, a change δd of the measured distances moves the fit by
//! δx = (JᵀJ)⁻¹Jᵀ·δd. For a tape error ±ε on distance k, coil i moves by ε·|column k of (JᵀJ)⁻¹Jᵀ, rows of
//! coil i|. Displacements are measured in the convention frame ([`MIRROR_CONVENTION`]): A never moves, B
//! only along x, which is also what the UI draws.
//!
//! Coplanarity uses the Cayley–Menger determinant CM = 288·V² of four coils. Its size relative to the edge
//! lengths is the relative volume 6√2·V/ℓ³ (1 for a regular tetrahedron, 0 for flat coils; ℓ the RMS edge).
//! CM is quadratic in each squared distance, so its change for ±ε on each distance is computed exactly by
//! central differences; ΔCM = Σₖ|∂CM/∂dₖ|·ε is then what the tape error alone can produce from flat coils.

use nalgebra::{DMatrix, Matrix5};
use serde::{Deserialize, Serialize};

use crate::error::GeometryError;
use crate::pairs::{coils_for_pairs, pair_index, pair_name};
use crate::point::coil_name;
use crate::trilateration::{trilaterate_with_heights, Trilateration};

/// The tape error the Setup page reports against (±5 mm on a measured distance).
pub const DEFAULT_TAPE_ERROR_M: f64 = 0.005;

/// The flag [`Coplanarity::distances_cannot_tell_heights`] is raised when the most voluminous four coils
/// have a relative volume below this many times the one the tape error alone produces from flat coils.
pub const COPLANAR_MARGIN: f64 = 3.0;

/// The frame and mirror convention of every trilateration result, as the UI should state it.
pub const MIRROR_CONVENTION: &str = "A at the origin (horizontally), B on the +x axis, C on the +y side: \
    A -> B -> C runs counter-clockwise seen from above. Distances cannot tell a layout from its mirror \
    image; this convention picks one, so label the coils counter-clockwise seen from above. With measured \
    heights every coil keeps its own height above the floor (z up), so there is no up/down mirror; from \
    distances alone (no heights) D is put above the plane ABC.";

/// How far each coil moves when one measured distance is off by the tape error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoilSensitivity {
    /// The coil, e.g. `'C'`.
    pub coil: char,
    /// Largest displacement of this coil for ±tape error on any single distance (m).
    pub worst_displacement_m: f64,
    /// The distance that causes it, e.g. `"AC"`; `None` when no distance moves the coil (coil A).
    pub worst_pair: Option<String>,
    /// Displacement of this coil for ±tape error on each distance, in pair order AB, AC, … (m).
    pub per_distance_m: Vec<f64>,
    /// Upper bound on the displacement when every distance is off by up to the tape error at once:
    /// Σₖ ε·|∂x/∂dₖ| (m).
    pub all_distances_bound_m: f64,
    /// One sentence for the UI, e.g. `"±5 mm on AC moves coil C by up to 4.2 mm"`.
    pub summary: String,
}

/// Could the distances alone (without heights) have told the coils' heights apart?
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coplanarity {
    /// The four coils with the largest Cayley–Menger determinant, e.g. `"ABCD"`; empty for 3 coils.
    pub coils: String,
    /// Their Cayley–Menger determinant 288·V² from the measured distances (m⁶; may be < 0 from noise).
    pub cayley_menger_m6: f64,
    /// Relative volume sign(CM)·6√2·√(|CM|/288)/ℓ³: 1 for a regular tetrahedron, 0 for flat coils.
    pub relative_volume: f64,
    /// The relative volume the tape error alone can produce from flat coils (from ΔCM = Σ|∂CM/∂dₖ|·ε).
    pub noise_relative_volume: f64,
    /// Warning: relative volume < [`COPLANAR_MARGIN`] × the noise one (always for 3 coils). The heights
    /// must then be measured; the six distances alone would give garbage heights.
    pub distances_cannot_tell_heights: bool,
    /// One sentence for the UI with the numbers.
    pub message: String,
}

/// The coils from distances and heights, and how much to trust them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrilaterationReport {
    /// The least-squares layout and its per-distance residuals ([`trilaterate_with_heights`]).
    pub solution: Trilateration,
    /// The frame and mirror convention ([`MIRROR_CONVENTION`]).
    pub convention: String,
    /// The tape error ε the sensitivities are computed for (m).
    pub tape_error_m: f64,
    /// One entry per coil, A first.
    pub sensitivity: Vec<CoilSensitivity>,
    /// The coplanarity warning.
    pub coplanarity: Coplanarity,
}

/// Cayley–Menger determinant of four points from their six squared distances in pair order
/// AB, AC, AD, BC, BD, CD.
fn cayley_menger(sq: &[f64; 6]) -> f64 {
    let mut m = Matrix5::<f64>::from_element(1.0);
    for i in 0..5 {
        m[(i, i)] = 0.0;
    }
    for i in 0..4 {
        for j in i + 1..4 {
            let v = sq[pair_index(i, j, 4)];
            m[(i + 1, j + 1)] = v;
            m[(j + 1, i + 1)] = v;
        }
    }
    m.determinant()
}

fn relative_volume(cm: f64, edge_rms: f64) -> f64 {
    let v = (cm.abs() / 288.0).sqrt();
    cm.signum() * 6.0 * std::f64::consts::SQRT_2 * v / edge_rms.powi(3)
}

/// The coplanarity check on the quadruple of coils with the largest Cayley–Menger determinant.
pub fn coplanarity(distances: &[f64], tape_error_m: f64) -> Result<Coplanarity, GeometryError> {
    let n = coils_for_pairs(distances.len())?;
    let mm = tape_error_m * 1000.0;
    if n < 4 {
        return Ok(Coplanarity {
            coils: String::new(),
            cayley_menger_m6: 0.0,
            relative_volume: 0.0,
            noise_relative_volume: 0.0,
            distances_cannot_tell_heights: true,
            message: "three coils always lie in one plane: their heights must be measured".into(),
        });
    }
    let mut best: Option<([usize; 4], f64)> = None;
    for a in 0..n {
        for b in a + 1..n {
            for c in b + 1..n {
                for d in c + 1..n {
                    let q = [a, b, c, d];
                    let sq = quad_squares(distances, n, &q);
                    let cm = cayley_menger(&sq);
                    if best.is_none_or(|(_, v)| cm > v) {
                        best = Some((q, cm));
                    }
                }
            }
        }
    }
    let Some((q, cm)) = best else {
        return Err(GeometryError::DegenerateLayout {
            reason: "no four coils to test".into(),
        });
    };
    let sq = quad_squares(distances, n, &q);
    // CM is quadratic in each squared distance: the central difference is its exact derivative.
    let mut delta_cm = 0.0;
    for k in 0..6 {
        let h = 1e-3 * sq[k].max(1e-6);
        let (mut up, mut down) = (sq, sq);
        up[k] += h;
        down[k] -= h;
        let d_cm_d_sq = (cayley_menger(&up) - cayley_menger(&down)) / (2.0 * h);
        // ∂CM/∂d = ∂CM/∂d²·2d
        delta_cm += (d_cm_d_sq * 2.0 * sq[k].sqrt()).abs() * tape_error_m;
    }
    let edge_rms = (sq.iter().sum::<f64>() / 6.0).sqrt();
    let rel = relative_volume(cm, edge_rms);
    let noise = relative_volume(delta_cm, edge_rms);
    if !rel.is_finite() || !noise.is_finite() {
        return Err(GeometryError::non_finite("Cayley-Menger determinant"));
    }
    let flag = rel < COPLANAR_MARGIN * noise;
    let name: String = q.iter().map(|&i| coil_name(i)).collect();
    let message = if flag {
        format!(
            "coils {name} are nearly in one plane (relative volume {rel:.3}; ±{mm:.0} mm on the distances \
             alone can produce {noise:.3}): the distances cannot tell the heights apart, so measure every \
             coil's height from the floor"
        )
    } else {
        format!(
            "coils {name} span a volume (relative volume {rel:.3}, more than {COPLANAR_MARGIN} × the {noise:.3} \
             that ±{mm:.0} mm on the distances can produce): the distances alone do tell the heights apart"
        )
    };
    Ok(Coplanarity {
        coils: name,
        cayley_menger_m6: cm,
        relative_volume: rel,
        noise_relative_volume: noise,
        distances_cannot_tell_heights: flag,
        message,
    })
}

fn quad_squares(distances: &[f64], n: usize, q: &[usize; 4]) -> [f64; 6] {
    let mut sq = [0.0; 6];
    for i in 0..4 {
        for j in i + 1..4 {
            sq[pair_index(i, j, 4)] = distances[pair_index(q[i], q[j], n)].powi(2);
        }
    }
    sq
}

/// Trilateration with heights ([`trilaterate_with_heights`]) and its honesty report: per-coil
/// sensitivity to ±`tape_error_m` on each distance, the coplanarity warning and the mirror convention.
/// Distances in pair order AB, AC, …; one height per coil; `tape_error_m` > 0 (the UI uses
/// [`DEFAULT_TAPE_ERROR_M`]).
pub fn trilateration_report(
    distances: &[f64],
    heights: &[f64],
    tape_error_m: f64,
) -> Result<TrilaterationReport, GeometryError> {
    crate::error::positive("tape error", tape_error_m)?;
    let solution = trilaterate_with_heights(distances, heights)?;
    let n = solution.coils.len();
    let coils = &solution.coils;
    // Free horizontal unknowns: B.x, then x and y of C, D, … (A fixed at the origin, B on +x).
    let mut vars: Vec<(usize, usize)> = vec![(1, 0)];
    for i in 2..n {
        vars.push((i, 0));
        vars.push((i, 1));
    }
    let m = distances.len();
    let mut jac = DMatrix::<f64>::zeros(m, vars.len());
    for i in 0..n {
        for j in i + 1..n {
            let k = pair_index(i, j, n);
            let diff = coils[i] - coils[j];
            let dist = diff.norm();
            if dist <= 0.0 {
                continue;
            }
            for (q, &(c, axis)) in vars.iter().enumerate() {
                if c == i {
                    jac[(k, q)] += diff[axis] / dist;
                } else if c == j {
                    jac[(k, q)] -= diff[axis] / dist;
                }
            }
        }
    }
    let jtj = jac.transpose() * &jac;
    let gain = jtj
        .cholesky()
        .map(|c| c.solve(&jac.transpose()))
        .filter(|g| g.iter().all(|v| v.is_finite()))
        .ok_or(GeometryError::DegenerateLayout {
            reason: "the distances do not fix the horizontal layout (coils on one line?)".into(),
        })?;
    let mm = tape_error_m * 1000.0;
    let mut sensitivity = Vec::with_capacity(n);
    for i in 0..n {
        let rows: Vec<usize> = (0..vars.len()).filter(|&q| vars[q].0 == i).collect();
        let per_distance_m: Vec<f64> = (0..m)
            .map(|k| rows.iter().map(|&q| gain[(q, k)].powi(2)).sum::<f64>().sqrt() * tape_error_m)
            .collect();
        let all_distances_bound_m = per_distance_m.iter().fold(0.0, |s, v| s + v);
        let mut worst: Option<(usize, f64)> = None;
        for (k, &v) in per_distance_m.iter().enumerate() {
            if v > 1e-12 && worst.is_none_or(|(_, w)| v > w) {
                worst = Some((k, v));
            }
        }
        let name = coil_name(i);
        let (worst_pair, worst_displacement_m, summary) = match worst {
            Some((k, v)) => {
                let pair = pair_label(k, n);
                let s = format!("±{mm:.0} mm on {pair} moves coil {name} by up to {:.1} mm", v * 1000.0);
                (Some(pair), v, s)
            }
            None => (
                None,
                0.0,
                format!("coil {name} defines the frame: the distances do not move it"),
            ),
        };
        sensitivity.push(CoilSensitivity {
            coil: name,
            worst_displacement_m,
            worst_pair,
            per_distance_m,
            all_distances_bound_m,
            summary,
        });
    }
    let coplanarity = coplanarity(distances, tape_error_m)?;
    Ok(TrilaterationReport {
        solution,
        convention: MIRROR_CONVENTION.into(),
        tape_error_m,
        sensitivity,
        coplanarity,
    })
}

/// Name of the pair with index `k` among N coils.
fn pair_label(k: usize, n: usize) -> String {
    for i in 0..n {
        for j in i + 1..n {
            if pair_index(i, j, n) == k {
                return pair_name(i, j);
            }
        }
    }
    String::from("??")
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::layouts::{square, tilted};
    use crate::point::{vec3, Vec3};
    use crate::trilateration::TetraDistances;

    fn heights(c: &[Vec3]) -> Vec<f64> {
        c.iter().map(|p| p.z).collect()
    }

    #[test]
    fn sensitivity_matches_a_re_solve() {
        for c in [square(), tilted()] {
            let d = TetraDistances::from_coils(&c).to_pairs();
            let h = heights(&c);
            let r = trilateration_report(&d, &h, DEFAULT_TAPE_ERROR_M).unwrap();
            for k in 0..6 {
                for sign in [1.0, -1.0] {
                    let mut dd = d;
                    dd[k] += sign * DEFAULT_TAPE_ERROR_M;
                    let t = trilaterate_with_heights(&dd, &h).unwrap();
                    for i in 0..4 {
                        let moved = (t.coils[i] - r.solution.coils[i]).norm();
                        let predicted = r.sensitivity[i].per_distance_m[k];
                        // First order: the ±5 mm re-solve agrees within a few per cent (or 0.05 mm).
                        assert!(
                            (moved - predicted).abs() <= 0.05 * predicted + 5e-5,
                            "coil {i} distance {k}: {moved} vs {predicted}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn square_sensitivities_read_like_the_ui_sentence() {
        let c = square();
        let r = trilateration_report(&TetraDistances::from_coils(&c).to_pairs(), &heights(&c), 0.005).unwrap();
        assert_eq!(r.sensitivity[0].worst_pair, None);
        assert_eq!(r.sensitivity[0].worst_displacement_m, 0.0);
        for s in &r.sensitivity[1..] {
            assert!(s.worst_displacement_m > 0.001 && s.worst_displacement_m < 0.02, "{s:?}");
            assert!(s.all_distances_bound_m >= s.worst_displacement_m);
            assert!(s.summary.starts_with("±5 mm on "), "{}", s.summary);
        }
        // B sits on +x: only its x moves, and AB moves it most.
        assert_eq!(r.sensitivity[1].worst_pair.as_deref(), Some("AB"));
        assert!(r.convention.contains("counter-clockwise"));
    }

    #[test]
    fn classroom_layouts_are_flagged_coplanar_and_a_tall_one_is_not() {
        for c in [square(), tilted()] {
            let r = trilateration_report(&TetraDistances::from_coils(&c).to_pairs(), &heights(&c), 0.005).unwrap();
            let cp = &r.coplanarity;
            assert!(cp.distances_cannot_tell_heights, "{cp:?}");
            assert!(cp.noise_relative_volume > 0.0 && cp.message.contains("measure every coil"));
        }
        // D 1.5 m above the others: the distances alone do fix its height.
        let c = [
            vec3(0.0, 0.0, 2.0),
            vec3(3.0, 0.0, 2.0),
            vec3(3.0, 3.0, 2.0),
            vec3(0.0, 3.0, 3.5),
        ];
        let r = trilateration_report(&TetraDistances::from_coils(&c).to_pairs(), &heights(&c), 0.005).unwrap();
        assert!(!r.coplanarity.distances_cannot_tell_heights, "{:?}", r.coplanarity);
        assert!(r.coplanarity.relative_volume > 0.1);
        // A regular tetrahedron has relative volume 1.
        let h = 3_f64.sqrt();
        let reg = [
            vec3(0.0, 0.0, 0.0),
            vec3(1.0, 0.0, 0.0),
            vec3(0.5, h / 2.0, 0.0),
            vec3(0.5, h / 6.0, (2.0_f64 / 3.0).sqrt()),
        ];
        let cp = coplanarity(&TetraDistances::from_coils(&reg).to_pairs(), 0.005).unwrap();
        assert!((cp.relative_volume - 1.0).abs() < 1e-9, "{}", cp.relative_volume);
    }

    #[test]
    fn bad_inputs_are_named() {
        let c = square();
        let d = TetraDistances::from_coils(&c).to_pairs();
        let e = trilateration_report(&d, &heights(&c), f64::NAN).unwrap_err();
        assert_eq!(e.to_string(), "tape error is not a finite number");
        let mut bad = d;
        bad[1] = f64::NAN;
        let e = trilateration_report(&bad, &heights(&c), 0.005).unwrap_err();
        assert_eq!(e.to_string(), "distance AC is not a finite number");
        let e = trilateration_report(&d, &[2.0, 2.0, f64::INFINITY, 2.0], 0.005).unwrap_err();
        assert_eq!(e.to_string(), "height of coil C is not a finite number");
        assert!(trilateration_report(&d, &heights(&c), -1.0).is_err());
    }

    #[test]
    fn three_coils_always_need_heights() {
        let r = trilateration_report(&[3.0, 4.0, 5.0], &[2.0, 2.0, 2.0], 0.005).unwrap();
        assert!(r.coplanarity.distances_cannot_tell_heights);
        assert_eq!(r.sensitivity.len(), 3);
    }
}
