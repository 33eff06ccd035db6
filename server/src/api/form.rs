//! Answers to the pages' plain HTML forms (the STOP button before the bundle runs): a browser that posted a
//! form gets a redirect back to the page it was on, which then shows the robot's new state, instead of JSON.

use axum::http::header::{CONTENT_TYPE, REFERER};
use axum::http::HeaderMap;
use axum::response::Redirect;
use cablebot_app::live::form_stop;
use cablebot_app::page::Page;
use cablebot_app::wire::Said;

/// Whether a request was posted by an HTML form (scripts send JSON or nothing).
pub fn is_form(headers: &HeaderMap) -> bool {
    headers
        .get(CONTENT_TYPE)
        .and_then(|value| value.to_str().ok())
        .is_some_and(|value| {
            let media = value.split(';').next().unwrap_or_default().trim();
            media.eq_ignore_ascii_case("application/x-www-form-urlencoded")
                || media.eq_ignore_ascii_case("multipart/form-data")
        })
}

/// `303 See Other` to the page the form was on, if it is one of the app's pages; to Control otherwise (never
/// to another site).
pub fn back_to_page(headers: &HeaderMap) -> Redirect {
    Redirect::to(page_of(headers))
}

/// The same, with the coils a STOP did not reach (each a `Said::CoilFault`) in the address, for the page to say.
pub fn back_to_page_saying(headers: &HeaderMap, coils: &[Said]) -> Redirect {
    Redirect::to(&form_stop::address_saying(page_of(headers), coils))
}

fn page_of(headers: &HeaderMap) -> &'static str {
    headers
        .get(REFERER)
        .and_then(|value| value.to_str().ok())
        .and_then(page_path)
        .unwrap_or("/")
}

/// The longest a form's answer waits for the brakes: a drive that does not report rest must not hold the page.
const AT_REST_WAIT: std::time::Duration = std::time::Duration::from_secs(3);

/// Returns once no motor moves and no motion runs (or after [`AT_REST_WAIT`]).
pub async fn until_at_rest(mut state: tokio::sync::watch::Receiver<cablebot_app::wire::RobotState>) {
    let at_rest = state.wait_for(|state| !state.moving && state.motion.is_none());
    let _ = tokio::time::timeout(AT_REST_WAIT, at_rest).await;
}

/// The app page a referring address names (`http://host:8080/setup?x` → `/setup`), if any: the app's own
/// reading of an address (`Page::from_path`), so a new page needs no change here beyond its address.
fn page_path(referer: &str) -> Option<&'static str> {
    let after_scheme = referer.split_once("://").map_or(referer, |(_, rest)| rest);
    let path = after_scheme.find('/').map_or("/", |at| &after_scheme[at..]);
    match Page::from_path(path.split(['?', '#']).next().unwrap_or("/")) {
        Page::Control => Some("/"),
        Page::Setup => Some("/setup"),
        Page::Calibration => Some("/calibration"),
        Page::Platform => Some("/platform"),
        Page::NotFound => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;
    use axum::response::IntoResponse;

    fn headers(pairs: &[(axum::http::HeaderName, &str)]) -> HeaderMap {
        let mut map = HeaderMap::new();
        for (name, value) in pairs {
            map.insert(name.clone(), HeaderValue::from_str(value).expect("header"));
        }
        map
    }

    #[test]
    fn a_form_is_told_from_a_script() {
        assert!(is_form(&headers(&[(
            CONTENT_TYPE,
            "application/x-www-form-urlencoded"
        )])));
        assert!(is_form(&headers(&[(CONTENT_TYPE, "multipart/form-data; boundary=x")])));
        assert!(!is_form(&headers(&[(CONTENT_TYPE, "application/json")])));
        assert!(!is_form(&HeaderMap::new()));
    }

    #[test]
    fn the_redirect_goes_back_to_an_app_page_only() {
        let location = |referer: &str| {
            back_to_page(&headers(&[(REFERER, referer)]))
                .into_response()
                .headers()
                .get("location")
                .and_then(|value| value.to_str().ok())
                .map(str::to_string)
        };
        assert_eq!(location("http://192.168.1.5:8080/setup").as_deref(), Some("/setup"));
        assert_eq!(
            location("http://localhost:8080/calibration?x=1#y").as_deref(),
            Some("/calibration")
        );
        assert_eq!(location("http://localhost:8080/platform").as_deref(), Some("/platform"));
        assert_eq!(location("http://localhost:8080/").as_deref(), Some("/"));
        assert_eq!(location("http://evil.example//evil.example/").as_deref(), Some("/"));
        assert_eq!(location("http://localhost:8080/api/state").as_deref(), Some("/"));
        assert_eq!(
            back_to_page(&HeaderMap::new()).into_response().status(),
            axum::http::StatusCode::SEE_OTHER
        );
    }
}
