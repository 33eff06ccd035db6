//! The self-calibration session (`/api/calibration/...`): propose poses, record them, set the priors, fit,
//! apply (under the motion lock), undo, clear. The work is in `motion/calibration.rs`.

use super::body::Body;
use super::{robot_info, ApiError};
use crate::motion::MotionService;
use axum::extract::State;
use axum::Json;
use cablebot_app::wire::{
    Applied, CalibrationSession, Cleared, FitRequest, Priors, PriorsRequest, ProposeRequest, Proposed, RecordRequest,
    RecordedPose,
};
use cablebot_shared::CalibrationReport;

pub async fn session(State(service): State<MotionService>) -> Json<CalibrationSession> {
    Json(service.calibration().summary())
}

pub async fn propose(
    State(service): State<MotionService>,
    Body(request): Body<ProposeRequest>,
) -> Result<Json<Proposed>, ApiError> {
    let poses = service.calibration().propose_poses(request.count, request.min_sigma)?;
    Ok(Json(Proposed { poses }))
}

pub async fn record(
    State(service): State<MotionService>,
    Body(request): Body<RecordRequest>,
) -> Result<Json<RecordedPose>, ApiError> {
    Ok(Json(service.calibration().record_pose(&request)?))
}

pub async fn priors(
    State(service): State<MotionService>,
    Body(request): Body<PriorsRequest>,
) -> Result<Json<Priors>, ApiError> {
    Ok(Json(service.calibration().set_priors(&request)?))
}

pub async fn fit(
    State(service): State<MotionService>,
    Body(request): Body<FitRequest>,
) -> Result<Json<CalibrationReport>, ApiError> {
    // The fit takes tens of milliseconds for many poses: off the async workers.
    let worker = service.clone();
    let report = tokio::task::spawn_blocking(move || worker.calibration().fit(&request))
        .await
        .map_err(|error| {
            ApiError::new(
                axum::http::StatusCode::INTERNAL_SERVER_ERROR,
                "config",
                None,
                format!("the fit failed: {error}"),
            )
        })??;
    Ok(Json(report))
}

pub async fn apply(State(service): State<MotionService>) -> Result<Json<Applied>, ApiError> {
    let unreachable = service.calibration().apply()?;
    Ok(Json(applied(&service, unreachable)))
}

pub async fn undo(State(service): State<MotionService>) -> Result<Json<Applied>, ApiError> {
    let unreachable = service.calibration().undo()?;
    Ok(Json(applied(&service, unreachable)))
}

pub async fn clear(State(service): State<MotionService>) -> Json<Cleared> {
    service.calibration().clear();
    Json(Cleared { cleared: true })
}

fn applied(service: &MotionService, unreachable: Vec<cablebot_app::wire::UnreachablePosition>) -> Applied {
    Applied {
        robot: robot_info(service),
        unreachable,
        history: service.handle().config().get().calibration_history.len(),
    }
}
