//! Geometry on demand, for previews and student scripts: no motion, no lock.

use super::body::Body;
use super::ApiError;
use crate::motion::MotionService;
use axum::extract::State;
use axum::http::StatusCode;
use axum::Json;
use cablebot_app::wire::{
    ForwardAnswer, ForwardRequest, InverseAnswer, InverseRequest, TrilaterateAnswer, TrilaterateRequest,
    TrilaterationReport, TrilaterationReportRequest,
};
use cablebot_shared::{
    trilaterate as solve_plain, trilaterate_with_heights, trilateration_report, RobotDesign, TrilaterationOptions,
    Vec3, DEFAULT_TAPE_ERROR_M,
};

/// Largest tape error a report is computed for (m): beyond it the first-order sensitivities mean nothing.
const MAX_TAPE_ERROR_M: f64 = 0.5;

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
    let design = service.handle().design();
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

pub async fn forward(
    State(service): State<MotionService>,
    Body(request): Body<ForwardRequest>,
) -> Result<Json<ForwardAnswer>, ApiError> {
    let design = service.handle().design();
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

/// The trilateration with how much to trust it: per-coil sensitivity to the tape error, the coplanarity
/// warning and the mirror convention (`POST /api/trilaterate/report`).
pub async fn trilateration_report_route(
    Body(request): Body<TrilaterationReportRequest>,
) -> Result<Json<TrilaterationReport>, ApiError> {
    let tape_error = request.tape_error_m.unwrap_or(DEFAULT_TAPE_ERROR_M);
    if !tape_error.is_finite() || tape_error <= 0.0 || tape_error > MAX_TAPE_ERROR_M {
        return Err(ApiError::bad_request(
            "tape_error_m",
            format!("{tape_error} m is not a tape error between 0 and {MAX_TAPE_ERROR_M} m"),
        ));
    }
    if request.heights.len() != 4 {
        return Err(ApiError::bad_request(
            "heights",
            format!(
                "has {} entries; one height per coil (A, B, C, D) is needed",
                request.heights.len()
            ),
        ));
    }
    if let Some(i) = request.heights.iter().position(|h| !h.is_finite()) {
        return Err(ApiError::bad_request(
            &format!("heights[{i}]"),
            "is not a finite number of metres",
        ));
    }
    let d = request.distances.to_pairs();
    trilateration_report(&d, &request.heights, tape_error)
        .map(Json)
        .map_err(|error| {
            let mut api = ApiError::from(error);
            api.status = StatusCode::UNPROCESSABLE_ENTITY;
            if let Some(field) = &api.field {
                if field.contains("height") {
                    api.field = Some("heights".into());
                } else if field.contains("tape") {
                    api.field = Some("tape_error_m".into());
                }
            }
            api
        })
}
