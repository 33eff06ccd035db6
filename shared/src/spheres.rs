//! Intersections of spheres: the closed forms under forward kinematics and the slack-aware solver.

use crate::error::GeometryError;
use crate::point::Vec3;

/// Three coils prepared for the closed-form intersection of three spheres.
///
/// Local frame: origin at the first coil, eₓ towards the second, e_y in the plane of the three, e_z = eₓ × e_y
/// turned to point down, so that the root with +h is the one with the smaller world z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreeSphereFrame {
    /// Which coils (indices into the coil list).
    pub indices: [usize; 3],
    origin: Vec3,
    ex: Vec3,
    ey: Vec3,
    ez_down: Vec3,
    /// d² and i² + j², with d = |b − a| and (i, j) the coordinates of c in the plane frame.
    d_squared: f64,
    c_squared: f64,
    /// 1/(2d), 1/(2j) and i/j: the closed form needs no division per call.
    half_inv_d: f64,
    half_inv_j: f64,
    i_over_j: f64,
}

/// The two intersection points of three spheres, and h² (negative: the spheres do not meet).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereRoots {
    /// Root with the smaller world z (the platform hangs below the coils).
    pub lower: Vec3,
    /// The mirror root.
    pub upper: Vec3,
    /// h² = r₁² − x² − y² in the local frame; < 0 means the lengths cannot all be met (h is taken as 0).
    pub h_squared: f64,
}

impl ThreeSphereFrame {
    /// Prepares coils `a`, `b`, `c`; `None` if they are (nearly) on one line.
    pub fn new(a: &Vec3, b: &Vec3, c: &Vec3, indices: [usize; 3]) -> Option<Self> {
        let ab = b - a;
        let d = ab.norm();
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let ex = ab / d;
        let ac = c - a;
        let i = ex.dot(&ac);
        let perp = ac - ex * i;
        let j = perp.norm();
        if j.is_nan() || j <= 1e-9 * d.max(ac.norm()) {
            return None;
        }
        let ey = perp / j;
        let mut ez_down = ex.cross(&ey);
        if ez_down.z > 0.0 {
            ez_down = -ez_down;
        }
        Some(Self {
            indices,
            origin: *a,
            ex,
            ey,
            ez_down,
            d_squared: d * d,
            c_squared: i * i + j * j,
            half_inv_d: 0.5 / d,
            half_inv_j: 0.5 / j,
            i_over_j: i / j,
        })
    }

    /// The three coils of `coils` spanning the largest triangle (best conditioned closed form).
    pub fn best(coils: &[Vec3]) -> Result<Self, GeometryError> {
        let n = coils.len();
        let mut best: Option<(f64, [usize; 3])> = None;
        for a in 0..n {
            for b in a + 1..n {
                for c in b + 1..n {
                    let area = (coils[b] - coils[a]).cross(&(coils[c] - coils[a])).norm();
                    if best.is_none_or(|(s, _)| area > s) {
                        best = Some((area, [a, b, c]));
                    }
                }
            }
        }
        best.and_then(|(_, [a, b, c])| Self::new(&coils[a], &coils[b], &coils[c], [a, b, c]))
            .ok_or(GeometryError::DegenerateLayout {
                reason: "all coils lie on one line".into(),
            })
    }

    /// Closed-form intersection of the spheres |p − a| = r₁, |p − b| = r₂, |p − c| = r₃:
    /// x = (r₁² − r₂² + d²)/(2d), y = (r₁² − r₃² + i² + j²)/(2j) − (i/j)·x, h = ±√(r₁² − x² − y²),
    /// p = a + x·eₓ + y·e_y + h·e_z.
    pub fn intersect(&self, r1: f64, r2: f64, r3: f64) -> SphereRoots {
        let x = (r1 * r1 - r2 * r2 + self.d_squared) * self.half_inv_d;
        let y = (r1 * r1 - r3 * r3 + self.c_squared) * self.half_inv_j - self.i_over_j * x;
        let h_squared = r1 * r1 - x * x - y * y;
        let h = h_squared.max(0.0).sqrt();
        let base = self.origin + self.ex * x + self.ey * y;
        SphereRoots {
            lower: base + self.ez_down * h,
            upper: base - self.ez_down * h,
            h_squared,
        }
    }
}

/// Lowest and highest points of the circle where the spheres |p − a| = rₐ and |p − b| = r_b meet, or
/// `None` if they do not meet. Circle centre c = a + x·n with x = (rₐ² − r_b² + d²)/(2d), radius
/// ρ = √(rₐ² − x²); the extremes are c ∓ ρ·v with v the downward direction projected off n.
pub fn circle_extremes(a: &Vec3, ra: f64, b: &Vec3, rb: f64) -> Option<[Vec3; 2]> {
    let ab = b - a;
    let d = ab.norm();
    if d.is_nan() || d <= 0.0 {
        return None;
    }
    let n = ab / d;
    let x = (ra * ra - rb * rb + d * d) / (2.0 * d);
    let rho_sq = ra * ra - x * x;
    if rho_sq.is_nan() || rho_sq < 0.0 {
        return None;
    }
    let rho = rho_sq.sqrt();
    let c = a + n * x;
    let down = Vec3::new(0.0, 0.0, -1.0);
    let mut v = down - n * down.dot(&n);
    let vn = v.norm();
    if vn < 1e-12 {
        // The circle is horizontal: every point is as low as any other; take one.
        let helper = if n.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
        v = n.cross(&helper).normalize();
    } else {
        v /= vn;
    }
    Some([c + v * rho, c - v * rho])
}
