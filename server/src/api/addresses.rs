//! `GET /api/addresses`: the addresses a phone may open to reach the robot (crate::addresses), over HTTP and,
//! when TLS is on, over HTTPS; and
//! `GET /api/addresses/qr.svg?url=…`: one of them as a QR code, for a phone's camera.

use crate::addresses::{self, Listening, Scheme, TlsListening};
use crate::api::ApiError;
use axum::extract::Query;
use axum::http::header::{CACHE_CONTROL, CONTENT_TYPE};
use axum::http::Uri;
use axum::response::IntoResponse;
use axum::{Extension, Json};
use cablebot_app::page::Page;
use cablebot_app::wire::Addresses;

/// `GET /api/addresses`.
pub async fn list(
    Extension(Listening(addr)): Extension<Listening>,
    tls: Option<Extension<TlsListening>>,
) -> Json<Addresses> {
    Json(Addresses {
        urls: addresses::current(addr, Scheme::Http),
        https_urls: https_urls(tls),
    })
}

/// The HTTPS addresses, none when TLS is off.
fn https_urls(tls: Option<Extension<TlsListening>>) -> Vec<String> {
    tls.map(|Extension(TlsListening(addr))| addresses::current(addr, Scheme::Https))
        .unwrap_or_default()
}

/// `GET /api/addresses/qr.svg?url=…`: the QR code of `url`, drawn here as SVG so that it costs the browser's
/// bundle nothing. Only a page of this robot at one of its own addresses, HTTP or HTTPS
/// (`http://192.168.1.23:8080/platform`, `https://192.168.1.23:8443/platform`):
/// the robot is not a QR code maker for any link someone types.
pub async fn qr(
    Extension(Listening(addr)): Extension<Listening>,
    tls: Option<Extension<TlsListening>>,
    uri: Uri,
) -> Result<impl IntoResponse, ApiError> {
    let url = url_parameter(&uri).map_err(|(field, reason)| ApiError::bad_request(&field, reason))?;
    let mut own = addresses::current(addr, Scheme::Http);
    own.extend(https_urls(tls));
    allowed(&url, &own).map_err(|reason| ApiError::bad_request("url", reason))?;
    let code = qrcode::QrCode::new(url.as_bytes())
        .map_err(|error| ApiError::bad_request("url", format!("cannot be a QR code: {error}")))?;
    let svg = code
        .render::<qrcode::render::svg::Color>()
        .min_dimensions(256, 256)
        .build();
    // The addresses change when the computer joins another network: never kept.
    Ok(([(CONTENT_TYPE, "image/svg+xml"), (CACHE_CONTROL, "no-cache")], svg))
}

/// The one `url` parameter of the query; or the field that is wrong and why.
fn url_parameter(uri: &Uri) -> Result<String, (String, String)> {
    let refused = |field: &str, reason: String| (field.to_string(), reason);
    let Query(pairs) = Query::<Vec<(String, String)>>::try_from_uri(uri)
        .map_err(|error| refused("url", format!("the query is not readable: {error}")))?;
    let mut url = None;
    for (key, value) in pairs {
        if key != "url" {
            return Err(refused(
                &key,
                "is not a parameter of /api/addresses/qr.svg (url is)".into(),
            ));
        }
        if url.replace(value).is_some() {
            return Err(refused("url", "is given twice".into()));
        }
    }
    url.ok_or_else(|| refused("url", "is missing: ?url=<one of GET /api/addresses>/platform".into()))
}

/// Whether `url` is one of `own` addresses, alone or followed by the path of one of the app's pages.
fn allowed(url: &str, own: &[String]) -> Result<(), String> {
    let Some(path) = own.iter().find_map(|address| url.strip_prefix(address.as_str())) else {
        return Err(format!(
            "{url:?} is not at one of this robot's addresses ({})",
            own.join(", ")
        ));
    };
    if path.is_empty() || (Page::from_path(path) != Page::NotFound && !path.contains(['?', '#'])) {
        Ok(())
    } else {
        Err(format!("{path:?} is not a page of this robot (e.g. /platform)"))
    }
}

#[cfg(test)]
mod tests {
    use super::allowed;

    #[test]
    fn only_a_page_at_one_of_the_own_addresses_is_drawn() {
        let own = ["http://192.168.1.23:8080".to_string(), "http://robot:8080".to_string()];
        for url in [
            "http://192.168.1.23:8080",
            "http://192.168.1.23:8080/",
            "http://192.168.1.23:8080/platform",
            "http://robot:8080/setup",
        ] {
            assert_eq!(allowed(url, &own), Ok(()), "{url}");
        }
        for url in [
            "https://example.com/platform",
            "http://192.168.1.23:8080.evil.example/platform",
            "http://192.168.1.23:8080/elsewhere",
            "http://192.168.1.23:8080/platform?next=https://example.com",
            "http://192.168.1.24:8080/platform",
            "",
        ] {
            assert!(allowed(url, &own).is_err(), "{url}");
        }
        assert!(allowed("http://robot:8080/", &[]).is_err());
    }
}
