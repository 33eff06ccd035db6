//! A JSON body extractor whose errors name the field that was wrong (`target[1]: invalid type …`).

use super::ApiError;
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
            let path = error.path().to_string();
            let field = if path == "." { "body".to_string() } else { path };
            ApiError::bad_request(&field, clean_reason(&error.inner().to_string()))
        })?;
        deserializer
            .end()
            .map_err(|error| ApiError::bad_request("body", format!("has extra data after the JSON value: {error}")))?;
        Ok(Body(value))
    }
}

/// serde's messages end with "at line 1 column 12", which says nothing to a student; keep the rest.
fn clean_reason(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(cut) => message[..cut].to_string(),
        None => message.to_string(),
    }
}
