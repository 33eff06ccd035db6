//! Typed calls to the JSON API from the browser: the same request and answer types the server uses.

use crate::wire::{ErrorBody, Said};
use serde::de::DeserializeOwned;
use serde::Serialize;

/// Why a call did not give its answer.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The server said no, with its reason (busy, refused, invalid input, drive fault).
    Refused(Box<ErrorBody>),
    /// The request did not get through, or the answer was not understood.
    Network(NetworkFailure),
}

/// Why no answer came back that the page understands; the page says it in its language (`Said`), the browser's
/// own words go to the console.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NetworkFailure {
    NoAnswer,
    NotUnderstood,
    /// An HTTP error without the API's error body.
    Status(u16),
}

impl From<NetworkFailure> for Said {
    fn from(failure: NetworkFailure) -> Self {
        match failure {
            NetworkFailure::NoAnswer => Said::NoAnswer,
            NetworkFailure::NotUnderstood => Said::AnswerNotUnderstood,
            NetworkFailure::Status(status) => Said::HttpStatus { status },
        }
    }
}

/// What a failure says to the person: the server's refusal, or why no answer came.
impl From<Failure> for Said {
    fn from(failure: Failure) -> Self {
        match failure {
            Failure::Refused(body) => body.said,
            Failure::Network(failure) => failure.into(),
        }
    }
}

/// The failure, and the browser's words for it in the console (for whoever debugs, in English).
#[cfg(feature = "hydrate")]
fn failed(failure: NetworkFailure, path: &str, detail: impl std::fmt::Display) -> Failure {
    leptos::logging::warn!("{path}: {detail}");
    Failure::Network(failure)
}

/// `POST path` with a JSON body; the JSON answer, or why not.
pub async fn post<B: Serialize, A: DeserializeOwned>(path: &str, body: &B) -> Result<A, Failure> {
    #[cfg(feature = "hydrate")]
    {
        let request = gloo_net::http::Request::post(path)
            .json(body)
            .map_err(|error| failed(NetworkFailure::NoAnswer, path, error))?;
        answer(path, request.send().await).await
    }
    #[cfg(not(feature = "hydrate"))]
    {
        // The API is called from the browser only.
        let _ = (path, serde_json::to_value(body));
        Err(Failure::Network(NetworkFailure::NoAnswer))
    }
}

/// `GET path`; the JSON answer, or why not.
pub async fn get<A: DeserializeOwned>(path: &str) -> Result<A, Failure> {
    #[cfg(feature = "hydrate")]
    {
        answer(path, gloo_net::http::Request::get(path).send().await).await
    }
    #[cfg(not(feature = "hydrate"))]
    {
        // The API is called from the browser only.
        let _ = path;
        Err(Failure::Network(NetworkFailure::NoAnswer))
    }
}

#[cfg(feature = "hydrate")]
async fn answer<A: DeserializeOwned>(
    path: &str,
    response: Result<gloo_net::http::Response, gloo_net::Error>,
) -> Result<A, Failure> {
    let response = response.map_err(|error| failed(NetworkFailure::NoAnswer, path, error))?;
    let text = response
        .text()
        .await
        .map_err(|error| failed(NetworkFailure::NoAnswer, path, error))?;
    if response.ok() {
        crate::json::parse(&text).map_err(|error| failed(NetworkFailure::NotUnderstood, path, error))
    } else {
        match crate::json::parse::<ErrorBody>(&text) {
            Ok(body) => Err(Failure::Refused(Box::new(body))),
            Err(_) => Err(failed(
                NetworkFailure::Status(response.status()),
                path,
                response.status(),
            )),
        }
    }
}
