//! Motion endpoints: each answers at once with the accepted motion, or with why not.

use super::body::Body;
use super::form;
use super::ApiError;
use crate::motion::{MotionService, RobotState, Started};
use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use axum::Json;
use cablebot_app::wire::{
    CoilRequest, CoilRunRequest, CoilStepRequest, Heartbeat, JogHoldRequest, JogRequest, MoveRequest, Released,
    RestoreRequest, Restored, RunDirection, Said, StopFailure, Stopped, Zeroed,
};

pub async fn state(State(service): State<MotionService>) -> Json<RobotState> {
    Json(service.handle().state())
}

pub async fn move_to(
    State(service): State<MotionService>,
    Body(request): Body<MoveRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(service.moves().move_to(request.target, request.relative).await?))
}

pub async fn jog(
    State(service): State<MotionService>,
    Body(request): Body<JogRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(
        service
            .moves()
            .jog(&request.axis.to_ascii_lowercase(), request.delta)
            .await?,
    ))
}

/// `POST /api/jog/hold`: moves until released, until heartbeats stop, or to the workspace boundary.
pub async fn jog_hold(
    State(service): State<MotionService>,
    Body(request): Body<JogHoldRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(service.hold().start(&request.axis, request.direction).await?))
}

/// `POST /api/jog/heartbeat`: the button is still held.
pub async fn jog_heartbeat(State(service): State<MotionService>) -> Result<Json<Heartbeat>, ApiError> {
    let motion = service.hold().heartbeat()?;
    Ok(Json(Heartbeat { holding: true, motion }))
}

/// `POST /api/jog/release`: brake smoothly; always accepted (releasing is stopping).
pub async fn jog_release(State(service): State<MotionService>) -> Json<Released> {
    Json(Released {
        released: service.hold().release(),
    })
}

pub async fn step_coil(
    State(service): State<MotionService>,
    Body(request): Body<CoilStepRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(service.coil_moves().step(&request.coil, request.turns).await?))
}

pub async fn run_coil(
    State(service): State<MotionService>,
    Body(request): Body<CoilRunRequest>,
) -> Result<Json<Started>, ApiError> {
    Ok(Json(
        service
            .coil_moves()
            .run(&request.coil, request.direction == RunDirection::Wind)
            .await?,
    ))
}

pub async fn zero_coil(
    State(service): State<MotionService>,
    Body(request): Body<CoilRequest>,
) -> Result<Json<Zeroed>, ApiError> {
    service.coil_moves().zero(&request.coil).await?;
    Ok(Json(Zeroed {
        coil: request.coil.to_ascii_uppercase(),
        status: "zeroed".to_string(),
    }))
}

/// Gives the coils that lost their zero their last known lengths.
pub async fn restore(
    State(service): State<MotionService>,
    Body(_request): Body<RestoreRequest>,
) -> Result<Json<Restored>, ApiError> {
    let (restored, lengths) = service.coil_moves().restore_lengths().await?;
    Ok(Json(Restored { restored, lengths }))
}

/// Always accepted, whatever the body says: stopping must never fail on a detail.
/// Stops at once. A script gets what was stopped; the STOP button's plain form (before the bundle runs) is sent
/// back to its page, which then shows the stopped robot (and, in its address, the coils it did not reach).
pub async fn stop(State(service): State<MotionService>, headers: HeaderMap) -> Response {
    let failures = service.handle().stop().await;
    if form::is_form(&headers) {
        // The page the browser goes back to shows the robot at rest, not the braking still under way.
        form::until_at_rest(service.handle().watch_state()).await;
        if failures.is_empty() {
            return form::back_to_page(&headers).into_response();
        }
        let coils: Vec<Said> = failures
            .iter()
            .map(|(coil, error)| Said::CoilFault {
                coil: coil.clone(),
                fault: crate::drive::fault_of(error),
            })
            .collect();
        return form::back_to_page_saying(&headers, &coils).into_response();
    }
    Json(Stopped {
        stopped: true,
        failures: failures
            .into_iter()
            .map(|(coil, error)| StopFailure {
                coil,
                reason: error.to_string(),
                said: Said::Fault {
                    fault: crate::drive::fault_of(&error),
                },
            })
            .collect(),
    })
    .into_response()
}
