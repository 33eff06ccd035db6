//! The robot's sentences in the language a script asks for with `Accept-Language` (docs/API.md, "Errors"): a
//! refusal's `said` worded by the pages' own translations (`cablebot_app::said`), so a Python student reads the
//! same French or English as the page. [`layer`] adds `lang` and `sentence` to every refusal of `/api/`;
//! `POST /api/said` ([`word`]) words any `said` the server pushed (a `motion_stopped` event, a run's `ended`).

use super::Body;
use axum::body::to_bytes;
use axum::extract::Request;
use axum::http::header::{ACCEPT_LANGUAGE, CONTENT_LENGTH, CONTENT_TYPE, VARY};
use axum::http::{HeaderMap, HeaderValue};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use axum::Json;
use cablebot_app::i18n::Locale;
use cablebot_app::wire::Said;
use serde::Deserialize;
use serde_json::{json, Value};

/// An error body is a few hundred bytes; anything far larger is left as it is.
const MAX_ERROR_BODY: usize = 1024 * 1024;

/// The language an `Accept-Language` header prefers among the app's (French, English), by its `q` weights;
/// English when it names neither. `None` without the header: the answer stays as it always was.
pub fn asked(headers: &HeaderMap) -> Option<Locale> {
    let header = headers.get(ACCEPT_LANGUAGE)?.to_str().ok()?;
    let mut ranges: Vec<(f32, &str)> = header
        .split(',')
        .filter_map(|range| {
            let mut parts = range.split(';');
            let tag = parts.next()?.trim();
            let q = parts
                .filter_map(|p| p.trim().strip_prefix("q="))
                .find_map(|q| q.trim().parse::<f32>().ok())
                .unwrap_or(1.0);
            (!tag.is_empty() && q > 0.0).then_some((q, tag))
        })
        .collect();
    // A stable sort keeps the header's order between equal weights, as RFC 9110 asks.
    ranges.sort_by(|a, b| b.0.total_cmp(&a.0));
    let primary = |tag: &str| tag.split(['-', '_']).next().unwrap_or_default().to_ascii_lowercase();
    let chosen = ranges.iter().find_map(|(_, tag)| match primary(tag).as_str() {
        "fr" => Some(Locale::fr),
        "en" => Some(Locale::en),
        _ => None,
    });
    Some(chosen.unwrap_or(Locale::en))
}

/// The locale's tag as the answer names it.
fn tag(locale: Locale) -> &'static str {
    match locale {
        Locale::fr => "fr",
        Locale::en => "en",
    }
}

/// The middleware: a refusal (4xx, 5xx) of `/api/` whose JSON has a `said` gets `lang` and `sentence` when the
/// request asked for a language.
pub async fn layer(request: Request, next: Next) -> Response {
    let locale = request
        .uri()
        .path()
        .starts_with("/api/")
        .then(|| asked(request.headers()))
        .flatten();
    let response = next.run(request).await;
    let Some(locale) = locale else {
        return response;
    };
    let is_json = response
        .headers()
        .get(CONTENT_TYPE)
        .is_some_and(|value| value.as_bytes().starts_with(b"application/json"));
    if response.status().as_u16() < 400 || !is_json {
        return response;
    }
    let (mut parts, body) = response.into_parts();
    parts.headers.append(VARY, HeaderValue::from_static("accept-language"));
    let Ok(bytes) = to_bytes(body, MAX_ERROR_BODY).await else {
        // Unreadable: the body is gone, so say that much rather than send half of it.
        parts.headers.remove(CONTENT_LENGTH);
        return (
            parts,
            Json(json!({"error": "internal", "reason": "the answer could not be read"})),
        )
            .into_response();
    };
    let worded = serde_json::from_slice::<Value>(&bytes).ok().and_then(|mut value| {
        let said: Said = serde_json::from_value(value.get("said")?.clone()).ok()?;
        let object = value.as_object_mut()?;
        object.insert("lang".into(), tag(locale).into());
        object.insert("sentence".into(), cablebot_app::said::said(locale, &said).into());
        serde_json::to_vec(&value).ok()
    });
    parts.headers.remove(CONTENT_LENGTH);
    let body = worded.unwrap_or_else(|| bytes.to_vec());
    Response::from_parts(parts, axum::body::Body::from(body))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToWord {
    said: Said,
}

/// `POST /api/said`: `{"said": {...}}` worded in the `Accept-Language`'s language (English without it), as
/// `{"lang": "fr", "sentence": "…"}`. Open to everyone, like the geometry: it reads and changes nothing.
pub async fn word(headers: HeaderMap, Body(ToWord { said }): Body<ToWord>) -> Json<Value> {
    let locale = asked(&headers).unwrap_or(Locale::en);
    Json(json!({"lang": tag(locale), "sentence": cablebot_app::said::said(locale, &said)}))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn asked_for(header: &str) -> Option<Locale> {
        let mut headers = HeaderMap::new();
        headers.insert(ACCEPT_LANGUAGE, HeaderValue::from_str(header).unwrap());
        asked(&headers)
    }

    #[test]
    fn the_weights_choose_between_french_and_english() {
        assert_eq!(asked(&HeaderMap::new()), None);
        assert_eq!(asked_for("fr"), Some(Locale::fr));
        assert_eq!(asked_for("fr-CA,fr;q=0.9,en;q=0.8"), Some(Locale::fr));
        assert_eq!(asked_for("en-GB;q=0.5, fr_FR;q=0.7"), Some(Locale::fr));
        assert_eq!(asked_for("de, en;q=0.3, fr;q=0.2"), Some(Locale::en));
        assert_eq!(asked_for("fr;q=0, en"), Some(Locale::en));
        assert_eq!(asked_for("de"), Some(Locale::en));
    }
}
