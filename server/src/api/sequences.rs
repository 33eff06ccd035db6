//! `/api/sequences/...`: programmed sequences, stored in the configuration; run, pause, resume, abort.

use super::body::Body;
use super::ApiError;
use crate::motion::{MotionService, Started};
use axum::extract::State;
use axum::Json;
use cablebot_app::wire::{Deleted, Sequence, SequenceNameRequest, SequenceRun};

pub async fn list(State(service): State<MotionService>) -> Json<Vec<Sequence>> {
    Json(service.sequences().list())
}

/// Saved to the configuration before the answer (replacing one of the same name).
pub async fn save(
    State(service): State<MotionService>,
    Body(request): Body<Sequence>,
) -> Result<Json<Sequence>, ApiError> {
    Ok(Json(service.sequences().save(request)?))
}

pub async fn delete(
    State(service): State<MotionService>,
    Body(request): Body<SequenceNameRequest>,
) -> Result<Json<Deleted>, ApiError> {
    service.sequences().delete(&request.name)?;
    Ok(Json(Deleted { deleted: request.name }))
}

pub async fn run(
    State(service): State<MotionService>,
    Body(request): Body<SequenceNameRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(service.sequences().run(&request.name)?))
}

pub async fn pause(State(service): State<MotionService>) -> Result<Json<SequenceRun>, ApiError> {
    Ok(Json(service.sequences().pause()?))
}

pub async fn resume(State(service): State<MotionService>) -> Result<Json<SequenceRun>, ApiError> {
    Ok(Json(service.sequences().resume()?))
}

pub async fn abort(State(service): State<MotionService>) -> Result<Json<SequenceRun>, ApiError> {
    Ok(Json(service.sequences().abort()?))
}
