//! A JSON body extractor whose errors name the field that was wrong (`target[1]: invalid type …`).

use super::error::ApiError;
use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use serde::de::DeserializeOwned;

/// Largest accepted body: every request of this API fits in a few hundred bytes.
const MAX_BODY: usize = 64 * 1024;

pub struct Body<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for Body<T> {
    type Rejection = ApiError;

    async fn from_request(request: Request, state: &S) -> Result<Self, Self::Rejection> {
        let bytes = Bytes::from_request(request, state)
            .await
            .map_err(|error| ApiError::bad_request("body", format!("cannot be read: {error}")))?;
        if bytes.len() > MAX_BODY {
            return Err(ApiError::bad_request(
                "body",
                format!("is larger than {MAX_BODY} bytes"),
            ));
        }
        // An empty body means "no fields", so `curl -X POST .../api/stop` works without `-d '{}'`.
        let bytes: &[u8] = if bytes.iter().all(u8::is_ascii_whitespace) {
            b"{}"
        } else {
            &bytes
        };
        let mut deserializer = serde_json::Deserializer::from_slice(bytes);
        let value = serde_path_to_error::deserialize(&mut deserializer).map_err(|error| {
            let reason = clean_reason(&error.inner().to_string());
            ApiError::bad_request(&field_of(&error.path().to_string(), &reason), reason)
        })?;
        deserializer
            .end()
            .map_err(|error| ApiError::bad_request("body", format!("has extra data after the JSON value: {error}")))?;
        Ok(Body(value))
    }
}

/// The field an error is about: serde's path, and for a missing field the field itself (serde stops at the
/// object that lacks it: `missing field `seconds`` at `steps[0]` is `steps[0].seconds`).
fn field_of(path: &str, reason: &str) -> String {
    let missing = reason
        .strip_prefix("missing field `")
        .and_then(|rest| rest.split('`').next());
    match (path, missing) {
        // "?": the body ended before any field (`{`).
        ("." | "?", Some(name)) => name.to_string(),
        ("." | "?", None) => "body".to_string(),
        (path, Some(name)) => format!("{path}.{name}"),
        (path, None) => path.to_string(),
    }
}

/// serde's messages end with "at line 1 column 12", which says nothing to a student; keep the rest.
fn clean_reason(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(cut) => message[..cut].to_string(),
        None => message.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::field_of;

    #[test]
    fn a_missing_field_is_named_with_its_path() {
        assert_eq!(field_of(".", "missing field `target`"), "target");
        assert_eq!(field_of("steps[0]", "missing field `seconds`"), "steps[0].seconds");
        assert_eq!(
            field_of("target[1]", "invalid type: string \"x\", expected f64"),
            "target[1]"
        );
        assert_eq!(field_of(".", "expected value"), "body");
        assert_eq!(field_of("?", "EOF while parsing an object"), "body");
    }
}
