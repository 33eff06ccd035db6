//! The guard's answers: the API's `{error, field, reason}` for commands, and for a page asked under a name the
//! robot does not answer to, a short page in English and French that says why and what to do.

use crate::json::ApiError;
use axum::http::header::CONTENT_TYPE;
use axum::http::{HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};

pub fn cross_site(reason: String) -> Response {
    ApiError::new(StatusCode::FORBIDDEN, "cross_site", Some("origin"), reason).into_response()
}

pub fn not_json(reason: String) -> Response {
    ApiError::new(
        StatusCode::UNSUPPORTED_MEDIA_TYPE,
        "unsupported_media_type",
        Some("content-type"),
        reason,
    )
    .into_response()
}

/// `421 Misdirected Request`: the robot does not answer to the name `host`. JSON under `/api/`, a page
/// elsewhere.
pub fn unknown_host(path: &str, host: &str) -> Response {
    let status = StatusCode::MISDIRECTED_REQUEST;
    if path.starts_with("/api/") {
        let reason = format!(
            "this robot does not answer to the name {host:?} (Host): use its address, localhost, its host name, \
             or add the name to allowed_hosts in the configuration. A name the robot does not know may be a \
             DNS rebinding attack: a page of another site reaching the robot under a name of its own"
        );
        return ApiError::new(status, "unknown_host", Some("host"), reason).into_response();
    }
    let host = escape(host);
    let page = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>cablebot: unknown name</title></head><body>\n\
         <h1>This robot does not answer to the name “{host}”</h1>\n\
         <p>Open it by its address (for example http://192.168.1.20:8080), as localhost or by its host name. \
         A teacher who wants this name adds it to <code>allowed_hosts</code> in the robot's configuration.</p>\n\
         <p>Why: a page of another website could otherwise reach the robot through your browser under a name \
         of its own (DNS rebinding) and move it.</p>\n\
         <h1 lang=\"fr\">Ce robot ne répond pas au nom « {host} »</h1>\n\
         <p lang=\"fr\">Ouvrez-le par son adresse (par exemple http://192.168.1.20:8080), par localhost ou par \
         son nom de machine. Pour utiliser ce nom, l'enseignant l'ajoute à <code>allowed_hosts</code> dans la \
         configuration du robot.</p>\n\
         <p lang=\"fr\">Pourquoi : une page d'un autre site pourrait sinon atteindre le robot par votre \
         navigateur sous un nom à elle (DNS rebinding) et le faire bouger.</p>\n</body></html>\n"
    );
    let mut response = (status, page).into_response();
    response
        .headers_mut()
        .insert(CONTENT_TYPE, HeaderValue::from_static("text/html; charset=utf-8"));
    response
}

fn escape(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '<' => "&lt;".to_string(),
            '>' => "&gt;".to_string(),
            '&' => "&amp;".to_string(),
            '"' => "&quot;".to_string(),
            '\'' => "&#39;".to_string(),
            c => c.to_string(),
        })
        .collect()
}
