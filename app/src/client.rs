//! Typed calls to the JSON API from the browser: the same request and answer types the server uses.

use crate::wire::ErrorBody;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// Why a call did not give its answer.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The server said no, with its reason (busy, refused, invalid input, drive fault).
    Refused(ErrorBody),
    /// The request did not get through, or the answer was not understood.
    Network(String),
}

/// `POST path` with a JSON body; the JSON answer, or why not.
pub async fn post<B: Serialize, A: DeserializeOwned>(path: &str, body: &B) -> Result<A, Failure> {
    #[cfg(feature = "hydrate")]
    {
        let request = gloo_net::http::Request::post(path)
            .json(body)
            .map_err(|error| Failure::Network(error.to_string()))?;
        answer(request.send().await).await
    }
    #[cfg(not(feature = "hydrate"))]
    {
        let _ = (path, serde_json::to_value(body));
        Err(Failure::Network("the API is called from the browser only".into()))
    }
}

/// `GET path`; the JSON answer, or why not.
pub async fn get<A: DeserializeOwned>(path: &str) -> Result<A, Failure> {
    #[cfg(feature = "hydrate")]
    {
        answer(gloo_net::http::Request::get(path).send().await).await
    }
    #[cfg(not(feature = "hydrate"))]
    {
        let _ = path;
        Err(Failure::Network("the API is called from the browser only".into()))
    }
}

#[cfg(feature = "hydrate")]
async fn answer<A: DeserializeOwned>(
    response: Result<gloo_net::http::Response, gloo_net::Error>,
) -> Result<A, Failure> {
    let response = response.map_err(|error| Failure::Network(error.to_string()))?;
    let text = response
        .text()
        .await
        .map_err(|error| Failure::Network(error.to_string()))?;
    if response.ok() {
        crate::json::parse(&text).map_err(Failure::Network)
    } else {
        match crate::json::parse::<ErrorBody>(&text) {
            Ok(body) => Err(Failure::Refused(body)),
            Err(_) => Err(Failure::Network(format!("HTTP {}", response.status()))),
        }
    }
}
