//! One language's texts for the browser (`cablebot_app::texts`) at `/texts/<language>.<hash>.json`: named
//! after their content, so kept for a year like the bundle. A browser that takes brotli gets them compressed
//! once at the bundle's quality (11, as `--precompress` writes the bundle's files), not at the compression
//! layer's quicker one: about 2 KB less of the first load per language.

use axum::extract::Path;
use axum::http::header::{ACCEPT_ENCODING, CACHE_CONTROL, CONTENT_ENCODING, CONTENT_TYPE, VARY};
use axum::http::{HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use cablebot_app::i18n::Locale;
use cablebot_app::texts;
use std::io::Write;
use std::sync::OnceLock;

pub async fn texts(Path(file): Path<String>, request: HeaderMap) -> Response {
    let Some(locale) = texts::by_file_name(&file) else {
        // A name from another build: not found, and that answer is not kept.
        return (StatusCode::NOT_FOUND, [(CACHE_CONTROL, "no-store")], "no such texts").into_response();
    };
    let headers = [
        (CONTENT_TYPE, "application/json"),
        (CACHE_CONTROL, "public, max-age=31536000, immutable"),
        (VARY, "accept-encoding"),
    ];
    if accepts_brotli(&request) {
        (headers, [(CONTENT_ENCODING, "br")], brotli(locale)).into_response()
    } else {
        (headers, texts::json(locale)).into_response()
    }
}

/// Whether `Accept-Encoding` lists `br` without refusing it (`br;q=0`).
fn accepts_brotli(request: &HeaderMap) -> bool {
    request
        .get_all(ACCEPT_ENCODING)
        .iter()
        .filter_map(|value| value.to_str().ok())
        .flat_map(|value| value.split(','))
        .any(|coding| {
            let mut parts = coding.split(';').map(str::trim);
            let refused = |parameter: &str| {
                let weight = parameter.strip_prefix("q=").and_then(|q| q.trim().parse::<f32>().ok());
                weight == Some(0.0)
            };
            parts.next() == Some("br") && !parts.any(refused)
        })
}

/// `locale`'s texts brotli'd at quality 11, once per server run, when first asked for.
fn brotli(locale: Locale) -> &'static [u8] {
    static COMPRESSED: [OnceLock<Vec<u8>>; 2] = [OnceLock::new(), OnceLock::new()];
    let slot = match locale {
        Locale::en => &COMPRESSED[0],
        Locale::fr => &COMPRESSED[1],
    };
    slot.get_or_init(|| {
        let mut compressed = Vec::new();
        {
            let mut writer = brotli::CompressorWriter::new(&mut compressed, 4096, 11, 22);
            // Writing to a Vec cannot fail.
            let _ = writer.write_all(texts::json(locale).as_bytes());
        }
        compressed
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn asking(value: &str) -> HeaderMap {
        let mut headers = HeaderMap::new();
        headers.insert(ACCEPT_ENCODING, value.parse().expect("header value"));
        headers
    }

    #[test]
    fn brotli_is_sent_to_a_browser_that_takes_it() {
        assert!(accepts_brotli(&asking("gzip, deflate, br, zstd")));
        assert!(accepts_brotli(&asking("br;q=0.5")));
        assert!(!accepts_brotli(&asking("gzip")));
        assert!(!accepts_brotli(&asking("br;q=0, gzip")));
        assert!(!accepts_brotli(&asking("brotli")));
        assert!(!accepts_brotli(&HeaderMap::new()));
    }
}
