//! The slack-aware position: where the platform really hangs when the lengths disagree.
//!
//! A hanging platform sinks as low as its cables let it: it sits at the lowest point of the intersection
//! of the balls |p − aᵢ| ≤ lᵢ (a convex set). Cables that end up shorter than their paid-out length are
//! slack; the Lagrange multipliers of the balls are the tensions divided by the weight, so a zero
//! multiplier names a slack cable.

use serde::{Deserialize, Serialize};

use crate::error::GeometryError;
use crate::fk::check_lengths;
use crate::linalg::{solve_small, SMALL};
use crate::per_cable::PerCable;
use crate::point::{check_coils, coil_name, Vec3};
use crate::spheres::{circle_extremes, ThreeSphereFrame};
use crate::statics::distribute;

/// The lowest point reachable with the given lengths, and which cables are slack there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlackAwareSolution {
    /// The lowest point p of ⋂ {|p − aᵢ| ≤ lᵢ}.
    pub position: Vec3,
    /// Multipliers tᵢ/W (tension over platform weight); 0 for a slack cable.
    pub tension_per_weight: PerCable<f64>,
    /// Spare length lᵢ − |p − aᵢ| in metres (0 for a taut cable).
    pub spare_m: PerCable<f64>,
    /// Whether each cable is slack.
    pub slack: PerCable<bool>,
}

impl SlackAwareSolution {
    /// Names of the slack cables, e.g. `"D"` or `"BD"` (empty if none).
    pub fn slack_cables(&self) -> String {
        self.slack
            .iter()
            .enumerate()
            .filter(|(_, &s)| s)
            .map(|(i, _)| coil_name(i))
            .collect()
    }
}

/// Lowest point of the intersection of the balls |p − aᵢ| ≤ lᵢ: minimise z subject to |p − aᵢ|² ≤ lᵢ².
///
/// Exact active-set enumeration: the optimum touches 1, 2 or 3 spheres, so it is the lowest point of one
/// ball (aᵢ − lᵢ·e_z), an extreme point of the circle of two spheres, or a root of three spheres; the
/// lowest candidate inside every ball wins. Multipliers from Σ_{active} (tᵢ/W)·uᵢ = e_z.
pub fn lowest_point_in_balls(coils: &[Vec3], lengths: &[f64]) -> Result<SlackAwareSolution, GeometryError> {
    check_coils(coils)?;
    check_lengths(coils.len(), lengths)?;
    let n = coils.len();
    let scale = lengths.iter().fold(1.0_f64, |s, &l| s.max(l));
    let tol = 1e-9 * scale;
    let inside = |p: &Vec3| (0..n).all(|i| (p - coils[i]).norm() <= lengths[i] + tol);
    let mut best: Option<Vec3> = None;
    let mut offer = |p: Vec3| {
        if p.iter().all(|v| v.is_finite()) && inside(&p) && best.is_none_or(|b| p.z < b.z - 1e-12 * scale) {
            best = Some(p);
        }
    };
    for i in 0..n {
        offer(coils[i] - Vec3::z() * lengths[i]);
        for j in i + 1..n {
            if let Some(pts) = circle_extremes(&coils[i], lengths[i], &coils[j], lengths[j]) {
                pts.into_iter().for_each(&mut offer);
            }
            for k in j + 1..n {
                if let Some(f) = ThreeSphereFrame::new(&coils[i], &coils[j], &coils[k], [i, j, k]) {
                    let r = f.intersect(lengths[i], lengths[j], lengths[k]);
                    if r.h_squared >= -tol * scale {
                        offer(r.lower);
                        offer(r.upper);
                    }
                }
            }
        }
    }
    let Some(p) = best else {
        return Err(GeometryError::NoCommonPoint {
            detail: "no point lies within reach of every cable; check the lengths".into(),
        });
    };
    let spare = PerCable::from_fn(n, |i| (lengths[i] - (p - coils[i]).norm()).max(0.0));
    let active: PerCable<bool> = PerCable::from_fn(n, |i| spare[i] <= 1e-7 * scale);
    let idx: Vec<usize> = (0..n).filter(|&i| active[i]).collect();
    let units: Vec<Vec3> = idx
        .iter()
        .map(|&i| {
            let d = coils[i] - p;
            let l = d.norm();
            if l > 0.0 {
                d / l
            } else {
                Vec3::z()
            }
        })
        .collect();
    let mut tau = PerCable::<f64>::filled(n);
    if units.len() <= 3 {
        // Least squares Σ τᵢuᵢ ≈ e_z on the active set (exact at the optimum).
        let m = units.len();
        let mut a = [[0.0; SMALL]; SMALL];
        let mut b = [0.0; SMALL];
        for r in 0..m {
            for c in 0..m {
                a[r][c] = units[r].dot(&units[c]);
            }
            b[r] = units[r].z;
        }
        if let Some(x) = solve_small(m, a, b, 1e-14) {
            for (r, &i) in idx.iter().enumerate() {
                tau[i] = x[r].max(0.0);
            }
        }
    } else {
        let rep = distribute(&units, 1.0, 0.0, f64::INFINITY)?;
        for (r, &i) in idx.iter().enumerate() {
            tau[i] = rep.tensions_n[r].max(0.0);
        }
    }
    let slack = PerCable::from_fn(n, |i| !active[i] || tau[i] <= 1e-9);
    Ok(SlackAwareSolution {
        position: p,
        tension_per_weight: tau,
        spare_m: spare,
        slack,
    })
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
    fn consistent_lengths_give_the_point_and_no_slack_cable() {
        let p = vec3(1.2, 1.7, 0.8);
        for coils in [square(), tilted()] {
            let l = cable_lengths(&coils, &p).unwrap();
            let s = lowest_point_in_balls(&coils, &l).unwrap();
            assert!((s.position - p).norm() < 1e-9, "{:?}", s.position);
            assert_eq!(s.slack_cables(), "");
        }
    }

    #[test]
    fn ten_mm_of_slack_on_d_is_found_and_named() {
        // p inside triangle ABC: A, B, C alone hold it, D is 10 mm too long.
        let coils = square();
        let p = vec3(2.0, 1.0, 1.0);
        let mut l = cable_lengths(&coils, &p).unwrap();
        l[3] += 0.010;
        let s = lowest_point_in_balls(&coils, &l).unwrap();
        assert!((s.position - p).norm() < 1e-9, "{:?}", s.position);
        assert_eq!(s.slack_cables(), "D");
        assert!((s.spare_m[3] - 0.010).abs() < 1e-9);
        assert!(s.tension_per_weight[0] > 0.0 && s.tension_per_weight[3] == 0.0);
    }

    #[test]
    fn one_long_cable_pair_hangs_below_the_others() {
        // Lengthen B and D a lot: the platform hangs on A and C, on the circle below the AC diagonal.
        let coils = square();
        let l = [2.5, 5.0, 2.5, 5.0];
        let s = lowest_point_in_balls(&coils, &l).unwrap();
        let mid = vec3(1.5, 1.5, 2.0);
        let half = (18.0_f64).sqrt() / 2.0;
        let depth = (6.25 - half * half).sqrt();
        assert!(
            (s.position - (mid - Vec3::z() * depth)).norm() < 1e-9,
            "{:?}",
            s.position
        );
        assert_eq!(s.slack_cables(), "BD");
    }

    #[test]
    fn lengths_that_cannot_meet_are_refused() {
        let e = lowest_point_in_balls(&square(), &[0.5, 0.5, 0.5, 0.5]).unwrap_err();
        assert!(matches!(e, GeometryError::NoCommonPoint { .. }));
    }
}
