//! `GET /api/platform` (the hub's state for the page), `POST /api/platform/designate` (the teacher's),
//! `POST /api/platform/obstacle` and `POST /api/platform/record` (for whoever may drive), and
//! `GET /api/platform/record.csv` (the recording, for anyone).

use super::hub::Hub;
use crate::json::{ApiError, Body};
use crate::session::{Sessions, SEEN_WITHIN};
use axum::extract::{RawQuery, State};
use axum::http::header;
use axum::http::StatusCode;
use axum::response::IntoResponse;
use axum::{Extension, Json};
use cablebot_app::wire::{
    PlatformDesignateRequest, PlatformFrame, PlatformObstacleRequest, PlatformRecordRequest, PlatformState, Said,
};

/// `GET /api/platform?since_ms=…`: the samples after `since_ms` (server clock), else those of the last 5 s.
pub async fn state(State(hub): State<Hub>, RawQuery(query): RawQuery) -> Result<Json<PlatformState>, ApiError> {
    let since_ms = since_ms(query.as_deref()).map_err(|error| *error)?;
    Ok(Json(hub.snapshot(since_ms)))
}

fn since_ms(query: Option<&str>) -> Result<Option<f64>, Box<ApiError>> {
    let mut since = None;
    for pair in query.unwrap_or_default().split('&').filter(|pair| !pair.is_empty()) {
        let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
        if key != "since_ms" {
            return Err(Box::new(ApiError::bad_request(
                key,
                "is not a parameter of /api/platform (since_ms is)",
            )));
        }
        match value.parse::<f64>() {
            Ok(ms) if ms.is_finite() => since = Some(ms),
            _ => {
                return Err(Box::new(ApiError::bad_request(
                    "since_ms",
                    format!("{value:?} is not a number of milliseconds"),
                )))
            }
        }
    }
    Ok(since)
}

/// `POST /api/platform/designate {client}`: with a teacher PIN, the device that may be the platform phone
/// (`null`: none). A connected phone that is not it is disconnected.
pub async fn designate(
    State(hub): State<Hub>,
    Extension(sessions): Extension<Sessions>,
    Body(request): Body<PlatformDesignateRequest>,
) -> Result<Json<PlatformState>, ApiError> {
    if hub.service().handle().config().get().teacher_pin.is_none() {
        return Err(ApiError::new(StatusCode::CONFLICT, "demo", None, Said::Demo));
    }
    if let Some(id) = &request.client {
        let seen = sessions
            .client(id, None)
            .is_some_and(|client| client.last_seen_s < SEEN_WITHIN.as_secs_f64());
        if !seen {
            return Err(ApiError::new(
                StatusCode::NOT_FOUND,
                "not_found",
                Some("client"),
                Said::NoDevice {
                    client: id.clone(),
                    seen_s: SEEN_WITHIN.as_secs(),
                },
            ));
        }
    }
    tracing::info!(client = ?request.client, "platform phone designated");
    hub.designate(request.client);
    Ok(Json(hub.snapshot(None)))
}

/// `POST /api/platform/obstacle {on}`: the switch "stop the robot on a bump"; on is refused with no phone.
pub async fn obstacle(
    State(hub): State<Hub>,
    Body(request): Body<PlatformObstacleRequest>,
) -> Result<Json<PlatformState>, ApiError> {
    hub.set_obstacle_stop(request.on)
        .map_err(|said| ApiError::new(StatusCode::CONFLICT, "not_ready", Some("on"), said))?;
    Ok(Json(hub.snapshot(None)))
}

/// `POST /api/platform/record {on}`: starts a new recording of the phone on the platform (the last one
/// dropped; refused with no phone), or stops it.
pub async fn record(
    State(hub): State<Hub>,
    Body(request): Body<PlatformRecordRequest>,
) -> Result<Json<PlatformState>, ApiError> {
    hub.set_recording(request.on)
        .map_err(|said| ApiError::new(StatusCode::CONFLICT, "not_ready", Some("on"), said))?;
    let mut state = hub.snapshot(None);
    state.samples.clear();
    Ok(Json(state))
}

/// `GET /api/platform/record.csv`: the last recording (so far, if it runs), as a file to download; its name
/// says the axes of the measured columns.
pub async fn record_csv(State(hub): State<Hub>) -> impl IntoResponse {
    let (csv, frame) = hub.recording_csv();
    let name = match frame {
        PlatformFrame::Robot => "platform-robot-axes.csv",
        PlatformFrame::Phone => "platform-phone-axes.csv",
    };
    (
        [
            (header::CONTENT_TYPE, "text/csv; charset=utf-8".to_string()),
            (header::CONTENT_DISPOSITION, format!("attachment; filename=\"{name}\"")),
            (header::CACHE_CONTROL, "no-store".to_string()),
        ],
        csv,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn since_ms_is_a_finite_number_and_the_only_parameter() {
        assert_eq!(since_ms(None).ok(), Some(None));
        assert_eq!(since_ms(Some("since_ms=1520.5")).ok(), Some(Some(1520.5)));
        assert_eq!(
            since_ms(Some("since_ms=NaN")).err().and_then(|e| e.field),
            Some("since_ms".into())
        );
        assert_eq!(
            since_ms(Some("since=1")).err().and_then(|e| e.field),
            Some("since".into())
        );
    }
}
