//! Coil coordinates from measured inter-coil distances (the Setup page).
//!
//! Frame convention: A at the origin, B on the +x axis, C with y > 0 — so A → B → C runs
//! counter-clockwise seen from above. Distances alone cannot tell a layout from its mirror image; this
//! convention fixes it, and the UI must say so.
//!
//! Six distances of four coils have no redundancy: noise is silently absorbed and the residual is zero.
//! With coplanar coils (the usual case) the Cayley–Menger determinant is ≈ 0 and z_D is garbage. Better,
//! and what the UI should recommend: also measure each coil's height above the floor and fit the
//! horizontal layout by least squares ([`trilaterate_with_heights`]), which leaves real residuals.

use serde::{Deserialize, Serialize};

use crate::error::GeometryError;
use crate::mds;
use crate::pairs::{coils_for_pairs, pair_index, pair_name};
use crate::point::{coil_name, vec3, Vec3, COORD_LIMIT_M};

/// The six distances between four coils, in metres. Unknown keys are refused (a typo is reported, not
/// ignored).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TetraDistances {
    /// |AB|
    pub ab: f64,
    /// |AC|
    pub ac: f64,
    /// |AD|
    pub ad: f64,
    /// |BC|
    pub bc: f64,
    /// |BD|
    pub bd: f64,
    /// |CD|
    pub cd: f64,
}

impl TetraDistances {
    /// In pair order AB, AC, AD, BC, BD, CD (see [`pair_index`]).
    pub fn to_pairs(&self) -> [f64; 6] {
        [self.ab, self.ac, self.ad, self.bc, self.bd, self.cd]
    }

    /// The distances of four known points.
    pub fn from_coils(c: &[Vec3; 4]) -> Self {
        let d = |i: usize, j: usize| (c[i] - c[j]).norm();
        Self {
            ab: d(0, 1),
            ac: d(0, 2),
            ad: d(0, 3),
            bc: d(1, 2),
            bd: d(1, 3),
            cd: d(2, 3),
        }
    }
}

/// Options of the trilateration checks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrilaterationOptions {
    /// How far below zero z_D² may come, as a length ζ: z_D² ≥ −ζ² is accepted (and z_D taken as 0).
    /// With 1 mm of tape noise on coplanar coils z_D² is negative half the time and |z_D| reaches
    /// 0.17 m at the 95th percentile, so the default ζ = 0.3 m refuses only sets no tetrahedron can have.
    pub coplanar_tolerance_m: f64,
}

impl Default for TrilaterationOptions {
    fn default() -> Self {
        Self {
            coplanar_tolerance_m: 0.3,
        }
    }
}

/// How well one fitted distance matches its measurement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairResidual {
    /// The two coils, e.g. `"AC"`.
    pub pair: String,
    /// Measured distance (m).
    pub measured_m: f64,
    /// Distance between the fitted coils (m).
    pub fitted_m: f64,
    /// fitted − measured (m).
    pub residual_m: f64,
}

/// The fitted coil coordinates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trilateration {
    /// Coil coordinates, A first, in the frame A at origin, B on +x, C with y > 0.
    pub coils: Vec<Vec3>,
    /// One entry per measured distance, in pair order.
    pub residuals: Vec<PairResidual>,
    /// Root-mean-square residual (m).
    pub rms_residual_m: f64,
    /// For the plain 4-coil solution: the Cayley–Menger determinant 288·V² = 8·d_AB²·y_C²·z_D² (m⁶).
    pub cayley_menger_m6: Option<f64>,
}

/// Checks every distance (finite, positive, not absurd) and the triangle inequality on every face:
/// for each triple, the longest side ≤ the sum of the two others.
pub fn check_distances(n: usize, d: &[f64]) -> Result<(), GeometryError> {
    for i in 0..n {
        for j in i + 1..n {
            let v = d[pair_index(i, j, n)];
            let name = || format!("distance {}", pair_name(i, j));
            if !v.is_finite() {
                return Err(GeometryError::non_finite(name()));
            }
            if v <= 0.0 {
                return Err(GeometryError::NonPositive {
                    field: name().into(),
                    value: v,
                });
            }
            if v > COORD_LIMIT_M {
                return Err(GeometryError::OutOfRange {
                    field: name().into(),
                    value: v,
                    min: 0.0,
                    max: COORD_LIMIT_M,
                });
            }
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let s = [d[pair_index(i, j, n)], d[pair_index(i, k, n)], d[pair_index(j, k, n)]];
                let longest = s[0].max(s[1]).max(s[2]);
                let others = s[0] + s[1] + s[2] - longest;
                if longest > others * (1.0 + 1e-12) {
                    return Err(GeometryError::TriangleInequality {
                        face: [coil_name(i), coil_name(j), coil_name(k)]
                            .iter()
                            .collect::<String>()
                            .into(),
                        longest_m: longest,
                        other_sum_m: others,
                    });
                }
            }
        }
    }
    Ok(())
}

/// Per-pair residuals of fitted coils against measured distances.
pub fn residuals(coils: &[Vec3], d: &[f64]) -> (Vec<PairResidual>, f64) {
    let n = coils.len();
    let mut out = Vec::with_capacity(d.len());
    let mut ss = 0.0;
    for i in 0..n {
        for j in i + 1..n {
            let measured = d[pair_index(i, j, n)];
            let fitted = (coils[i] - coils[j]).norm();
            ss += (fitted - measured).powi(2);
            out.push(PairResidual {
                pair: pair_name(i, j),
                measured_m: measured,
                fitted_m: fitted,
                residual_m: fitted - measured,
            });
        }
    }
    let rms = (ss / d.len().max(1) as f64).sqrt();
    (out, rms)
}

/// Four coils from their six distances (plain 3-D trilateration):
/// x_B = d_AB; x_C = (d_AB² + d_AC² − d_BC²)/(2d_AB), y_C = √(d_AC² − x_C²);
/// x_D = (d_AB² + d_AD² − d_BD²)/(2d_AB), y_D = (d_AD² − d_CD² + x_C² + y_C² − 2x_C·x_D)/(2y_C),
/// z_D = √(d_AD² − x_D² − y_D²) ≥ 0 (by convention: D above the plane ABC; the mirror is
/// indistinguishable). Checks the triangle inequality on all four faces and the Cayley–Menger
/// determinant (288·V² = 8·d_AB²·y_C²·z_D² must be ≥ 0, within the coplanar tolerance).
pub fn trilaterate(d: &TetraDistances, options: &TrilaterationOptions) -> Result<Trilateration, GeometryError> {
    let pairs = d.to_pairs();
    check_distances(4, &pairs)?;
    let [ab, ac, ad, bc, bd, cd] = pairs;
    let xc = (ab * ab + ac * ac - bc * bc) / (2.0 * ab);
    let yc = (ac * ac - xc * xc).max(0.0).sqrt();
    if yc <= 1e-9 * ab {
        return Err(GeometryError::DegenerateLayout {
            reason: "coils A, B and C lie on one line".into(),
        });
    }
    let xd = (ab * ab + ad * ad - bd * bd) / (2.0 * ab);
    let yd = (ad * ad - cd * cd + xc * xc + yc * yc - 2.0 * xc * xd) / (2.0 * yc);
    let zd2 = ad * ad - xd * xd - yd * yd;
    let tol = options.coplanar_tolerance_m;
    if !tol.is_finite() || tol < 0.0 {
        return Err(GeometryError::OutOfRange {
            field: "coplanar tolerance".into(),
            value: tol,
            min: 0.0,
            max: f64::INFINITY,
        });
    }
    if zd2 < -(tol * tol) {
        return Err(GeometryError::CayleyMenger {
            z_d_squared_m2: zd2,
            tolerance_m2: tol * tol,
        });
    }
    let coils = vec![
        Vec3::zeros(),
        vec3(ab, 0.0, 0.0),
        vec3(xc, yc, 0.0),
        vec3(xd, yd, zd2.max(0.0).sqrt()),
    ];
    let (res, rms) = residuals(&coils, &pairs);
    Ok(Trilateration {
        coils,
        residuals: res,
        rms_residual_m: rms,
        cayley_menger_m6: Some(8.0 * ab * ab * yc * yc * zd2),
    })
}

/// Coils from distances and measured heights (any 3 ≤ N ≤ 8; distances in pair order AB, AC, …):
/// each distance becomes a horizontal one √(dᵢⱼ² − (hᵢ − hⱼ)²), classical MDS in 2-D gives a start, then
/// Gauss–Newton minimises Σ(√(|Pᵢ − Pⱼ|² + (hᵢ − hⱼ)²) − dᵢⱼ)² over the horizontal positions. Coil i is
/// returned at height hᵢ; A horizontally at the origin, B on +x, C with y > 0. The per-distance residuals
/// are real: with 1 mm tape noise the coils come out ≈ 0.85 mm from the truth (median).
pub fn trilaterate_with_heights(distances: &[f64], heights: &[f64]) -> Result<Trilateration, GeometryError> {
    let n = coils_for_pairs(distances.len())?;
    if heights.len() != n {
        return Err(GeometryError::WrongCount {
            what: "coil heights".into(),
            expected: n,
            got: heights.len(),
        });
    }
    for (i, h) in heights.iter().enumerate() {
        if !h.is_finite() {
            return Err(GeometryError::non_finite(format!("height of coil {}", coil_name(i))));
        }
        if h.abs() > COORD_LIMIT_M {
            return Err(GeometryError::OutOfRange {
                field: format!("height of coil {}", coil_name(i)).into(),
                value: *h,
                min: -COORD_LIMIT_M,
                max: COORD_LIMIT_M,
            });
        }
    }
    check_distances(n, distances)?;
    let mut horizontal = vec![0.0; distances.len()];
    for i in 0..n {
        for j in i + 1..n {
            let k = pair_index(i, j, n);
            let dh = heights[i] - heights[j];
            let h2 = distances[k].powi(2) - dh * dh;
            if h2 < 0.0 {
                return Err(GeometryError::DistanceBelowHeightDifference {
                    pair: pair_name(i, j).into(),
                    distance_m: distances[k],
                    height_difference_m: dh.abs(),
                });
            }
            horizontal[k] = h2.sqrt();
        }
    }
    let coils = mds::fit_layout(n, distances, &horizontal, Some(heights))?;
    let (res, rms) = residuals(&coils, distances);
    Ok(Trilateration {
        coils,
        residuals: res,
        rms_residual_m: rms,
        cayley_menger_m6: None,
    })
}

/// Coils from distances alone for any 4 ≤ N ≤ 8: N = 4 is [`trilaterate`]; N > 4 uses classical MDS in
/// 3-D (B = −½·J·D²·J, top three eigenvectors) refined by Gauss–Newton on the distance errors. Frame: A
/// at the origin, B on +x, C in the xy-plane with y > 0, D with z ≥ 0.
pub fn trilaterate_n(distances: &[f64], options: &TrilaterationOptions) -> Result<Trilateration, GeometryError> {
    let n = coils_for_pairs(distances.len())?;
    if n == 4 {
        let d = distances;
        return trilaterate(
            &TetraDistances {
                ab: d[0],
                ac: d[1],
                ad: d[2],
                bc: d[3],
                bd: d[4],
                cd: d[5],
            },
            options,
        );
    }
    if n < 4 {
        return Err(GeometryError::WrongCount {
            what: "coils for 3-D trilateration without heights (at least 4)".into(),
            expected: 4,
            got: n,
        });
    }
    check_distances(n, distances)?;
    let coils = mds::fit_layout(n, distances, distances, None)?;
    let (res, rms) = residuals(&coils, distances);
    Ok(Trilateration {
        coils,
        residuals: res,
        rms_residual_m: rms,
        cayley_menger_m6: None,
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::layouts::{square, tilted};

    fn opts() -> TrilaterationOptions {
        TrilaterationOptions::default()
    }

    #[test]
    fn a_3_4_5_tetrahedron_by_hand() {
        // A (0,0,0), B (3,0,0), C (0,4,0), D (0,0,12): AB 3, AC 4, AD 12, BC 5, BD √153, CD √160.
        let d = TetraDistances {
            ab: 3.0,
            ac: 4.0,
            ad: 12.0,
            bc: 5.0,
            bd: 153_f64.sqrt(),
            cd: 160_f64.sqrt(),
        };
        let t = trilaterate(&d, &opts()).unwrap();
        let want = [
            vec3(0.0, 0.0, 0.0),
            vec3(3.0, 0.0, 0.0),
            vec3(0.0, 4.0, 0.0),
            vec3(0.0, 0.0, 12.0),
        ];
        for (a, b) in t.coils.iter().zip(want.iter()) {
            assert!((a - b).norm() < 1e-12, "{a:?} vs {b:?}");
        }
        // 288·V² with V = 3·4·12/6 = 24.
        assert!((t.cayley_menger_m6.unwrap() - 288.0 * 24.0 * 24.0).abs() < 1e-6);
        assert!(t.rms_residual_m < 1e-12);
    }

    #[test]
    fn cayley_menger_matches_the_determinant() {
        let c = tilted();
        let t = trilaterate(&TetraDistances::from_coils(&c), &opts()).unwrap();
        let d2 = |i: usize, j: usize| (c[i] - c[j]).norm_squared();
        let mut m = nalgebra::Matrix5::<f64>::from_element(1.0);
        for i in 0..5 {
            m[(i, i)] = 0.0;
        }
        for i in 0..4 {
            for j in 0..4 {
                if i != j {
                    m[(i + 1, j + 1)] = d2(i, j);
                }
            }
        }
        let det = m.determinant();
        assert!((t.cayley_menger_m6.unwrap() - det).abs() < 1e-9 * det.abs().max(1.0));
    }

    #[test]
    fn square_layout_comes_back_in_its_own_frame() {
        // The square already has A at the origin, B on +x, C with y > 0.
        for c in [square(), tilted()] {
            let pairs = TetraDistances::from_coils(&c).to_pairs();
            let heights: Vec<f64> = c.iter().map(|p| p.z).collect();
            let t = trilaterate_with_heights(&pairs, &heights).unwrap();
            for (a, b) in t.coils.iter().zip(c.iter()) {
                assert!((a - b).norm() < 1e-9, "{a:?} vs {b:?}");
            }
            assert!(t.rms_residual_m < 1e-12);
            assert_eq!(t.residuals[5].pair, "CD");
        }
    }

    #[test]
    fn heights_give_real_residuals() {
        // 1 mm more on AC: six equations, five unknowns, so the misfit shows.
        let c = square();
        let mut pairs = TetraDistances::from_coils(&c).to_pairs();
        pairs[1] += 0.001;
        let t = trilaterate_with_heights(&pairs, &[2.0; 4]).unwrap();
        assert!(t.rms_residual_m > 1e-5);
        assert!(t.residuals.iter().all(|r| r.residual_m.abs() < 0.001));
    }

    #[test]
    fn broken_measurements_are_named() {
        let mut d = TetraDistances::from_coils(&square());
        d.bd = 7.0; // ABD: 7 > 3 + 3
        let e = trilaterate(&d, &opts()).unwrap_err();
        assert_eq!(
            e,
            GeometryError::TriangleInequality {
                face: "ABD".into(),
                longest_m: 7.0,
                other_sum_m: 6.0
            }
        );
        let mut d = TetraDistances::from_coils(&square());
        d.bd = 5.5; // every face still a triangle, but no tetrahedron: flat square with a long diagonal
        assert!(matches!(
            trilaterate(&d, &opts()),
            Err(GeometryError::CayleyMenger { .. })
        ));
        let mut d = TetraDistances::from_coils(&square());
        d.cd = f64::NAN;
        assert_eq!(
            trilaterate(&d, &opts()).unwrap_err().to_string(),
            "distance CD is not a finite number"
        );
        d.cd = 0.0;
        assert!(matches!(
            trilaterate(&d, &opts()),
            Err(GeometryError::NonPositive { .. })
        ));
        let pairs = TetraDistances::from_coils(&square()).to_pairs();
        let e = trilaterate_with_heights(&pairs, &[2.0, 2.0, 2.0, 6.0]).unwrap_err();
        assert!(matches!(e, GeometryError::DistanceBelowHeightDifference { .. }), "{e}");
        assert!(trilaterate_with_heights(&pairs[..5], &[2.0; 4]).is_err());
    }

    #[test]
    fn six_coils_by_mds() {
        let c: Vec<Vec3> = vec![
            vec3(0.0, 0.0, 2.0),
            vec3(3.0, 0.0, 2.1),
            vec3(4.0, 2.0, 1.9),
            vec3(2.5, 3.5, 2.2),
            vec3(0.2, 3.0, 1.8),
            vec3(-0.8, 1.5, 2.05),
        ];
        let n = c.len();
        let mut d = vec![0.0; n * (n - 1) / 2];
        for i in 0..n {
            for j in i + 1..n {
                d[pair_index(i, j, n)] = (c[i] - c[j]).norm();
            }
        }
        let h: Vec<f64> = c.iter().map(|p| p.z).collect();
        let t = trilaterate_with_heights(&d, &h).unwrap();
        for (a, b) in t.coils.iter().zip(c.iter()) {
            assert!((a - b).norm() < 1e-9, "{a:?} vs {b:?}");
        }
        let t3 = trilaterate_n(&d, &opts()).unwrap();
        assert!(t3.rms_residual_m < 1e-9);
        assert!(t3.coils[2].z.abs() < 1e-12 && t3.coils[2].y > 0.0 && t3.coils[1].y.abs() < 1e-12);
    }
}
