//! Cross-site requests: a browser names the page that sent a request in `Origin` (and, for the newer ones,
//! says `Sec-Fetch-Site: cross-site`). A state-changing request is accepted from the robot's own pages — the
//! origin `http://` + the `Host` the request was sent to — and from the configuration's `allowed_origins`;
//! a request without `Origin` comes from a script, not from a page, and is accepted.

use axum::http::HeaderMap;

/// A web origin: scheme, host (lower case, IPv6 in brackets) and port (the scheme's default when none is
/// written).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Origin {
    scheme: String,
    host: String,
    port: u16,
}

impl Origin {
    /// `scheme://host[:port]`, as a browser writes it in `Origin` and a school in `allowed_origins`: `http` or
    /// `https`, no path, no user.
    pub fn parse(text: &str) -> Result<Origin, String> {
        let shape = "is not an origin: write scheme://host or scheme://host:port, http or https, without a \
                     path (e.g. \"https://robot.school.example\")";
        let (scheme, authority) = text.split_once("://").ok_or_else(|| shape.to_string())?;
        let scheme = scheme.to_ascii_lowercase();
        let default_port = match scheme.as_str() {
            "http" => 80,
            "https" => 443,
            _ => return Err(shape.to_string()),
        };
        if authority.contains(['/', '@', '?', '#']) {
            return Err(shape.to_string());
        }
        let (host, port) = super::host::split(authority).ok_or_else(|| shape.to_string())?;
        Ok(Origin {
            scheme,
            host: host.to_string(),
            port: port.unwrap_or(default_port),
        })
    }

    /// The origin of this server's own pages when a browser reached it at `host` (a `Host` header), over
    /// HTTPS (the TLS port) when `secure`.
    pub fn own(host: &str, secure: bool) -> Option<Origin> {
        let scheme = if secure { "https" } else { "http" };
        Origin::parse(&format!("{scheme}://{host}")).ok()
    }

    pub fn host(&self) -> &str {
        &self.host
    }
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}://{}:{}", self.scheme, self.host, self.port)
    }
}

/// Why a state-changing request with these headers, sent to `host` (over TLS when `secure`), is refused as
/// cross-site, if it is.
pub fn cross_site(headers: &HeaderMap, host: Option<&str>, secure: bool, allowed: &[Origin]) -> Option<String> {
    let fetch_site = headers.get("sec-fetch-site").and_then(|value| value.to_str().ok());
    if fetch_site.is_some_and(|site| site.eq_ignore_ascii_case("cross-site")) {
        return Some(
            "the browser says a page of another site sent this request (Sec-Fetch-Site: cross-site): only the \
             robot's own pages may command it"
                .to_string(),
        );
    }
    let sent = headers.get("origin")?;
    let sent = String::from_utf8_lossy(sent.as_bytes()).into_owned();
    let own = host.and_then(|host| Origin::own(host, secure));
    let parsed = Origin::parse(&sent).ok();
    if parsed.is_some() && (parsed == own || allowed.contains(parsed.as_ref()?)) {
        return None;
    }
    let own = own.map_or("this robot's own address".to_string(), |own| own.to_string());
    Some(format!(
        "a page of {sent:?} sent this request; only the robot's own pages ({own}) may command it. A school's \
         other address for the robot (a reverse proxy) goes in allowed_origins in the configuration"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;

    fn headers(pairs: &[(&'static str, &'static str)]) -> HeaderMap {
        let mut map = HeaderMap::new();
        for (name, value) in pairs {
            map.insert(*name, HeaderValue::from_static(value));
        }
        map
    }

    #[test]
    fn origins_compare_by_scheme_host_and_port() {
        assert_eq!(
            Origin::parse("http://Robot.local"),
            Origin::parse("http://robot.local:80")
        );
        assert_ne!(
            Origin::parse("https://robot.local"),
            Origin::parse("http://robot.local")
        );
        assert_eq!(
            Origin::own("[::1]:8080", false),
            Origin::parse("http://[::1]:8080").ok()
        );
        assert_eq!(
            Origin::own("[::1]:8443", true),
            Origin::parse("https://[::1]:8443").ok()
        );
        for bad in [
            "robot.local",
            "ftp://robot",
            "http://robot/",
            "http://a@robot",
            "http://",
            "null",
        ] {
            assert!(Origin::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn only_the_own_origin_or_an_allowed_one_may_change_state() {
        let host = Some("127.0.0.1:8080");
        assert_eq!(cross_site(&headers(&[]), host, false, &[]), None);
        assert_eq!(
            cross_site(&headers(&[("origin", "http://127.0.0.1:8080")]), host, false, &[]),
            None
        );
        for origin in [
            "http://127.0.0.1:8081",
            "https://127.0.0.1:8080",
            "http://evil.example",
            "null",
        ] {
            assert!(
                cross_site(&headers(&[("origin", origin)]), host, false, &[]).is_some(),
                "{origin}"
            );
        }
        let proxy = Origin::parse("https://robot.school.example").unwrap_or_else(|e| panic!("{e}"));
        let sent = headers(&[("origin", "https://robot.school.example")]);
        assert_eq!(cross_site(&sent, host, false, &[proxy]), None);
        let own_but_cross = headers(&[("origin", "http://127.0.0.1:8080"), ("sec-fetch-site", "cross-site")]);
        assert!(cross_site(&own_but_cross, host, false, &[]).is_some());
        assert!(cross_site(&headers(&[("origin", "http://127.0.0.1:8080")]), None, false, &[]).is_some());
        // Over TLS the own origin is the https one, and only that one.
        let tls_host = Some("192.168.1.23:8443");
        assert_eq!(
            cross_site(
                &headers(&[("origin", "https://192.168.1.23:8443")]),
                tls_host,
                true,
                &[]
            ),
            None
        );
        for origin in [
            "http://192.168.1.23:8443",
            "https://192.168.1.23:8080",
            "https://evil.example",
        ] {
            assert!(
                cross_site(&headers(&[("origin", origin)]), tls_host, true, &[]).is_some(),
                "{origin}"
            );
        }
    }
}
