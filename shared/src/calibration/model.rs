//! The calibration model and its unknowns: |p_k − aᵢ| = oᵢ + Lᵢ(c_ik; rᵢ), with coil positions aᵢ, cable
//! zero offsets oᵢ (free length at count 0), paid-out length Lᵢ from the motor count c_ik through winch
//! i's model with drum radius rᵢ, and pose positions p_k. Residuals are divided by their σ so that the
//! fit is a weighted least squares and (JᵀJ)⁻¹ is the covariance.
//!
//! The frame is the coils' own, as in trilateration: A.x = A.y = 0 and B.y = 0 are not unknowns.

use nalgebra::{DMatrix, DVector};

use super::data::{CalibrationData, CalibrationOptions, DrumRadiusFit};
use crate::pairs::pair_name;
use crate::point::{coil_field, coil_name, Vec3};
use crate::winch::WinchModel;

/// Where each unknown sits in the parameter vector.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    pub n: usize,
    pub coil_var: Vec<[Option<usize>; 3]>,
    pub offset: Vec<usize>,
    pub radius: Vec<Option<usize>>,
    pub pose: Vec<usize>,
    pub len: usize,
}

impl Layout {
    pub fn new(n: usize, poses: usize, fit: DrumRadiusFit) -> Self {
        let mut next = 0;
        let mut take = || {
            next += 1;
            next - 1
        };
        let coil_var = (0..n)
            .map(|i| {
                let mut v = [None; 3];
                for (k, slot) in v.iter_mut().enumerate() {
                    let fixed = (i == 0 && k < 2) || (i == 1 && k == 1);
                    if !fixed {
                        *slot = Some(take());
                    }
                }
                v
            })
            .collect();
        let offset = (0..n).map(|_| take()).collect();
        let radius = match fit {
            DrumRadiusFit::Fixed => vec![None; n],
            DrumRadiusFit::Shared => {
                let r = take();
                vec![Some(r); n]
            }
            DrumRadiusFit::PerWinch => (0..n).map(|_| Some(take())).collect(),
        };
        let base = next;
        let pose = (0..poses).map(|k| base + 3 * k).collect();
        let len = base + 3 * poses;
        Self {
            n,
            coil_var,
            offset,
            radius,
            pose,
            len,
        }
    }

    /// Indices of the distinct radius unknowns.
    pub fn radius_params(&self) -> Vec<usize> {
        let mut r: Vec<usize> = self.radius.iter().flatten().copied().collect();
        r.dedup();
        r
    }

    /// A name for unknown `q`, e.g. `coil C.z`, `offset B`, `drum radius A`, `pose 3.x`.
    pub fn name(&self, q: usize) -> String {
        for (i, v) in self.coil_var.iter().enumerate() {
            for (k, s) in v.iter().enumerate() {
                if *s == Some(q) {
                    return coil_field(i, k);
                }
            }
        }
        if let Some(i) = self.offset.iter().position(|&o| o == q) {
            return format!("offset {}", coil_name(i));
        }
        if let Some(i) = self.radius.iter().position(|&r| r == Some(q)) {
            let shared = self.radius.iter().filter(|&&r| r == Some(q)).count() > 1;
            return if shared {
                "drum radius".into()
            } else {
                format!("drum radius {}", coil_name(i))
            };
        }
        for (k, &p) in self.pose.iter().enumerate() {
            if (p..p + 3).contains(&q) {
                return format!("pose {}.{}", k + 1, ['x', 'y', 'z'][q - p]);
            }
        }
        format!("unknown {q}")
    }
}

/// The current value of every unknown (and the fixed frame coordinates).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct State {
    pub coils: Vec<Vec3>,
    pub offsets: Vec<f64>,
    pub radii: Vec<f64>,
    pub poses: Vec<Vec3>,
}

impl State {
    /// The state moved by `dx`.
    pub fn stepped(&self, layout: &Layout, dx: &DVector<f64>) -> Self {
        let mut s = self.clone();
        for (i, v) in layout.coil_var.iter().enumerate() {
            for (k, q) in v.iter().enumerate() {
                if let Some(q) = q {
                    s.coils[i][k] += dx[*q];
                }
            }
        }
        for (i, &q) in layout.offset.iter().enumerate() {
            s.offsets[i] += dx[q];
        }
        for (i, q) in layout.radius.iter().enumerate() {
            if let Some(q) = q {
                s.radii[i] = self.radii[i] + dx[*q];
            }
        }
        for (k, &q) in layout.pose.iter().enumerate() {
            for a in 0..3 {
                s.poses[k][a] += dx[q + a];
            }
        }
        s
    }
}

/// Paid-out length Lᵢ(c; r) of winch `w` at count `c` with drum radius `r`, and ∂L/∂r.
pub(crate) fn paid_out(w: &WinchModel, counts: f64, r: f64) -> Option<(f64, f64)> {
    let with = |r: f64| {
        WinchModel {
            drum_radius_m: r,
            home_length_m: 0.0,
            ..*w
        }
        .steps_to_length(counts)
        .ok()
    };
    if r.is_nan() || r <= 0.0 {
        return None;
    }
    let l = with(r)?;
    let dl_dr = if w.build_up_m == 0.0 {
        l / r
    } else {
        let h = 1e-6 * r;
        (with(r + h)? - with(r - h)?) / (2.0 * h)
    };
    Some((l, dl_dr))
}

/// One weighted residual row's meaning, for the report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Row {
    Length { pose: usize, cable: usize },
    Tape(usize),
    Height(usize),
    Known { pose: usize, axis: usize },
    Radius(usize),
}

/// The problem: data, winches and options, with the row list.
pub(crate) struct Model<'a> {
    pub layout: Layout,
    pub winches: &'a [WinchModel],
    pub data: &'a CalibrationData,
    pub options: &'a CalibrationOptions,
    pub rows: Vec<Row>,
}

impl<'a> Model<'a> {
    pub fn new(winches: &'a [WinchModel], data: &'a CalibrationData, options: &'a CalibrationOptions) -> Self {
        let n = winches.len();
        let layout = Layout::new(n, data.poses.len(), options.drum_radius);
        let mut rows = Vec::new();
        for pose in 0..data.poses.len() {
            for cable in 0..n {
                rows.push(Row::Length { pose, cable });
            }
        }
        rows.extend((0..data.tape.len()).map(Row::Tape));
        rows.extend((0..data.heights.len()).map(Row::Height));
        for (pose, p) in data.poses.iter().enumerate() {
            if p.known_position.is_some() {
                rows.extend((0..3).map(|axis| Row::Known { pose, axis }));
            }
        }
        if options.drum_radius_sigma_m.is_some() {
            rows.extend(layout.radius_params().into_iter().map(Row::Radius));
        }
        Self {
            layout,
            winches,
            data,
            options,
            rows,
        }
    }

    /// The first winch using radius unknown `q`.
    fn radius_owner(&self, q: usize) -> usize {
        self.layout.radius.iter().position(|&r| r == Some(q)).unwrap_or(0)
    }

    /// Unweighted residual of a row, its σ, and its Jacobian entries (unknown, ∂r/∂x) before weighting.
    fn row(&self, s: &State, row: Row, grad: &mut Vec<(usize, f64)>) -> Option<(f64, f64)> {
        grad.clear();
        let lay = &self.layout;
        let coil_grad = |grad: &mut Vec<(usize, f64)>, i: usize, g: Vec3| {
            for k in 0..3 {
                if let Some(q) = lay.coil_var[i][k] {
                    grad.push((q, g[k]));
                }
            }
        };
        match row {
            Row::Length { pose, cable } => {
                let d = s.poses[pose] - s.coils[cable];
                let dist = d.norm();
                if dist.is_nan() || dist <= 0.0 {
                    return None;
                }
                let u = d / dist;
                let c = self.data.poses[pose].counts[cable];
                let (l, dl_dr) = paid_out(&self.winches[cable], c, s.radii[cable])?;
                for a in 0..3 {
                    grad.push((lay.pose[pose] + a, u[a]));
                }
                coil_grad(grad, cable, -u);
                grad.push((lay.offset[cable], -1.0));
                if let Some(q) = lay.radius[cable] {
                    grad.push((q, -dl_dr));
                }
                Some((dist - s.offsets[cable] - l, self.options.length_sigma_m))
            }
            Row::Tape(t) => {
                let t = &self.data.tape[t];
                let d = s.coils[t.from] - s.coils[t.to];
                let dist = d.norm();
                if dist.is_nan() || dist <= 0.0 {
                    return None;
                }
                coil_grad(grad, t.from, d / dist);
                coil_grad(grad, t.to, -d / dist);
                Some((dist - t.distance_m, t.sigma_m))
            }
            Row::Height(h) => {
                let h = &self.data.heights[h];
                coil_grad(grad, h.coil, Vec3::z());
                Some((s.coils[h.coil].z - h.height_m, h.sigma_m))
            }
            Row::Known { pose, axis } => {
                let known = self.data.poses[pose].known_position?;
                grad.push((lay.pose[pose] + axis, 1.0));
                Some((s.poses[pose][axis] - known.position[axis], known.sigma_m))
            }
            Row::Radius(q) => {
                let i = self.radius_owner(q);
                grad.push((q, 1.0));
                Some((
                    s.radii[i] - self.winches[i].drum_radius_m,
                    self.options.drum_radius_sigma_m?,
                ))
            }
        }
    }

    /// Weighted residuals r/σ and their Jacobian; `None` if the state is not evaluable (e.g. a radius ≤ 0).
    pub fn evaluate(&self, s: &State) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let m = self.rows.len();
        let mut r = DVector::<f64>::zeros(m);
        let mut jac = DMatrix::<f64>::zeros(m, self.layout.len);
        let mut grad = Vec::with_capacity(8);
        for (k, &row) in self.rows.iter().enumerate() {
            let (v, sigma) = self.row(s, row, &mut grad)?;
            r[k] = v / sigma;
            for &(q, g) in &grad {
                jac[(k, q)] += g / sigma;
            }
        }
        if r.iter().all(|v| v.is_finite()) && jac.iter().all(|v| v.is_finite()) {
            Some((r, jac))
        } else {
            None
        }
    }

    /// A label for a row, e.g. `tape distance AC`, `height of coil B`, `pose 1 known position.z`.
    pub fn row_name(&self, row: Row) -> String {
        match row {
            Row::Length { pose, cable } => format!("pose {} length {}", pose + 1, coil_name(cable)),
            Row::Tape(t) => {
                let t = &self.data.tape[t];
                format!("tape distance {}", pair_name(t.from.min(t.to), t.from.max(t.to)))
            }
            Row::Height(h) => format!("height of coil {}", coil_name(self.data.heights[h].coil)),
            Row::Known { pose, axis } => format!("pose {} known position.{}", pose + 1, ['x', 'y', 'z'][axis]),
            Row::Radius(q) => format!("{} prior", self.layout.name(q)),
        }
    }
}
