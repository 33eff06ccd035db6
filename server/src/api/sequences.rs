//! `/api/sequences/...`: gone. The sequences became programs (one store, one runner): every route of the old
//! family, whatever its method, answers `410 Gone` with the API's error body naming `/api/programs`, worded in
//! the language the request asks for like every refusal — so a script written for an older version says what
//! to use instead of failing with a bare `404`. docs/API.md ("Sequences: gone") says why they stay.

use super::ApiError;
use axum::http::StatusCode;
use cablebot_app::wire::Said;

/// Where the sequences went.
pub const PROGRAMS: &str = "/api/programs";

pub async fn gone() -> ApiError {
    ApiError::new(
        StatusCode::GONE,
        "gone",
        None,
        Said::SequencesGone {
            programs: PROGRAMS.into(),
        },
    )
}
