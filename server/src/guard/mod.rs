//! The request guard: what no other website may make a browser do to the robot. Runs before the access layer,
//! on every request:
//!
//! - a `Host` that is not an address, `localhost`, this machine's name or a configured name is refused
//!   (`421`), so a DNS rebinding page cannot reach the robot under a name of its own;
//! - a state-changing request sent by a page of another origin is refused (`403 cross_site`); the robot's own
//!   origin is `http://` + `Host` on the HTTP port and `https://` + `Host` on the TLS one (crate::tls);
//! - a body that does not say it is JSON is refused (`415`), so a cross-origin attempt needs a preflight,
//!   which the server never grants;
//!
//! and every answer carries the security headers (a Content-Security-Policy with a fresh script nonce, no
//! framing). Scripts (curl, Python) send no `Origin` and keep working.

mod headers;
mod media_type;
mod refusal;

pub use crate::web_names::HostNames;
pub use headers::{provide_nonce, CspNonce};

use crate::config::Config;
use crate::web_names::origin::{self, Origin};
use axum::extract::{Request, State};
use axum::http::header::{HOST, UPGRADE};
use axum::http::Method;
use axum::middleware::Next;
use axum::response::Response;
use std::sync::Arc;

/// What the guard accepts, read from the configuration when the server starts.
#[derive(Debug, Clone)]
pub struct Guard {
    hosts: Arc<HostNames>,
    origins: Arc<Vec<Origin>>,
}

impl Guard {
    /// The names this machine answers to, and the configuration's `allowed_hosts` and `allowed_origins` (an
    /// allowed origin's host is an allowed name too). Entries the configuration's validation refuses are
    /// skipped here; the server does not start with them anyway.
    pub fn new(config: &Config) -> Guard {
        let origins: Vec<Origin> = config
            .allowed_origins
            .iter()
            .filter_map(|text| Origin::parse(text).ok())
            .collect();
        let names = config
            .allowed_hosts
            .iter()
            .cloned()
            .chain(origins.iter().map(|origin| origin.host().to_string()));
        Guard {
            hosts: Arc::new(HostNames::of_this_machine(names)),
            origins: Arc::new(origins),
        }
    }

    /// Why `request` is refused, as the answer to send, if it is.
    fn refusal(&self, request: &Request) -> Option<Response> {
        let host = host_of(request);
        if let Some(host) = host.filter(|host| !self.hosts.allows(host)) {
            return Some(refusal::unknown_host(request.uri().path(), host));
        }
        if changes_state(request) {
            let secure = request.extensions().get::<crate::tls::ReachedOverTls>().is_some();
            if let Some(reason) = origin::cross_site(request.headers(), host, secure, &self.origins) {
                return Some(refusal::cross_site(reason));
            }
        }
        media_type::refusal(request).map(refusal::not_json)
    }
}

/// The name the request was sent to: the `Host` header (HTTP/1.1), or the address's authority (HTTP/2).
/// `None` without either (HTTP/1.0): no browser sends such a request, so it is no rebinding attack.
fn host_of(request: &Request) -> Option<&str> {
    match request.headers().get(HOST) {
        // A Host that is not text is no name this server has: it is checked, and refused.
        Some(value) => Some(value.to_str().unwrap_or("\u{fffd}")),
        None => request.uri().authority().map(|authority| authority.as_str()),
    }
}

/// Every method but the safe ones changes something, and so does opening a WebSocket (a `GET` that then
/// carries commands).
fn changes_state(request: &Request) -> bool {
    let safe = matches!(*request.method(), Method::GET | Method::HEAD | Method::OPTIONS);
    let websocket = request
        .headers()
        .get(UPGRADE)
        .and_then(|value| value.to_str().ok())
        .is_some_and(|value| value.eq_ignore_ascii_case("websocket"));
    !safe || websocket
}

/// The middleware: refuses what the guard refuses, hands the page renderer its script nonce, and puts the
/// security headers on every answer.
pub async fn layer(State(guard): State<Guard>, mut request: Request, next: Next) -> Response {
    let nonce = CspNonce::new();
    request.extensions_mut().insert(nonce.clone());
    let mut response = match guard.refusal(&request) {
        Some(refused) => refused,
        None => next.run(request).await,
    };
    headers::secure(&mut response, &nonce);
    response
}
