//! Geometry on demand, for previews and student scripts: no motion, no lock.

use super::body::Body;
use super::ApiError;
use crate::motion::MotionService;
use axum::extract::State;
use axum::http::StatusCode;
use axum::Json;
use cablebot_shared::{
    trilaterate as solve_plain, trilaterate_with_heights, RobotDesign, TetraDistances, TrilaterationOptions, Vec3,
};
use serde::{Deserialize, Serialize};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InverseRequest {
    point: [f64; 3],
}

#[derive(Serialize)]
pub struct InverseAnswer {
    /// Cable lengths lᵢ = |p − aᵢ|, metres.
    lengths: Vec<f64>,
    /// Motor positions in counts, ρᵢ = (lᵢ − l₀)/(2πr)·N.
    steps: Vec<i64>,
    reachable: bool,
    /// Why not, when not reachable.
    reason: Option<String>,
    refusal: Option<cablebot_shared::Refusal>,
}

pub async fn inverse(
    State(service): State<MotionService>,
    Body(request): Body<InverseRequest>,
) -> Result<Json<InverseAnswer>, ApiError> {
    let [x, y, z] = request.point;
    for (i, value) in request.point.iter().enumerate() {
        if !value.is_finite() {
            return Err(ApiError::bad_request(&format!("point[{i}]"), "is not a finite number"));
        }
    }
    let design = service.design();
    let p = Vec3::new(x, y, z);
    let lengths = design.inverse(&p)?;
    let steps = design.motor_orders(&lengths)?;
    let check = design.check(&p);
    Ok(Json(InverseAnswer {
        lengths: lengths.to_vec(),
        steps: steps.to_vec(),
        reachable: check.is_ok(),
        reason: check.as_ref().err().map(ToString::to_string),
        refusal: check.err(),
    }))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForwardRequest {
    lengths: Vec<f64>,
}

#[derive(Serialize)]
pub struct ForwardAnswer {
    position: [f64; 3],
    residual_mm: f64,
    /// σ_min of the Jacobian: 1 mm of length error moves the platform by up to ≈ 1/σ_min mm.
    sigma_min: f64,
    /// Cables that hang slack at the physically right position (the lowest point all cables allow).
    slack: Vec<String>,
}

pub async fn forward(
    State(service): State<MotionService>,
    Body(request): Body<ForwardRequest>,
) -> Result<Json<ForwardAnswer>, ApiError> {
    let design = service.design();
    let solution = design.forward(&request.lengths)?;
    let slack = design
        .forward_slack_aware(&request.lengths)
        .map(|s| s.slack_cables().chars().map(String::from).collect())
        .unwrap_or_default();
    let p = solution.position;
    Ok(Json(ForwardAnswer {
        position: [p.x, p.y, p.z],
        residual_mm: solution.residual_mm,
        sigma_min: solution.sigma_min,
        slack,
    }))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrilaterateRequest {
    distances: TetraDistances,
    /// Heights of A, B, C, D above the floor (m): recommended, they make the answer robust.
    heights: Option<Vec<f64>>,
}

#[derive(Serialize)]
pub struct TrilaterateAnswer {
    coils: Vec<[f64; 3]>,
    /// measured − fitted per distance, AB AC AD BC BD CD, millimetres.
    residuals_mm: Vec<f64>,
    pairs: Vec<String>,
}

pub async fn trilaterate(Body(request): Body<TrilaterateRequest>) -> Result<Json<TrilaterateAnswer>, ApiError> {
    let d = &request.distances;
    let solution = match &request.heights {
        Some(heights) => trilaterate_with_heights(&[d.ab, d.ac, d.ad, d.bc, d.bd, d.cd], heights),
        None => solve_plain(d, &TrilaterationOptions::default()),
    }
    .map_err(|error| {
        let mut api = ApiError::from(error);
        api.status = StatusCode::UNPROCESSABLE_ENTITY;
        api
    })?;
    Ok(Json(TrilaterateAnswer {
        coils: solution.coils.iter().map(|c| [c.x, c.y, c.z]).collect(),
        residuals_mm: solution.residuals.iter().map(|r| r.residual_m * 1000.0).collect(),
        pairs: solution.residuals.iter().map(|r| r.pair.clone()).collect(),
    }))
}
