//! A STOP posted by the plain form (before the bundle runs) that did not reach every coil: the server sends the
//! browser back to its page with the coils' faults in the address (`?stop_failed=[…]`, JSON), and the page,
//! rendered by the server, says so like the app's own STOP does. Once the page's program runs it takes the
//! words out of the address, so a reload does not say them again.

use super::Notice;
use crate::wire::Said;

/// The address's parameter that carries the faults.
pub const STOP_FAILED: &str = "stop_failed";

/// `page` with `coils` (each a `Said::CoilFault`) in its address.
#[cfg(feature = "ssr")]
pub fn address_saying(page: &str, coils: &[Said]) -> String {
    let json = serde_json::to_string(coils).unwrap_or_else(|_| "[]".into());
    let query: String = form_urlencoded::Serializer::new(String::new())
        .append_pair(STOP_FAILED, &json)
        .finish();
    format!("{page}?{query}")
}

/// What an address's query (without `?`) says, keeping only faults of coils this robot has (`coils` of them):
/// a link from elsewhere cannot make the page name a coil that is not there.
pub fn notice_from_query(query: &str, coils: usize) -> Option<Notice> {
    let json = form_urlencoded_value(query, STOP_FAILED)?;
    let said: Vec<Said> = crate::json::parse(&json).ok()?;
    let known = |coil: &str| (0..coils).any(|i| coil.len() == 1 && coil.starts_with(cablebot_shared::coil_name(i)));
    let coils: Vec<Said> = said
        .into_iter()
        .filter(|said| matches!(said, Said::CoilFault { coil, .. } if known(coil)))
        .collect();
    (!coils.is_empty()).then_some(Notice::StopFailed { coils })
}

/// The notice the page's address carries, if any: the request's (server) or the address bar's (browser).
pub fn notice_from_address(coils: usize) -> Option<Notice> {
    #[cfg(feature = "ssr")]
    {
        let parts = leptos::prelude::use_context::<http::request::Parts>()?;
        notice_from_query(parts.uri.query()?, coils)
    }
    #[cfg(all(feature = "hydrate", not(feature = "ssr")))]
    {
        let search = web_sys::window()?.location().search().ok()?;
        notice_from_query(search.trim_start_matches('?'), coils)
    }
    #[cfg(not(any(feature = "ssr", feature = "hydrate")))]
    {
        let _ = coils;
        None
    }
}

/// Takes the faults out of the address bar once they are on screen (browser only; the page stays).
pub fn forget_in_address() {
    #[cfg(all(feature = "hydrate", not(feature = "ssr")))]
    {
        let Some(window) = web_sys::window() else { return };
        let location = window.location();
        let (Ok(path), Ok(search)) = (location.pathname(), location.search()) else {
            return;
        };
        if form_urlencoded_value(search.trim_start_matches('?'), STOP_FAILED).is_none() {
            return;
        }
        if let Ok(history) = window.history() {
            let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&path));
        }
    }
}

/// The decoded value of `name` in a query.
fn form_urlencoded_value(query: &str, name: &str) -> Option<String> {
    #[cfg(all(feature = "hydrate", not(feature = "ssr")))]
    {
        web_sys::UrlSearchParams::new_with_str(query).ok()?.get(name)
    }
    #[cfg(not(all(feature = "hydrate", not(feature = "ssr"))))]
    {
        form_urlencoded::parse(query.as_bytes())
            .find(|(key, _)| key == name)
            .map(|(_, value)| value.into_owned())
    }
}

#[cfg(all(test, feature = "ssr"))]
mod tests {
    use super::*;
    use crate::wire::DriveFault;

    fn coil_fault(coil: &str) -> Said {
        Said::CoilFault {
            coil: coil.into(),
            fault: DriveFault::StopNotTaken { ms: 250 },
        }
    }

    #[test]
    fn the_faults_come_back_from_the_address_the_server_writes() {
        let address = address_saying("/setup", &[coil_fault("D"), coil_fault("B")]);
        let (page, query) = address.split_once('?').unwrap();
        assert_eq!(page, "/setup");
        assert_eq!(
            notice_from_query(query, 4),
            Some(Notice::StopFailed {
                coils: vec![coil_fault("D"), coil_fault("B")]
            })
        );
    }

    #[test]
    fn a_coil_the_robot_does_not_have_or_words_that_are_not_faults_say_nothing() {
        let elsewhere = address_saying("/", &[coil_fault("E"), coil_fault("AB"), Said::NoPlatformPhone]);
        assert_eq!(notice_from_query(elsewhere.split_once('?').unwrap().1, 4), None);
        assert_eq!(notice_from_query("stop_failed=not%20json", 4), None);
        assert_eq!(notice_from_query("other=1", 4), None);
    }
}
