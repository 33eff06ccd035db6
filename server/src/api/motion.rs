//! Motion endpoints: each answers at once with the accepted motion, or with why not.

use super::body::Body;
use super::ApiError;
use crate::motion::{MotionService, RobotState, Started};
use axum::extract::State;
use axum::Json;
use serde::{Deserialize, Serialize};

pub async fn state(State(service): State<MotionService>) -> Json<RobotState> {
    Json(service.state())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoveRequest {
    target: [f64; 3],
    #[serde(default)]
    relative: bool,
}

pub async fn move_to(
    State(service): State<MotionService>,
    Body(request): Body<MoveRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(service.move_to(request.target, request.relative).await?))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JogRequest {
    axis: String,
    /// Metres; the UI's default step is 5 cm.
    #[serde(default = "default_jog")]
    delta: f64,
}

fn default_jog() -> f64 {
    0.05
}

pub async fn jog(
    State(service): State<MotionService>,
    Body(request): Body<JogRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(
        service.jog(&request.axis.to_ascii_lowercase(), request.delta).await?,
    ))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilStepRequest {
    coil: String,
    /// Drum turns; positive winds (shorter cable), negative unwinds. A half-turn by default.
    #[serde(default = "default_turns")]
    turns: f64,
}

fn default_turns() -> f64 {
    0.5
}

pub async fn step_coil(
    State(service): State<MotionService>,
    Body(request): Body<CoilStepRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(service.step_coil(&request.coil, request.turns).await?))
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    Wind,
    Unwind,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilRunRequest {
    coil: String,
    direction: Direction,
}

pub async fn run_coil(
    State(service): State<MotionService>,
    Body(request): Body<CoilRunRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(
        service
            .run_coil(&request.coil, matches!(request.direction, Direction::Wind))
            .await?,
    ))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilRequest {
    coil: String,
}

#[derive(Serialize)]
pub struct Zeroed {
    coil: String,
    status: &'static str,
}

pub async fn zero_coil(
    State(service): State<MotionService>,
    Body(request): Body<CoilRequest>,
) -> Result<Json<Zeroed>, ApiError> {
    service.zero_coil(&request.coil).await?;
    Ok(Json(Zeroed {
        coil: request.coil.to_ascii_uppercase(),
        status: "zeroed",
    }))
}

#[derive(Serialize)]
pub struct Stopped {
    stopped: bool,
    /// Coils that could not be told (not detected, …); the others stopped.
    failures: Vec<StopFailure>,
}

#[derive(Serialize)]
pub struct StopFailure {
    coil: String,
    reason: String,
}

/// Always accepted, whatever the body says: stopping must never fail on a detail.
pub async fn stop(State(service): State<MotionService>) -> Json<Stopped> {
    let failures = service.stop().await;
    Json(Stopped {
        stopped: true,
        failures: failures
            .into_iter()
            .map(|(coil, error)| StopFailure {
                coil,
                reason: error.to_string(),
            })
            .collect(),
    })
}
