//! Layout fitting for the Setup page: classical multidimensional scaling (MDS) for a start, then
//! Gauss–Newton / Levenberg–Marquardt on the distance errors. Used by the trilateration functions.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::error::GeometryError;
use crate::pairs::pair_index;
use crate::point::Vec3;

/// Most refinement iterations.
const MAX_ITERATIONS: u32 = 200;

/// Classical MDS: B = −½·J·D²·J with J = I − 11ᵀ/N; coordinates = top `dim` eigenvectors scaled by
/// √λ. Returns N points (unused axes 0).
pub fn classical_mds(n: usize, d: &[f64], dim: usize) -> Result<Vec<Vec3>, GeometryError> {
    let mut d2 = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in i + 1..n {
            let v = d[pair_index(i, j, n)].powi(2);
            d2[(i, j)] = v;
            d2[(j, i)] = v;
        }
    }
    let centre = DMatrix::identity(n, n) - DMatrix::from_element(n, n, 1.0 / n as f64);
    let b = -0.5 * &centre * d2 * &centre;
    let eig = SymmetricEigen::new(b);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &c| eig.eigenvalues[c].total_cmp(&eig.eigenvalues[a]));
    let mut pts = vec![Vec3::zeros(); n];
    for (axis, &k) in order.iter().take(dim.min(3)).enumerate() {
        let s = eig.eigenvalues[k].max(0.0).sqrt();
        for (i, p) in pts.iter_mut().enumerate() {
            p[axis] = eig.eigenvectors[(i, k)] * s;
        }
    }
    if pts.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(GeometryError::NotConverged {
            what: "multidimensional scaling".into(),
            iterations: 0,
        });
    }
    Ok(pts)
}

/// Moves points into the frame A at the origin, B on +x, C with y > 0 (and, in 3-D, C in the xy-plane,
/// D with z ≥ 0). In 2-D only x and y are touched.
fn align(pts: &mut [Vec3], planar: bool) -> Result<(), GeometryError> {
    let degenerate = || GeometryError::DegenerateLayout {
        reason: "coils A, B and C lie on one line".into(),
    };
    let a = pts[0];
    for p in pts.iter_mut() {
        if planar {
            p.x -= a.x;
            p.y -= a.y;
        } else {
            *p -= a;
        }
    }
    let mut b = pts[1];
    if planar {
        b.z = 0.0;
    }
    let bn = b.norm();
    if bn.is_nan() || bn <= 0.0 {
        return Err(degenerate());
    }
    let ex = b / bn;
    let (ey, ez) = if planar {
        (Vec3::new(-ex.y, ex.x, 0.0), Vec3::z())
    } else {
        let c = pts[2];
        let perp = c - ex * ex.dot(&c);
        let pn = perp.norm();
        if pn.is_nan() || pn <= 1e-9 * bn {
            return Err(degenerate());
        }
        let ey = perp / pn;
        (ey, ex.cross(&ey))
    };
    for p in pts.iter_mut() {
        let q = if planar {
            Vec3::new(p.dot(&ex), p.dot(&ey), p.z)
        } else {
            Vec3::new(p.dot(&ex), p.dot(&ey), p.dot(&ez))
        };
        *p = q;
    }
    if pts[2].y.abs() <= 1e-9 * bn {
        return Err(degenerate());
    }
    if pts[2].y < 0.0 {
        pts.iter_mut().for_each(|p| p.y = -p.y);
    }
    if !planar && pts.len() > 3 && pts[3].z < 0.0 {
        pts.iter_mut().for_each(|p| p.z = -p.z);
    }
    Ok(())
}

/// Fits N coils to measured distances `d` (pair order). `seed_d` are the distances given to MDS
/// (horizontal ones when heights are known). With `heights`, coil i keeps z = hᵢ and only the horizontal
/// layout is fitted (2N − 3 unknowns); without, all of 3-D (3N − 6 unknowns).
pub fn fit_layout(n: usize, d: &[f64], seed_d: &[f64], heights: Option<&[f64]>) -> Result<Vec<Vec3>, GeometryError> {
    let planar = heights.is_some();
    let mut pts = classical_mds(n, seed_d, if planar { 2 } else { 3 })?;
    if let Some(h) = heights {
        for (p, z) in pts.iter_mut().zip(h) {
            p.z = *z;
        }
    }
    align(&mut pts, planar)?;
    // Free unknowns: (coil, axis) pairs not fixed by the frame.
    let mut vars: Vec<(usize, usize)> = Vec::new();
    for i in 1..n {
        let axes: &[usize] = match (planar, i) {
            (_, 1) => &[0],
            (true, _) => &[0, 1],
            (false, 2) => &[0, 1],
            (false, _) => &[0, 1, 2],
        };
        vars.extend(axes.iter().map(|&k| (i, k)));
    }
    let m = d.len();
    let v = vars.len();
    let scale = d.iter().fold(1.0_f64, |s, x| s.max(*x));
    let eval = |pts: &[Vec3]| -> (DVector<f64>, DMatrix<f64>) {
        let mut r = DVector::zeros(m);
        let mut jac = DMatrix::zeros(m, v);
        for i in 0..n {
            for j in i + 1..n {
                let k = pair_index(i, j, n);
                let diff = pts[i] - pts[j];
                let dist = diff.norm();
                r[k] = dist - d[k];
                if dist > 0.0 {
                    for (q, &(c, axis)) in vars.iter().enumerate() {
                        if c == i {
                            jac[(k, q)] += diff[axis] / dist;
                        } else if c == j {
                            jac[(k, q)] -= diff[axis] / dist;
                        }
                    }
                }
            }
        }
        (r, jac)
    };
    let (mut r, mut jac) = eval(&pts);
    let mut cost = r.norm_squared();
    let mut mu = 0.0_f64;
    for _ in 0..MAX_ITERATIONS {
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * &r;
        let damped = &jtj + DMatrix::identity(v, v) * mu;
        let step = damped.cholesky().map(|c| c.solve(&(-&jtr)));
        let Some(step) = step else {
            mu = (mu * 10.0).max(1e-9 * (1.0 + jtj.trace()));
            continue;
        };
        let mut trial = pts.clone();
        for (q, &(c, axis)) in vars.iter().enumerate() {
            trial[c][axis] += step[q];
        }
        let (r2, j2) = eval(&trial);
        let cost2 = r2.norm_squared();
        if cost2 <= cost * (1.0 + 1e-12) + 1e-30 {
            pts = trial;
            r = r2;
            jac = j2;
            cost = cost2;
            mu = if mu < 1e-12 { 0.0 } else { mu / 10.0 };
            if step.norm() <= 1e-13 * scale {
                break;
            }
        } else {
            if mu > 1e12 * (1.0 + jtj.trace()) {
                break;
            }
            mu = (mu * 10.0).max(1e-9 * (1.0 + jtj.trace()));
        }
    }
    if pts.iter().any(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(GeometryError::NotConverged {
            what: "layout fit".into(),
            iterations: MAX_ITERATIONS,
        });
    }
    align(&mut pts, planar)?;
    Ok(pts)
}
