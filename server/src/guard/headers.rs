//! The security headers every answer carries, and the script nonce of the Content-Security-Policy.
//!
//! The policy lets the page run only its own scripts: the bundle from this server (`'self'`), the inline
//! module that starts the hydration (it carries the nonce, fresh for every request) and the WASM compiled
//! from it (`'wasm-unsafe-eval'`). The snapshot in the page is `type="application/json"`: data, never run.
//! Styles allow `'unsafe-inline'`: Leptos renders computed `style="width: …"` attributes (the calibration's
//! bars), and a nonce cannot cover an attribute; a style cannot run code, and every text in the page is
//! escaped by Leptos. `frame-ancestors 'none'` (and `X-Frame-Options` for older browsers) keeps the pages
//! out of any other site's frame; `form-action 'self'` lets the pages post forms to this server only.

use axum::http::header::{CONTENT_SECURITY_POLICY, REFERRER_POLICY, X_CONTENT_TYPE_OPTIONS, X_FRAME_OPTIONS};
use axum::http::HeaderValue;
use axum::response::Response;
use std::sync::Arc;

/// This request's script nonce: 128 random bits in hex, in the request's extensions for the page renderer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CspNonce(Arc<str>);

impl CspNonce {
    pub fn new() -> CspNonce {
        CspNonce(crate::session::token::new().into())
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl Default for CspNonce {
    fn default() -> Self {
        Self::new()
    }
}

/// The Content-Security-Policy of an answer whose inline scripts carry `nonce`.
pub fn policy(nonce: &str) -> String {
    format!(
        "default-src 'self'; script-src 'self' 'nonce-{nonce}' 'wasm-unsafe-eval'; style-src 'self' 'unsafe-inline'; \
         img-src 'self' data:; connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self'; \
         frame-ancestors 'none'"
    )
}

/// Puts the security headers on `response`; a page keeps the policy its renderer set (with the nonce its
/// scripts carry).
pub fn secure(response: &mut Response, nonce: &CspNonce) {
    let headers = response.headers_mut();
    if !headers.contains_key(CONTENT_SECURITY_POLICY) {
        if let Ok(value) = HeaderValue::from_str(&policy(nonce.as_str())) {
            headers.insert(CONTENT_SECURITY_POLICY, value);
        }
    }
    headers.insert(X_CONTENT_TYPE_OPTIONS, HeaderValue::from_static("nosniff"));
    headers.insert(REFERRER_POLICY, HeaderValue::from_static("same-origin"));
    headers.insert(X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
}

/// For the page renderer's context: the nonce of the request being rendered, so Leptos writes it on its inline
/// scripts (the hydration module, the streamed chunks). Leptos provides a nonce of its own first; this one
/// replaces it. The page's policy is then written with the nonce Leptos will use, whichever it is, so the
/// header and the scripts always agree.
pub fn provide_nonce() {
    let nonce = leptos::prelude::use_context::<axum::http::request::Parts>()
        .and_then(|parts| parts.extensions.get::<CspNonce>().cloned());
    if let Some(nonce) = nonce {
        leptos::prelude::provide_context(leptos::nonce::Nonce::from_value(nonce.0));
    }
    let used = leptos::nonce::use_nonce();
    let options = leptos::prelude::use_context::<leptos_axum::ResponseOptions>();
    if let (Some(used), Some(options)) = (used, options) {
        if let Ok(value) = HeaderValue::from_str(&policy(&used)) {
            options.insert_header(CONTENT_SECURITY_POLICY, value);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_policy_names_the_nonce_and_forbids_framing() {
        let nonce = CspNonce::new();
        let policy = policy(nonce.as_str());
        assert!(policy.contains(&format!("'nonce-{}'", nonce.as_str())), "{policy}");
        assert!(policy.contains("frame-ancestors 'none'"), "{policy}");
        assert_ne!(nonce, CspNonce::new());
    }
}
