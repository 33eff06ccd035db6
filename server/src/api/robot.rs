//! The robot's geometry and limits, so the browser can preview moves with the same `shared` code.

use super::body::Body;
use super::ApiError;
use crate::config::Language;
use crate::motion::MotionService;
use axum::extract::State;
use axum::Json;
use cablebot_app::wire::{CoilsRequest, DrumRequest, RobotInfo};

pub async fn info(State(service): State<MotionService>) -> Json<RobotInfo> {
    Json(robot_info(&service))
}

/// `POST /api/robot/coils`: new coil coordinates, saved before the answer (the new geometry).
pub async fn set_coils(
    State(service): State<MotionService>,
    Body(request): Body<CoilsRequest>,
) -> Result<Json<RobotInfo>, ApiError> {
    service.coordinates().set(&request.coils).await?;
    Ok(Json(robot_info(&service)))
}

/// `POST /api/robot/drum`: the drum radius of every winch, saved before the answer (the new geometry).
pub async fn set_drum(
    State(service): State<MotionService>,
    Body(request): Body<DrumRequest>,
) -> Result<Json<RobotInfo>, ApiError> {
    service.drum().set_radius(request.drum_radius_m).await?;
    Ok(Json(robot_info(&service)))
}

pub fn robot_info(service: &MotionService) -> RobotInfo {
    let config = service.handle().config().get();
    RobotInfo {
        robot: config.robot,
        motion: config.motion,
        language: match config.language {
            Language::En => "en",
            Language::Fr => "fr",
        }
        .to_string(),
    }
}
