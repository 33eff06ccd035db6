//! The fit: checks that the data can determine the robot, weighted Levenberg–Marquardt from the start
//! guess, then the covariance (JᵀJ)⁻¹ and the verdict.

use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen};

use super::data::{validate, CalibrationData, CalibrationOptions};
use super::model::{paid_out, Layout, Model, Row, State};
use super::report::{
    CalibrationReport, CalibrationVerdict, CoilUncertainty, FittedValue, PoseFit, PriorResidual, INTERVAL_95,
};
use crate::error::GeometryError;
use crate::fk::forward_kinematics;
use crate::point::{coil_name, Vec3};
use crate::trilateration_report::MIRROR_CONVENTION;
use crate::winch::WinchModel;

/// Fewest poses a calibration accepts (beyond what the unknown count needs): fewer leave too little
/// redundancy to see a bad pose.
pub const MIN_POSES: usize = 8;
/// Extra equations beyond the unknowns required, per coil.
pub const REDUNDANCY_PER_COIL: usize = 2;
/// The poses' RMS distance from their centre must be at least this fraction of the coils' RMS horizontal
/// distance from theirs (SQUARE: 0.2 × 2.12 m = 0.42 m).
pub const MIN_SPREAD_FRACTION: f64 = 0.2;
/// Data whose weakest combination of coil coordinates and offsets is uncertain by more than this (95 %)
/// are refused: they cannot calibrate anything (length-only data on a near-coplanar layout leave ≈ 60 mm,
/// see docs/GEOMETRY.md).
pub const REFUSE_95_M: f64 = 0.05;

/// Fits coil positions, cable zero offsets (the free length at count 0) and optionally drum radii to the
/// recorded poses and priors, by weighted Levenberg–Marquardt from `start_coils` and the winches' home
/// lengths and radii. Frame: the coils' own ([`MIRROR_CONVENTION`]); known positions are given in it.
///
/// Refuses, with what to add: too few poses ([`GeometryError::TooFewPoses`]), poses bunched together
/// ([`GeometryError::PosesBunched`]), and data that leave a gauge freedom or a weak shape mode
/// ([`GeometryError::PoorlyDetermined`]). Every input number is checked and a bad one named.
pub fn calibrate(
    start_coils: &[Vec3],
    winches: &[WinchModel],
    data: &CalibrationData,
    options: &CalibrationOptions,
) -> Result<CalibrationReport, GeometryError> {
    validate(start_coils, winches, data, options)?;
    let n = start_coils.len();
    let has_known = data.poses.iter().any(|p| p.known_position.is_some());
    if data.heights.is_empty() && !has_known {
        return Err(GeometryError::PoorlyDetermined {
            mode: "the height of the whole robot (every coil and pose moved up or down together)".into(),
            uncertainty_m: f64::INFINITY,
            advice: "the coil heights measured from the floor, or a known platform position (the home mark)".into(),
        });
    }
    let model = Model::new(winches, data, options);
    let unknowns = model.layout.len;
    let equations = model.rows.len();
    let required = unknowns + REDUNDANCY_PER_COIL * n;
    if equations < required || data.poses.len() < MIN_POSES {
        // Each pose adds n equations and 3 unknowns.
        let per_pose = n.saturating_sub(3);
        let fixed_eq = equations - data.poses.len() * n;
        let fixed_unknowns = unknowns - 3 * data.poses.len();
        let needed = if per_pose == 0 {
            if fixed_eq >= fixed_unknowns + REDUNDANCY_PER_COIL * n {
                MIN_POSES
            } else {
                return Err(GeometryError::PoorlyDetermined {
                    mode: "the coils (poses of a 3-cable robot add as many unknowns as equations)".into(),
                    uncertainty_m: f64::INFINITY,
                    advice: "tape distances, heights and known positions of the poses".into(),
                });
            }
        } else {
            let short = (fixed_unknowns + REDUNDANCY_PER_COIL * n).saturating_sub(fixed_eq);
            short.div_ceil(per_pose).max(MIN_POSES)
        };
        if data.poses.len() < needed {
            return Err(GeometryError::TooFewPoses {
                needed,
                given: data.poses.len(),
            });
        }
    }
    let start = start_state(start_coils, winches, data);
    check_spread(&start.coils, &start.poses)?;
    let (mut state, iterations) = levenberg_marquardt(&model, start)?;
    if !has_known && n >= 3 && state.coils[2].y < 0.0 {
        // Mirror image: equally good without known points; the convention keeps C on +y.
        state.coils.iter_mut().for_each(|c| c.y = -c.y);
        state.poses.iter_mut().for_each(|p| p.y = -p.y);
    }
    let (r, jac) = model.evaluate(&state).ok_or(GeometryError::NotConverged {
        what: "calibration fit".into(),
        iterations,
    })?;
    let dof = equations.saturating_sub(unknowns).max(1);
    let chi2_per_dof = r.norm_squared() / dof as f64;
    let covariance = covariance(&model, &state, &jac, data)? * chi2_per_dof.max(1.0);
    refuse_weak_mode(&model, &state, &covariance, data)?;
    Ok(report(&model, &state, &r, &covariance, chi2_per_dof, iterations))
}

/// Start: the given coils in the frame (A.x = A.y = B.y = 0), offsets = home lengths, radii as
/// configured, poses from forward kinematics (or their known position).
fn start_state(start_coils: &[Vec3], winches: &[WinchModel], data: &CalibrationData) -> State {
    let mut coils = start_coils.to_vec();
    coils[0].x = 0.0;
    coils[0].y = 0.0;
    coils[1].y = 0.0;
    let offsets: Vec<f64> = winches.iter().map(|w| w.home_length_m).collect();
    let radii: Vec<f64> = winches.iter().map(|w| w.drum_radius_m).collect();
    let n = coils.len() as f64;
    let centroid = coils.iter().fold(Vec3::zeros(), |s, c| s + c) / n;
    let lowest = coils.iter().map(|c| c.z).fold(f64::INFINITY, f64::min);
    let fallback = centroid - Vec3::z();
    let poses = data
        .poses
        .iter()
        .map(|p| {
            if let Some(k) = p.known_position {
                return k.position;
            }
            let lengths: Option<Vec<f64>> = p
                .counts
                .iter()
                .zip(winches)
                .enumerate()
                .map(|(i, (&c, w))| paid_out(w, c, radii[i]).map(|(l, _)| offsets[i] + l))
                .collect();
            let p = lengths
                .and_then(|l| forward_kinematics(&coils, &l).ok())
                .map_or(fallback, |s| s.position);
            // Poses hang below the coils (the fit keeps them there).
            Vec3::new(p.x, p.y, p.z.min(lowest - 0.05))
        })
        .collect();
    State {
        coils,
        offsets,
        radii,
        poses,
    }
}

fn rms_from_centroid(points: impl Iterator<Item = Vec3> + Clone) -> f64 {
    let count = points.clone().count().max(1) as f64;
    let c = points.clone().fold(Vec3::zeros(), |s, p| s + p) / count;
    (points.map(|p| (p - c).norm_squared()).sum::<f64>() / count).sqrt()
}

fn check_spread(coils: &[Vec3], poses: &[Vec3]) -> Result<(), GeometryError> {
    let footprint = rms_from_centroid(coils.iter().map(|c| Vec3::new(c.x, c.y, 0.0)));
    let needed_m = MIN_SPREAD_FRACTION * footprint;
    let spread_m = rms_from_centroid(poses.iter().copied());
    if spread_m < needed_m {
        return Err(GeometryError::PosesBunched { spread_m, needed_m });
    }
    Ok(())
}

/// Whether every pose is below the lowest coil.
fn hangs_below(s: &State) -> bool {
    let lowest = s.coils.iter().map(|c| c.z).fold(f64::INFINITY, f64::min);
    s.poses.iter().all(|p| p.z < lowest)
}

fn levenberg_marquardt(model: &Model, mut state: State) -> Result<(State, u32), GeometryError> {
    let not_converged = |iterations| GeometryError::NotConverged {
        what: "calibration fit".into(),
        iterations,
    };
    let (mut r, mut jac) = model.evaluate(&state).ok_or(not_converged(0))?;
    let mut cost = r.norm_squared();
    let mut mu = 1e-3;
    let size = model.layout.len;
    for it in 1..=model.options.max_iterations {
        let h = jac.transpose() * &jac;
        let g = jac.transpose() * &r;
        let max_diag = (0..size).map(|q| h[(q, q)]).fold(0.0_f64, f64::max);
        let mut damped = h.clone();
        for q in 0..size {
            damped[(q, q)] += mu * h[(q, q)].max(1e-9 * max_diag);
        }
        let step = damped.cholesky().map(|c| c.solve(&(-&g)));
        let Some(step) = step else {
            mu *= 10.0;
            if mu > 1e12 {
                return Err(not_converged(it));
            }
            continue;
        };
        let trial = state.stepped(&model.layout, &step);
        // The platform hangs below the coils: a step that lifts a pose above the lowest coil heads for
        // the mirror pose (same lengths on near-coplanar coils) and is rejected.
        let evaluated = if hangs_below(&trial) {
            model.evaluate(&trial)
        } else {
            None
        };
        match evaluated {
            Some((r2, j2)) if r2.norm_squared() <= cost => {
                let gain = cost - r2.norm_squared();
                state = trial;
                r = r2;
                jac = j2;
                cost = r.norm_squared();
                mu = (mu / 3.0).max(1e-12);
                if step.amax() < 1e-10 || gain <= 1e-14 * cost.max(1e-30) {
                    return Ok((state, it));
                }
            }
            _ => {
                mu *= 4.0;
                if mu > 1e10 {
                    // No step decreases the cost: a minimum to working precision.
                    return Ok((state, it));
                }
            }
        }
    }
    Err(not_converged(model.options.max_iterations))
}

/// (JᵀJ)⁻¹ by way of the column-scaled matrix; a (near) null direction is refused with its name.
fn covariance(
    model: &Model,
    state: &State,
    jac: &DMatrix<f64>,
    data: &CalibrationData,
) -> Result<DMatrix<f64>, GeometryError> {
    let size = model.layout.len;
    let h = jac.transpose() * jac;
    let scale = DVector::from_iterator(size, (0..size).map(|q| 1.0 / h[(q, q)].max(1e-300).sqrt()));
    let hs = DMatrix::from_fn(size, size, |a, b| h[(a, b)] * scale[a] * scale[b]);
    let eig = SymmetricEigen::new(hs);
    let (kmin, &lmin) = eig
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .ok_or(GeometryError::DegenerateLayout {
            reason: "no unknowns".into(),
        })?;
    let lmax = eig.eigenvalues.iter().fold(0.0_f64, |m, v| m.max(*v));
    if lmin.is_nan() || lmin <= 1e-12 * lmax {
        let v = DVector::from_fn(size, |q, _| eig.eigenvectors[(q, kmin)] * scale[q]);
        return Err(GeometryError::PoorlyDetermined {
            mode: describe_mode(model, state, &v, None).into(),
            uncertainty_m: f64::INFINITY,
            advice: advice(data).into(),
        });
    }
    let mut inv = DMatrix::zeros(size, size);
    for k in 0..size {
        let col = eig.eigenvectors.column(k);
        inv += (col * col.transpose()) / eig.eigenvalues[k];
    }
    Ok(DMatrix::from_fn(size, size, |a, b| inv[(a, b)] * scale[a] * scale[b]))
}

/// The unknowns that describe the robot: coil coordinates and offsets (and radii).
fn robot_params(layout: &Layout) -> Vec<usize> {
    let mut v: Vec<usize> = layout.coil_var.iter().flatten().flatten().copied().collect();
    v.extend(&layout.offset);
    v.extend(layout.radius_params());
    v
}

fn refuse_weak_mode(
    model: &Model,
    state: &State,
    cov: &DMatrix<f64>,
    data: &CalibrationData,
) -> Result<(), GeometryError> {
    let params = robot_params(&model.layout);
    let sub = DMatrix::from_fn(params.len(), params.len(), |a, b| cov[(params[a], params[b])]);
    let eig = SymmetricEigen::new(sub);
    let Some((k, &lmax)) = eig.eigenvalues.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) else {
        return Ok(());
    };
    let uncertainty_m = INTERVAL_95 * lmax.max(0.0).sqrt();
    if uncertainty_m > REFUSE_95_M {
        let mut v = DVector::zeros(model.layout.len);
        for (a, &q) in params.iter().enumerate() {
            v[q] = eig.eigenvectors[(a, k)];
        }
        return Err(GeometryError::PoorlyDetermined {
            mode: describe_mode(model, state, &v, Some(&params)).into(),
            uncertainty_m,
            advice: advice(data).into(),
        });
    }
    Ok(())
}

/// A rigid motion of the whole robot: the velocity of a point.
type Motion = Box<dyn Fn(Vec3) -> Vec3>;

/// Names a direction in parameter space: a rigid motion of the whole robot if it is one, otherwise the
/// three unknowns it moves most.
fn describe_mode(model: &Model, state: &State, v: &DVector<f64>, only: Option<&[usize]>) -> String {
    let lay = &model.layout;
    let centroid = state.coils.iter().fold(Vec3::zeros(), |s, c| s + c) / state.coils.len() as f64;
    let motions: [(&str, Motion); 6] = [
        ("a shift of the whole robot along x", Box::new(|_| Vec3::x())),
        ("a shift of the whole robot along y", Box::new(|_| Vec3::y())),
        ("a shift of the whole robot up or down", Box::new(|_| Vec3::z())),
        (
            "a tilt of the whole robot about the x axis",
            Box::new(move |p| Vec3::x().cross(&(p - centroid))),
        ),
        (
            "a tilt of the whole robot about the y axis",
            Box::new(move |p| Vec3::y().cross(&(p - centroid))),
        ),
        (
            "a rotation of the whole robot about the vertical",
            Box::new(move |p| Vec3::z().cross(&(p - centroid))),
        ),
    ];
    let keep = |q: usize| only.is_none_or(|o| o.contains(&q));
    for (name, f) in &motions {
        let mut g = DVector::zeros(lay.len);
        for (i, vars) in lay.coil_var.iter().enumerate() {
            let d = f(state.coils[i]);
            for (k, q) in vars.iter().enumerate() {
                if let Some(q) = *q {
                    if keep(q) {
                        g[q] = d[k];
                    }
                }
            }
        }
        for (p, &q) in lay.pose.iter().enumerate() {
            let d = f(state.poses[p]);
            for a in 0..3 {
                if keep(q + a) {
                    g[q + a] = d[a];
                }
            }
        }
        let gn = g.norm();
        if gn > 0.0 && (g.dot(v) / (gn * v.norm())).abs() > 0.95 {
            return (*name).into();
        }
    }
    let mut parts: Vec<(usize, f64)> = (0..lay.len).filter(|&q| keep(q)).map(|q| (q, v[q].abs())).collect();
    parts.sort_by(|a, b| b.1.total_cmp(&a.1));
    let names: Vec<String> = parts.iter().take(3).map(|&(q, _)| lay.name(q)).collect();
    format!("a weak shape mode moving {} together", names.join(", "))
}

fn advice(data: &CalibrationData) -> String {
    let mut add = Vec::new();
    if data.heights.is_empty() {
        add.push("the coil heights measured from the floor");
    }
    if data.tape.is_empty() {
        add.push("tape distances between the coils");
    }
    if !data.poses.iter().any(|p| p.known_position.is_some()) {
        add.push("a known platform position (the home mark)");
    }
    add.push("more poses spread over the workspace (near its edges and at different heights)");
    add.join(", or ")
}

fn report(
    model: &Model,
    state: &State,
    r: &DVector<f64>,
    cov: &DMatrix<f64>,
    chi2_per_dof: f64,
    iterations: u32,
) -> CalibrationReport {
    let lay = &model.layout;
    let opts = model.options;
    let n = lay.n;
    let var = |q: Option<usize>| q.map_or(0.0, |q| cov[(q, q)].max(0.0));
    let coil_uncertainty: Vec<CoilUncertainty> = (0..n)
        .map(|i| {
            let c = Matrix3::from_fn(|a, b| match (lay.coil_var[i][a], lay.coil_var[i][b]) {
                (Some(qa), Some(qb)) => cov[(qa, qb)],
                _ => 0.0,
            });
            CoilUncertainty::from_covariance(coil_name(i), c)
        })
        .collect();
    let offsets: Vec<FittedValue> = (0..n)
        .map(|i| FittedValue {
            value_m: state.offsets[i],
            sigma_m: var(Some(lay.offset[i])).sqrt(),
        })
        .collect();
    let drum_radii: Vec<FittedValue> = if lay.radius.iter().any(Option::is_some) {
        (0..n)
            .map(|i| FittedValue {
                value_m: state.radii[i],
                sigma_m: var(lay.radius[i]).sqrt(),
            })
            .collect()
    } else {
        Vec::new()
    };
    let winches: Vec<WinchModel> = (0..n)
        .map(|i| WinchModel {
            home_length_m: state.offsets[i],
            drum_radius_m: state.radii[i],
            ..model.winches[i]
        })
        .collect();
    let mut poses: Vec<PoseFit> = state
        .poses
        .iter()
        .map(|&position| PoseFit {
            position,
            residuals_mm: vec![0.0; n],
            rms_mm: 0.0,
        })
        .collect();
    let mut priors = Vec::new();
    let (mut ss, mut count, mut worst) = (0.0, 0usize, 0.0_f64);
    for (k, &row) in model.rows.iter().enumerate() {
        match row {
            Row::Length { pose, cable } => {
                let mm = r[k] * opts.length_sigma_m * 1000.0;
                poses[pose].residuals_mm[cable] = mm;
                ss += mm * mm;
                count += 1;
                worst = worst.max(mm.abs());
            }
            other => {
                let sigma = match other {
                    Row::Tape(t) => model.data.tape[t].sigma_m,
                    Row::Height(h) => model.data.heights[h].sigma_m,
                    Row::Known { pose, .. } => model.data.poses[pose].known_position.map_or(1.0, |p| p.sigma_m),
                    _ => opts.drum_radius_sigma_m.unwrap_or(1.0),
                };
                priors.push(PriorResidual {
                    what: model.row_name(other),
                    residual_mm: r[k] * sigma * 1000.0,
                    normalized: r[k],
                });
            }
        }
    }
    for p in &mut poses {
        p.rms_mm = (p.residuals_mm.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
    }
    let rms_mm = (ss / count.max(1) as f64).sqrt();
    let t = &opts.thresholds;
    let mut reasons = Vec::new();
    let mut worst_coil = 0.0_f64;
    for u in &coil_uncertainty {
        worst_coil = worst_coil.max(u.worst_95_m());
        if u.worst_95_m() > t.coil_95_m {
            reasons.push(format!(
                "coil {}: 95 % ellipsoid {:.1} mm > {:.1} mm",
                u.coil,
                u.worst_95_m() * 1000.0,
                t.coil_95_m * 1000.0
            ));
        }
    }
    let mut worst_offset = 0.0_f64;
    for (i, o) in offsets.iter().enumerate() {
        let w = INTERVAL_95 * o.sigma_m;
        worst_offset = worst_offset.max(w);
        if w > t.offset_95_m {
            reasons.push(format!(
                "offset {}: ±{:.1} mm (95 %) > {:.1} mm",
                coil_name(i),
                w * 1000.0,
                t.offset_95_m * 1000.0
            ));
        }
    }
    if rms_mm > t.rms_m * 1000.0 {
        reasons.push(format!(
            "RMS length residual {rms_mm:.2} mm > {:.1} mm",
            t.rms_m * 1000.0
        ));
    }
    if worst > t.pose_residual_m * 1000.0 {
        reasons.push(format!(
            "a pose misfits by {worst:.1} mm > {:.1} mm (slipped or slack cable? see the per-pose residuals)",
            t.pose_residual_m * 1000.0
        ));
    }
    let verdict = CalibrationVerdict {
        passed: reasons.is_empty(),
        worst_coil_95_mm: worst_coil * 1000.0,
        coil_95_threshold_mm: t.coil_95_m * 1000.0,
        worst_offset_95_mm: worst_offset * 1000.0,
        offset_95_threshold_mm: t.offset_95_m * 1000.0,
        rms_mm,
        rms_threshold_mm: t.rms_m * 1000.0,
        worst_residual_mm: worst,
        residual_threshold_mm: t.pose_residual_m * 1000.0,
        reasons,
    };
    CalibrationReport {
        frame: MIRROR_CONVENTION.into(),
        coils: state.coils.clone(),
        coil_uncertainty,
        offsets,
        drum_radii,
        winches,
        poses,
        priors,
        rms_mm,
        chi2_per_dof,
        iterations,
        verdict,
    }
}
