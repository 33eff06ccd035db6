//! The API's one error shape: `{error, field, reason}` with a 4xx (or 5xx) status.

use crate::motion::MotionError;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::Json;
use cablebot_app::wire::Said;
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
    /// `reason` as a code with its numbers: the page shows it in its own language.
    pub said: Said,
}

impl ApiError {
    /// The refusal; `reason` is `said` in English.
    pub fn new(status: StatusCode, error: &'static str, field: Option<&str>, said: impl Into<Said>) -> Self {
        let said = said.into();
        Self {
            status,
            error,
            field: field.map(str::to_string),
            reason: said.to_string(),
            refusal: None,
            moving: None,
            said,
        }
    }

    pub fn bad_request(field: &str, said: impl Into<Said>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, "invalid", Some(field), said)
    }
}

impl From<MotionError> for ApiError {
    fn from(error: MotionError) -> Self {
        match error {
            MotionError::Busy(busy) => ApiError {
                moving: Some(busy.moving.to_string()),
                ..ApiError::new(StatusCode::CONFLICT, "busy", None, Said::Busy { moving: busy.moving })
            },
            MotionError::Invalid { field, said } => ApiError::bad_request(&field, said),
            MotionError::Unreachable { field, refusal } => ApiError {
                // The geometry layer's own words, as before the codes (scripts may match them).
                reason: refusal.to_string(),
                refusal: Some(refusal.clone()),
                ..ApiError::new(
                    StatusCode::UNPROCESSABLE_ENTITY,
                    "unreachable",
                    Some(&field),
                    Said::Unreachable { refusal },
                )
            },
            MotionError::NotFound { field, said } => {
                ApiError::new(StatusCode::NOT_FOUND, "not_found", Some(&field), said)
            }
            MotionError::NotReady { field, said } => {
                ApiError::new(StatusCode::CONFLICT, "not_ready", Some(&field), said)
            }
            MotionError::Unfit { field, said } => {
                ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid", Some(&field), said)
            }
            MotionError::Drive { coil, error } => ApiError::new(
                StatusCode::SERVICE_UNAVAILABLE,
                "drive",
                Some("coil"),
                Said::CoilFault {
                    coil,
                    fault: crate::drive::fault_of(&error),
                },
            ),
            MotionError::Config(error) => {
                // A file that cannot be written (a full or read-only disk) can meet anyone's save on the page.
                let said = match &error {
                    crate::config::ConfigError::Write { path, reason } => Said::ConfigNotSaved {
                        path: path.clone(),
                        detail: reason.clone(),
                    },
                    other => other.to_string().into(),
                };
                ApiError {
                    reason: error.to_string(),
                    ..ApiError::new(StatusCode::INTERNAL_SERVER_ERROR, "config", None, said)
                }
            }
        }
    }
}

impl From<cablebot_shared::GeometryError> for ApiError {
    fn from(error: cablebot_shared::GeometryError) -> Self {
        let field = api_field(geometry_field(&error));
        ApiError {
            // The geometry layer's own words, as before the codes.
            reason: error.to_string(),
            ..ApiError::new(
                StatusCode::UNPROCESSABLE_ENTITY,
                "invalid",
                Some(&field),
                Said::Geometry { error },
            )
        }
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
