//! Statics of a suspended point mass: which cable tensions hold the platform still at a point?
//!
//! Equilibrium: Σ tᵢ·uᵢ = W·e_z, i.e. A·t = w, with uᵢ = (aᵢ − p)/|aᵢ − p| (platform → coil), the
//! structure matrix A = [u₁ … u_N] and W = m·g. With 3 cables t = A⁻¹w is unique. With 4 cables the
//! solutions form the line t = A⁺w + λn (n spans the null space of A) and the bounds t_min ≤ tᵢ ≤ t_max cut
//! it to an exact interval of λ. With 5 to 8 cables the set is a polytope of dimension N − 3; the max-min
//! and min-max tensions are then small linear programmes solved exactly by vertex enumeration
//! ([`crate::small_lp`]).
//!
//! Computed tensions are a model, not a measurement: in a real rigid 4-cable robot small length errors
//! decide how the load is shared.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{positive, GeometryError};
use crate::linalg::SMALL;
use crate::per_cable::PerCable;
use crate::point::{coil_name, finite_point, Vec3, TARGET};
use crate::small_lp::{maximize, Constraint};

/// Platform mass, gravity and the tension bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StaticsConfig {
    /// Platform mass m in kg (default 0.2).
    pub mass_kg: f64,
    /// Gravity g in m/s² (default 9.81).
    pub gravity_m_s2: f64,
    /// Least tension for a cable to count as taut, N (default 0.17: keeps sag of thin braid under 0.1 mm).
    pub min_tension_n: f64,
    /// Largest tension a winch or cable may take, N (default 10).
    pub max_tension_n: f64,
}

impl Default for StaticsConfig {
    fn default() -> Self {
        Self {
            mass_kg: 0.2,
            gravity_m_s2: 9.81,
            min_tension_n: 0.17,
            max_tension_n: 10.0,
        }
    }
}

impl StaticsConfig {
    /// Platform weight W = m·g in newtons.
    pub fn weight_n(&self) -> f64 {
        self.mass_kg * self.gravity_m_s2
    }

    /// Checks the figures: finite, m, g, t_max > 0, 0 ≤ t_min < t_max.
    pub fn validate(&self) -> Result<(), GeometryError> {
        positive("platform mass", self.mass_kg)?;
        positive("gravity", self.gravity_m_s2)?;
        positive("maximum tension", self.max_tension_n)?;
        if !self.min_tension_n.is_finite() {
            return Err(GeometryError::non_finite("minimum tension"));
        }
        if self.min_tension_n < 0.0 || self.min_tension_n >= self.max_tension_n {
            return Err(GeometryError::OutOfRange {
                field: "minimum tension".into(),
                value: self.min_tension_n,
                min: 0.0,
                max: self.max_tension_n,
            });
        }
        Ok(())
    }
}

/// The exact set of equilibrium tensions of a 4-cable robot: t = base + λ·direction, λ ∈ [λ_min, λ_max]
/// (empty when λ_min > λ_max). base = A⁺w, direction = n/|n| with nⱼ = (−1)ʲ·det(A without column j).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TensionInterval {
    /// A⁺w, the least-norm equilibrium (N).
    pub base_n: PerCable<f64>,
    /// Unit null vector n of A: adding λn changes no force.
    pub direction: PerCable<f64>,
    /// Smallest λ with every tension within bounds.
    pub lambda_min: f64,
    /// Largest λ with every tension within bounds.
    pub lambda_max: f64,
}

impl TensionInterval {
    /// Tensions t = base + λ·direction.
    pub fn at(&self, lambda: f64) -> PerCable<f64> {
        PerCable::from_fn(self.base_n.len(), |i| self.base_n[i] + lambda * self.direction[i])
    }

    /// Whether the interval holds at least one λ.
    pub fn is_empty(&self) -> bool {
        self.lambda_min.is_nan() || self.lambda_max.is_nan() || self.lambda_min > self.lambda_max
    }
}

/// Tensions at a point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StaticsReport {
    /// Platform weight W = m·g (N).
    pub weight_n: f64,
    /// The chosen distribution (N): within bounds, the one with the largest least tension (max-min).
    /// When no distribution is within bounds: the max-min one if a cable must go slack, otherwise the
    /// one with the smallest largest tension.
    pub tensions_n: PerCable<f64>,
    /// Some distribution has t_min ≤ tᵢ ≤ t_max for every cable.
    pub feasible: bool,
    /// Some distribution has every tᵢ ≥ t_min (all cables taut), ignoring t_max.
    pub can_be_taut: bool,
    /// The largest least tension over all equilibria, max_t minᵢ tᵢ (N); `None` when no equilibrium
    /// exists at all (e.g. the platform level with the coils).
    pub best_min_tension_n: Option<f64>,
    /// The cable that has that least tension (the first to go slack).
    pub slackest_cable: usize,
    /// The smallest largest tension over equilibria with all tᵢ ≥ t_min (N); `None` if no such
    /// equilibrium exists.
    pub least_max_tension_n: Option<f64>,
    /// The cable that has that largest tension.
    pub tightest_cable: usize,
    /// For 4 cables: the exact feasible set.
    pub interval: Option<TensionInterval>,
    /// |A·t − w| for the chosen distribution (N): 0 up to rounding.
    pub equilibrium_residual_n: f64,
}

/// Unit vectors platform → coil, uᵢ = (aᵢ − p)/|aᵢ − p|.
pub fn unit_vectors(coils: &[Vec3], p: &Vec3) -> Result<PerCable<Vec3>, GeometryError> {
    PerCable::try_from_fn(coils.len(), |i| {
        let d = coils[i] - p;
        let l = d.norm();
        if l > 0.0 && l.is_finite() {
            Ok(d / l)
        } else {
            Err(GeometryError::OutOfRange {
                field: format!("distance from the platform to coil {}", coil_name(i)).into(),
                value: l,
                min: f64::MIN_POSITIVE,
                max: f64::MAX,
            })
        }
    })
}

/// Statics at point p: weight W = m·g, equilibrium Σ tᵢuᵢ = W·e_z, tension bounds from `config`.
pub fn statics(coils: &[Vec3], p: &Vec3, config: &StaticsConfig) -> Result<StaticsReport, GeometryError> {
    finite_point(TARGET, p)?;
    config.validate()?;
    let units = unit_vectors(coils, p)?;
    distribute(&units, config.weight_n(), config.min_tension_n, config.max_tension_n)
}

/// Equilibrium tensions for unit vectors uᵢ (platform → coil), weight W and bounds
/// t_min ≤ tᵢ ≤ t_max (t_max may be +∞). Solves A·t = W·e_z exactly: 3 cables t = A⁻¹w; 4 cables the
/// interval t = A⁺w + λn; 5 to 8 cables small linear programmes.
pub fn distribute(units: &[Vec3], weight_n: f64, t_min: f64, t_max: f64) -> Result<StaticsReport, GeometryError> {
    let w = Vector3::new(0.0, 0.0, weight_n);
    let mut report = match units.len() {
        3 => three(units, w, t_min, t_max),
        4 => four(units, w, t_min, t_max),
        5..=8 => many(units, w, t_min, t_max),
        n => return Err(GeometryError::CoilCount { got: n, min: 3, max: 8 }),
    };
    let force: Vector3<f64> = units.iter().zip(report.tensions_n.iter()).map(|(u, t)| u * *t).sum();
    report.equilibrium_residual_n = (force - w).norm();
    Ok(report)
}

fn argmin(t: &[f64]) -> usize {
    (0..t.len()).fold(0, |b, i| if t[i] < t[b] { i } else { b })
}

fn argmax(t: &[f64]) -> usize {
    (0..t.len()).fold(0, |b, i| if t[i] > t[b] { i } else { b })
}

fn degenerate(n: usize, weight_n: f64) -> StaticsReport {
    StaticsReport {
        weight_n,
        tensions_n: PerCable::filled(n),
        feasible: false,
        can_be_taut: false,
        best_min_tension_n: None,
        slackest_cable: 0,
        least_max_tension_n: None,
        tightest_cable: 0,
        interval: None,
        equilibrium_residual_n: weight_n,
    }
}

fn three(units: &[Vec3], w: Vector3<f64>, t_min: f64, t_max: f64) -> StaticsReport {
    let a = Matrix3::from_columns(&[units[0], units[1], units[2]]);
    let Some(t) = a.lu().solve(&w).filter(|t| t.iter().all(|v| v.is_finite())) else {
        return degenerate(3, w.z);
    };
    let t = PerCable::from_fn(3, |i| t[i]);
    let (lo, hi) = (argmin(&t), argmax(&t));
    StaticsReport {
        weight_n: w.z,
        tensions_n: t,
        feasible: t[lo] >= t_min && t[hi] <= t_max,
        can_be_taut: t[lo] >= t_min,
        best_min_tension_n: Some(t[lo]),
        slackest_cable: lo,
        least_max_tension_n: (t[lo] >= t_min).then_some(t[hi]),
        tightest_cable: hi,
        interval: None,
        equilibrium_residual_n: 0.0,
    }
}

/// Values of λ kept finite when a bound is missing.
const BIG: f64 = 1e12;

/// λ-interval where lo ≤ aᵢ + λ·bᵢ ≤ hi for every i.
fn interval(a: &[f64], b: &[f64], lo: f64, hi: f64) -> (f64, f64) {
    let (mut l, mut u) = (-BIG, BIG);
    for (&ai, &bi) in a.iter().zip(b) {
        if bi.abs() < 1e-300 {
            if ai < lo || ai > hi {
                return (1.0, 0.0);
            }
            continue;
        }
        let x1 = (lo - ai) / bi;
        let x2 = (hi - ai) / bi; // ±∞ when hi = +∞
        let (mn, mx) = if bi > 0.0 { (x1, x2) } else { (x2, x1) };
        l = l.max(mn);
        u = u.min(mx);
    }
    (l, u)
}

/// max over λ ∈ [l, u] of minᵢ(aᵢ + λ·bᵢ) (concave, piecewise linear: the optimum is an end or a
/// crossing of two lines). Returns (λ, value).
fn max_min(a: &[f64], b: &[f64], l: f64, u: f64) -> (f64, f64) {
    let g = |x: f64| a.iter().zip(b).fold(f64::INFINITY, |m, (&ai, &bi)| m.min(ai + x * bi));
    let mut best = (l, g(l));
    let mut consider = |x: f64| {
        if x >= l && x <= u {
            let v = g(x);
            if v > best.1 {
                best = (x, v);
            }
        }
    };
    consider(u);
    for i in 0..a.len() {
        for j in i + 1..a.len() {
            let db = b[i] - b[j];
            if db != 0.0 {
                consider((a[j] - a[i]) / db);
            }
        }
    }
    best
}

fn four(units: &[Vec3], w: Vector3<f64>, t_min: f64, t_max: f64) -> StaticsReport {
    let u = units;
    let det3 = |a: &Vec3, b: &Vec3, c: &Vec3| a.dot(&b.cross(c));
    let nv = [
        det3(&u[1], &u[2], &u[3]),
        -det3(&u[0], &u[2], &u[3]),
        det3(&u[0], &u[1], &u[3]),
        -det3(&u[0], &u[1], &u[2]),
    ];
    let m: Matrix3<f64> = u.iter().map(|v| v * v.transpose()).sum();
    let nn = nv.iter().map(|v| v * v).sum::<f64>().sqrt();
    let Some(y) = m.lu().solve(&w).filter(|y| y.iter().all(|v| v.is_finite())) else {
        return degenerate(4, w.z);
    };
    if nn.is_nan() || nn < 1e-14 {
        return degenerate(4, w.z);
    }
    let base: [f64; 4] = std::array::from_fn(|i| u[i].dot(&y));
    let dir: [f64; 4] = std::array::from_fn(|i| nv[i] / nn);
    let neg_base: [f64; 4] = std::array::from_fn(|i| -base[i]);
    let neg_dir: [f64; 4] = std::array::from_fn(|i| -dir[i]);
    let at = |x: f64| PerCable::from_fn(4, |i| base[i] + x * dir[i]);

    let (lam_slack, best_min) = max_min(&base, &dir, -BIG, BIG);
    let slackest_cable = argmin(&at(lam_slack));
    let (l_lo, l_hi) = interval(&base, &dir, t_min, f64::INFINITY);
    let can_be_taut = l_lo <= l_hi;
    let (lam_tight, least_max) = if can_be_taut {
        let (x, v) = max_min(&neg_base, &neg_dir, l_lo, l_hi);
        (x, -v)
    } else {
        (lam_slack, f64::NAN)
    };
    let tightest_cable = argmax(&at(lam_tight));
    let (b_lo, b_hi) = interval(&base, &dir, t_min, t_max);
    let feasible = can_be_taut && b_lo <= b_hi;
    let chosen = if feasible {
        max_min(&base, &dir, b_lo, b_hi).0
    } else if can_be_taut {
        lam_tight
    } else {
        lam_slack
    };
    StaticsReport {
        weight_n: w.z,
        tensions_n: at(chosen),
        feasible,
        can_be_taut,
        best_min_tension_n: Some(best_min),
        slackest_cable,
        least_max_tension_n: can_be_taut.then_some(least_max),
        tightest_cable,
        interval: Some(TensionInterval {
            base_n: PerCable::from_fn(4, |i| base[i]),
            direction: PerCable::from_fn(4, |i| dir[i]),
            lambda_min: b_lo,
            lambda_max: b_hi,
        }),
        equilibrium_residual_n: 0.0,
    }
}

/// 5 to 8 cables: t = t₀ + V·λ with V a null-space basis of A built from the best-conditioned three
/// columns, then linear programmes in (λ, s).
fn many(units: &[Vec3], w: Vector3<f64>, t_min: f64, t_max: f64) -> StaticsReport {
    let n = units.len();
    let mut basis = (0.0, [0usize, 1, 2]);
    for a in 0..n {
        for b in a + 1..n {
            for c in b + 1..n {
                let d = units[a].dot(&units[b].cross(&units[c])).abs();
                if d > basis.0 {
                    basis = (d, [a, b, c]);
                }
            }
        }
    }
    let (det, cols) = basis;
    if det.is_nan() || det < 1e-12 {
        return degenerate(n, w.z);
    }
    let bm = Matrix3::from_columns(&[units[cols[0]], units[cols[1]], units[cols[2]]]);
    let Some(binv) = bm.try_inverse() else {
        return degenerate(n, w.z);
    };
    let mut t0 = [0.0; 8];
    let tb = binv * w;
    for (r, &c) in cols.iter().enumerate() {
        t0[c] = tb[r];
    }
    let free: Vec<usize> = (0..n).filter(|i| !cols.contains(i)).collect();
    let k = free.len();
    // V[i][q]: effect of λ_q on tᵢ.
    let mut v = [[0.0; SMALL]; 8];
    for (q, &j) in free.iter().enumerate() {
        v[j][q] = 1.0;
        let x = binv * units[j];
        for (r, &c) in cols.iter().enumerate() {
            v[c][q] = -x[r];
        }
    }
    let tensions = |x: &[f64; SMALL]| PerCable::from_fn(n, |i| t0[i] + (0..k).map(|q| v[i][q] * x[q]).sum::<f64>());
    let m = k + 1;
    let row = |i: usize, sign_l: f64, s: f64, h: f64| {
        let mut g = [0.0; SMALL];
        for q in 0..k {
            g[q] = sign_l * v[i][q];
        }
        g[k] = s;
        Constraint { g, h }
    };
    let mut obj = [0.0; SMALL];
    // LP1: maximise s with tᵢ ≥ s.
    obj[k] = 1.0;
    let mut cons: Vec<Constraint> = (0..n).map(|i| row(i, -1.0, 1.0, t0[i])).collect();
    let Some(x1) = maximize(m, &obj, &cons) else {
        return degenerate(n, w.z);
    };
    let t1 = tensions(&x1);
    let slackest_cable = argmin(&t1);
    let best_min = t1[slackest_cable];
    let can_be_taut = best_min >= t_min;
    let mut report = StaticsReport {
        weight_n: w.z,
        tensions_n: t1,
        feasible: false,
        can_be_taut,
        best_min_tension_n: Some(best_min),
        slackest_cable,
        least_max_tension_n: None,
        tightest_cable: argmax(&t1),
        interval: None,
        equilibrium_residual_n: 0.0,
    };
    if !can_be_taut {
        return report;
    }
    // LP3: minimise s with t_min ≤ tᵢ ≤ s.
    obj[k] = -1.0;
    let lp3: Vec<Constraint> = (0..n)
        .map(|i| row(i, 1.0, -1.0, -t0[i]))
        .chain((0..n).map(|i| row(i, -1.0, 0.0, t0[i] - t_min)))
        .collect();
    let Some(x3) = maximize(m, &obj, &lp3) else {
        return report;
    };
    let t3 = tensions(&x3);
    report.tightest_cable = argmax(&t3);
    let least_max = t3[report.tightest_cable];
    report.least_max_tension_n = Some(least_max);
    report.feasible = least_max <= t_max;
    if !report.feasible {
        report.tensions_n = t3;
    } else if t1[argmax(&t1)] > t_max {
        // LP2: maximise s with s ≤ tᵢ ≤ t_max.
        obj[k] = 1.0;
        cons.extend((0..n).map(|i| row(i, 1.0, 0.0, t_max - t0[i])));
        if let Some(x2) = maximize(m, &obj, &cons) {
            report.tensions_n = tensions(&x2);
        }
    }
    report
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::layouts::{square, tilted};
    use crate::point::vec3;

    fn cfg() -> StaticsConfig {
        StaticsConfig::default()
    }

    #[test]
    fn centre_one_metre_down_shares_the_weight() {
        // By symmetry every cable carries t = W·l/(4h) = 0.2·9.81·√5.5/(4·1) ≈ 1.150 N.
        let r = statics(&square(), &vec3(1.5, 1.5, 1.0), &cfg()).unwrap();
        let expected = 0.2 * 9.81 * 5.5_f64.sqrt() / 4.0;
        for t in r.tensions_n.iter() {
            assert!((t - expected).abs() < 1e-9, "{t}");
        }
        assert!((expected - 1.150).abs() < 1e-3);
        assert!(r.feasible && r.can_be_taut);
        assert!(r.equilibrium_residual_n < 1e-12);
    }

    #[test]
    fn tensions_explode_near_the_coil_plane() {
        // 0.1 m below the plane: W·l/(4·0.1) ≈ 10.4 N per cable, above the 10 N default bound.
        let r = statics(&square(), &vec3(1.5, 1.5, 1.9), &cfg()).unwrap();
        let expected = 0.2 * 9.81 * (4.5_f64 + 0.01).sqrt() / 0.4;
        assert!((r.least_max_tension_n.unwrap() - expected).abs() < 1e-9);
        assert!((expected - 10.4).abs() < 0.05);
        assert!(r.can_be_taut && !r.feasible);
    }

    #[test]
    fn max_min_distribution_off_centre() {
        // docs/GEOMETRY.md: at (0.5, 0.5, 1.0) the max-min distribution is 1.77 / 0.51 / 0.51 / 0.51 N.
        let r = statics(&square(), &vec3(0.5, 0.5, 1.0), &cfg()).unwrap();
        let t = r.tensions_n;
        assert!((t[0] - 1.77).abs() < 0.005, "{t:?}");
        for i in 1..4 {
            assert!((t[i] - 0.51).abs() < 0.005, "{t:?}");
        }
        let iv = r.interval.unwrap();
        assert!(!iv.is_empty());
    }

    #[test]
    fn outside_the_footprint_a_cable_goes_slack() {
        let r = statics(&square(), &vec3(3.4, 1.5, 1.0), &cfg()).unwrap();
        assert!(!r.can_be_taut && !r.feasible);
        assert!(r.best_min_tension_n.unwrap() < 0.17);
        // The coils on the far side (A at x = 0 or D) are the ones that cannot pull.
        assert!(r.slackest_cable == 0 || r.slackest_cable == 3, "{}", r.slackest_cable);
    }

    #[test]
    fn the_general_method_agrees_with_the_interval_on_four_cables() {
        for coils in [square(), tilted()] {
            for p in [
                vec3(1.5, 1.5, 1.0),
                vec3(0.5, 0.5, 1.0),
                vec3(2.7, 0.4, 0.3),
                vec3(1.0, 2.0, 1.7),
                vec3(3.4, 1.5, 1.0),
            ] {
                let u = unit_vectors(&coils, &p).unwrap();
                let w = Vector3::new(0.0, 0.0, 1.962);
                let a = four(&u, w, 0.17, 10.0);
                let b = many(&u, w, 0.17, 10.0);
                assert_eq!(a.can_be_taut, b.can_be_taut, "{p:?}");
                assert_eq!(a.feasible, b.feasible, "{p:?}");
                assert!((a.best_min_tension_n.unwrap() - b.best_min_tension_n.unwrap()).abs() < 1e-9);
                if a.can_be_taut {
                    assert!((a.least_max_tension_n.unwrap() - b.least_max_tension_n.unwrap()).abs() < 1e-9);
                }
                if a.feasible {
                    let mina = a.tensions_n.iter().copied().fold(f64::INFINITY, f64::min);
                    let minb = b.tensions_n.iter().copied().fold(f64::INFINITY, f64::min);
                    assert!((mina - minb).abs() < 1e-9);
                }
            }
        }
    }

    #[test]
    fn three_and_eight_cables() {
        let tri = [vec3(0.0, 0.0, 2.0), vec3(3.0, 0.0, 2.0), vec3(1.5, 2.6, 2.0)];
        let r = statics(&tri, &vec3(1.5, 0.87, 1.0), &cfg()).unwrap();
        assert!(r.feasible && r.equilibrium_residual_n < 1e-12);
        let oct: Vec<Vec3> = (0..8)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 8.0;
                vec3(1.5 + 1.5 * a.cos(), 1.5 + 1.5 * a.sin(), 2.0)
            })
            .collect();
        let r = statics(&oct, &vec3(1.6, 1.4, 1.0), &cfg()).unwrap();
        assert!(r.feasible);
        assert!(r.equilibrium_residual_n < 1e-9);
        for t in r.tensions_n.iter() {
            assert!(*t >= 0.17 - 1e-9 && *t <= 10.0 + 1e-9);
        }
    }

    #[test]
    fn bad_input_is_named() {
        let e = statics(&square(), &vec3(0.0, f64::INFINITY, 1.0), &cfg()).unwrap_err();
        assert_eq!(e, GeometryError::non_finite("target.y"));
        let bad = StaticsConfig { mass_kg: -1.0, ..cfg() };
        assert!(matches!(
            statics(&square(), &vec3(1.0, 1.0, 1.0), &bad),
            Err(GeometryError::NonPositive { .. })
        ));
        assert!(statics(&square(), &vec3(0.0, 0.0, 2.0), &cfg()).is_err());
    }
}
