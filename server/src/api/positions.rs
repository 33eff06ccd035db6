//! Saved positions: list, save the current one, delete, go.

use super::body::Body;
use super::ApiError;
use crate::config::SavedPosition;
use crate::motion::{MotionService, Started};
use axum::extract::State;
use axum::Json;
use cablebot_app::wire::{Deleted, NameRequest};

pub async fn list(State(service): State<MotionService>) -> Json<Vec<SavedPosition>> {
    Json(service.moves().positions())
}

pub async fn save(
    State(service): State<MotionService>,
    Body(request): Body<NameRequest>,
) -> Result<Json<SavedPosition>, ApiError> {
    Ok(Json(service.moves().save_position(&request.name)?))
}

pub async fn delete(
    State(service): State<MotionService>,
    Body(request): Body<NameRequest>,
) -> Result<Json<Deleted>, ApiError> {
    service.moves().delete_position(&request.name)?;
    Ok(Json(Deleted { deleted: request.name }))
}

pub async fn go(
    State(service): State<MotionService>,
    Body(request): Body<NameRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(service.moves().go_to_saved(&request.name).await?))
}
