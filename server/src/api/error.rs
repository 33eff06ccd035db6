//! The API's one error shape: `{error, field, reason}` with a 4xx (or 5xx) status.

use crate::motion::MotionError;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::Serialize;

#[derive(Debug, Serialize)]
pub struct ApiError {
    #[serde(skip)]
    pub status: StatusCode,
    /// A short code: `invalid`, `unreachable`, `busy`, `not_found`, `not_ready`, `drive`, `config`.
    pub error: &'static str,
    /// The request field at fault (`target[2]`, `coil`, `name`), if one is.
    pub field: Option<String>,
    /// What is wrong, in words, with the numbers.
    pub reason: String,
    /// For a refused target: which rule, which cable, the numbers.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refusal: Option<cablebot_shared::Refusal>,
    /// For `busy`: what is moving.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub moving: Option<String>,
}

impl ApiError {
    pub fn new(status: StatusCode, error: &'static str, field: Option<&str>, reason: impl Into<String>) -> Self {
        Self {
            status,
            error,
            field: field.map(str::to_string),
            reason: reason.into(),
            refusal: None,
            moving: None,
        }
    }

    pub fn bad_request(field: &str, reason: impl Into<String>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, "invalid", Some(field), reason)
    }
}

impl From<MotionError> for ApiError {
    fn from(error: MotionError) -> Self {
        let reason = error.to_string();
        match error {
            MotionError::Busy(busy) => ApiError {
                moving: Some(busy.moving),
                ..ApiError::new(StatusCode::CONFLICT, "busy", None, reason)
            },
            MotionError::Invalid { field, reason } => ApiError::bad_request(&field, reason),
            MotionError::Unreachable { field, refusal } => ApiError {
                reason: refusal.to_string(),
                refusal: Some(refusal),
                ..ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "unreachable", Some(&field), "")
            },
            MotionError::NotFound { field, reason } => {
                ApiError::new(StatusCode::NOT_FOUND, "not_found", Some(&field), reason)
            }
            MotionError::NotReady { field, reason } => ApiError::new(
                StatusCode::CONFLICT,
                "not_ready",
                Some(&field),
                format!("{field} {reason}"),
            ),
            MotionError::Unfit { field, reason } => {
                ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid", Some(&field), reason)
            }
            MotionError::Drive { coil, error } => ApiError::new(
                StatusCode::SERVICE_UNAVAILABLE,
                "drive",
                Some("coil"),
                format!("coil {coil}: {error}"),
            ),
            MotionError::Config(error) => {
                ApiError::new(StatusCode::INTERNAL_SERVER_ERROR, "config", None, error.to_string())
            }
        }
    }
}

impl From<cablebot_shared::GeometryError> for ApiError {
    fn from(error: cablebot_shared::GeometryError) -> Self {
        ApiError::new(
            StatusCode::UNPROCESSABLE_ENTITY,
            "invalid",
            Some(&api_field(geometry_field(&error))),
            error.to_string(),
        )
    }
}

/// The geometry names one cable's length or one tape distance in words (`length C`, `distance AB`); the API
/// names the request's field (`lengths[2]`, `distances.ab`).
fn api_field(field: &str) -> String {
    if let Some(&[letter]) = field.strip_prefix("length ").map(str::as_bytes) {
        if letter.is_ascii_uppercase() {
            return format!("lengths[{}]", letter - b'A');
        }
    }
    match field.strip_prefix("distance ") {
        Some(pair) if pair.len() == 2 && pair.bytes().all(|b| b.is_ascii_uppercase()) => {
            format!("distances.{}", pair.to_ascii_lowercase())
        }
        _ => field.to_string(),
    }
}

/// The input a geometry error is about, as the API names it.
fn geometry_field(error: &cablebot_shared::GeometryError) -> &str {
    use cablebot_shared::GeometryError as E;
    match error {
        E::NonFinite { field } | E::NonPositive { field, .. } | E::OutOfRange { field, .. } => field,
        E::WrongCount { what, .. } => what,
        E::TriangleInequality { face, .. } => face,
        E::DistanceBelowHeightDifference { pair, .. } => pair,
        E::CayleyMenger { .. } | E::DegenerateLayout { .. } => "distances",
        _ => "body",
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.status, Json(self)).into_response()
    }
}

#[cfg(test)]
mod tests {
    use super::api_field;

    #[test]
    fn a_cable_named_in_words_is_the_requests_lengths_entry() {
        assert_eq!(api_field("length A"), "lengths[0]");
        assert_eq!(api_field("length D"), "lengths[3]");
        assert_eq!(api_field("distances"), "distances");
        assert_eq!(api_field("length of AB"), "length of AB");
        assert_eq!(api_field("distance AB"), "distances.ab");
    }
}
