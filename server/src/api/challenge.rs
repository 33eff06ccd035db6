//! `/api/challenge/...`: the Pythagoras challenge's start, stop, success judged by the teacher, back to the
//! start, results and class summary (kept for the server's session).

use super::body::Body;
use super::ApiError;
use crate::motion::{results_csv, MotionService};
use axum::extract::State;
use axum::http::header::{CONTENT_DISPOSITION, CONTENT_TYPE};
use axum::response::IntoResponse;
use axum::Json;
use cablebot_app::wire::{ChallengeResult, ChallengeStartRequest, ChallengeState, ModeSummary, Started};

pub async fn start(
    State(service): State<MotionService>,
    Body(request): Body<ChallengeStartRequest>,
) -> Result<Json<ChallengeState>, ApiError> {
    Ok(Json(service.challenge().start(request)?))
}

pub async fn stop(State(service): State<MotionService>) -> Result<Json<ChallengeResult>, ApiError> {
    Ok(Json(service.challenge().stop()?))
}

pub async fn success(State(service): State<MotionService>) -> Result<Json<ChallengeResult>, ApiError> {
    Ok(Json(service.challenge().judge_success()?))
}

pub async fn back_to_start(State(service): State<MotionService>) -> Result<Json<Started>, ApiError> {
    Ok(Json(service.challenge().back_to_start().await?))
}

pub async fn summary(State(service): State<MotionService>) -> Json<[ModeSummary; 2]> {
    Json(ModeSummary::both(&service.challenge().results()))
}

pub async fn results(State(service): State<MotionService>) -> Json<Vec<ChallengeResult>> {
    Json(service.challenge().results())
}

pub async fn results_as_csv(State(service): State<MotionService>) -> impl IntoResponse {
    (
        [
            (CONTENT_TYPE, "text/csv; charset=utf-8"),
            (CONTENT_DISPOSITION, "attachment; filename=\"challenge-results.csv\""),
        ],
        results_csv(&service.challenge().results()),
    )
}
