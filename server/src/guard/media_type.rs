//! JSON means JSON: a request that carries a body must say `Content-Type: application/json`. A browser
//! sends a cross-origin request without asking first (a preflight) only with a form's media types
//! (`text/plain`, `application/x-www-form-urlencoded`, `multipart/form-data`), so refusing them leaves another
//! site no way to deliver a body. A request without a body (`curl -X POST …/api/stop`, the STOP form's empty
//! post) needs no media type.

use axum::extract::Request;
use axum::http::header::{CONTENT_LENGTH, CONTENT_TYPE, TRANSFER_ENCODING};
use axum::http::{HeaderMap, Method};

/// Why `request`'s body is refused, if it is.
pub fn refusal(request: &Request) -> Option<String> {
    if matches!(*request.method(), Method::GET | Method::HEAD | Method::OPTIONS) || !carries_body(request.headers()) {
        return None;
    }
    let said = request
        .headers()
        .get(CONTENT_TYPE)
        .map(|value| String::from_utf8_lossy(value.as_bytes()).into_owned());
    match said {
        Some(value) if is_json(&value) => None,
        Some(value) => Some(format!(
            "the body must be JSON, sent with the header Content-Type: application/json (this request said \
             {value:?}); with curl: -H 'Content-Type: application/json', or --json"
        )),
        None => Some(
            "the body must be JSON, sent with the header Content-Type: application/json (this request sent \
             none); with curl: -H 'Content-Type: application/json', or --json"
                .to_string(),
        ),
    }
}

/// Whether the request has a body: a length above zero, or one sent in chunks.
fn carries_body(headers: &HeaderMap) -> bool {
    let length = headers
        .get(CONTENT_LENGTH)
        .and_then(|value| value.to_str().ok())
        .and_then(|value| value.trim().parse::<u64>().ok());
    length.is_some_and(|length| length > 0) || headers.contains_key(TRANSFER_ENCODING)
}

/// `application/json`, in any case, with or without parameters (`; charset=utf-8`).
fn is_json(content_type: &str) -> bool {
    content_type
        .split(';')
        .next()
        .is_some_and(|essence| essence.trim().eq_ignore_ascii_case("application/json"))
}

#[cfg(test)]
mod tests {
    use super::is_json;

    #[test]
    fn only_application_json_is_json() {
        assert!(is_json("application/json"));
        assert!(is_json("Application/JSON; charset=utf-8"));
        for other in [
            "text/plain",
            "application/jsonp",
            "text/json",
            "application/x-www-form-urlencoded",
            "",
        ] {
            assert!(!is_json(other), "{other}");
        }
    }
}
