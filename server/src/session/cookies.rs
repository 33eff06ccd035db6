//! The two cookies: the client's id (every device gets one) and the teacher's session.

use axum::http::header::COOKIE;
use axum::http::HeaderMap;

/// A device's secret id: set on its first request, kept a year.
pub const CLIENT_COOKIE: &str = "cablebot_client";
/// A teacher session: set by `POST /api/session/unlock`, ended by `/api/session/lock` or a restart.
pub const TEACHER_COOKIE: &str = "cablebot_teacher";

/// The value of cookie `name` in the request's `Cookie` headers.
pub fn get<'a>(headers: &'a HeaderMap, name: &str) -> Option<&'a str> {
    headers
        .get_all(COOKIE)
        .iter()
        .filter_map(|value| value.to_str().ok())
        .flat_map(|line| line.split(';'))
        .filter_map(|pair| pair.trim().split_once('='))
        .find(|(key, _)| *key == name)
        .map(|(_, value)| value.trim_matches('"'))
}

/// A `Set-Cookie` value: HttpOnly, SameSite=Strict, Path=/; `max_age_s` 0 deletes it.
pub fn set(name: &str, value: &str, max_age_s: u64) -> String {
    format!("{name}={value}; HttpOnly; SameSite=Strict; Path=/; Max-Age={max_age_s}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cookie_is_found_among_others() {
        let mut headers = HeaderMap::new();
        headers.insert(COOKIE, "lang=fr; cablebot_client=abc; x=1".parse().unwrap());
        assert_eq!(get(&headers, CLIENT_COOKIE), Some("abc"));
        assert_eq!(get(&headers, TEACHER_COOKIE), None);
    }
}
