//! HTTPS beside HTTP, for the platform phone: phones give their motion sensors only to secure pages
//! (docs/PLATFORM_PHONE.md). With `--tls` (or `tls = true` in the configuration) the same router is served a
//! second time, over TLS, on `--tls-addr`, with a certificate the server makes itself for every name and
//! address a phone may use (crate::tls::certificate); HTTP stays as it is.

pub mod certificate;
pub mod listener;

pub use certificate::{CertificateError, CertificateFiles};
pub use listener::TlsListener;

use std::sync::Arc;

/// The rustls server configuration for the certificate in `files` (made or made anew first when needed):
/// HTTP/1.1 only (WebSockets over HTTP/2 need more than browsers agree on), the `ring` provider.
pub fn server_config(files: &CertificateFiles) -> Result<Arc<rustls::ServerConfig>, CertificateError> {
    let (chain, key) = files.load_or_make(&certificate::names_of_this_machine())?;
    let mut config = rustls::ServerConfig::builder_with_provider(Arc::new(provider()))
        .with_safe_default_protocol_versions()
        .and_then(|builder| builder.with_no_client_auth().with_single_cert(chain, key))
        .map_err(|error| CertificateError::Invalid {
            path: files.cert.display().to_string(),
            reason: error.to_string(),
        })?;
    config.alpn_protocols = vec![b"http/1.1".to_vec()];
    Ok(Arc::new(config))
}

/// rustls's `ring` provider. rustls 0.23.48 deprecates it for lacking post-quantum key exchange, to move users
/// to aws-lc-rs; that one needs cmake and a long C build on the Raspberry Pi a classroom robot runs on, and the
/// threat post-quantum exchange answers (traffic recorded now, decrypted decades later) is not a classroom's.
#[allow(deprecated)]
pub fn provider() -> rustls::crypto::CryptoProvider {
    rustls::crypto::ring::default_provider()
}

/// Whether HTTPS is on: the flag when given (`--tls`, `--tls false`), else the configuration's `tls` key.
pub fn wanted(flag: Option<bool>, configured: bool) -> bool {
    flag.unwrap_or(configured)
}

/// The marker a request served over TLS carries (an extension the HTTPS server adds), so the guard takes
/// `https://` + `Host` for the robot's own origin there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReachedOverTls;

#[cfg(test)]
mod tests {
    use super::wanted;

    #[test]
    fn the_flag_wins_over_the_configuration_either_way() {
        assert!(!wanted(None, false));
        assert!(wanted(None, true));
        assert!(wanted(Some(true), false));
        assert!(!wanted(Some(false), true));
    }
}
