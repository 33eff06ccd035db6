//! The language a person chose, remembered in a cookie that the server reads for the first paint of every page.
//! Written by hand rather than with leptos_i18n's "cookie" feature: that one pulls a cookie and a date library
//! into the browser bundle (≈ 40 KB gzip) for one `document.cookie` line.

use crate::i18n::Locale;
use leptos_i18n::context::UseLocalesOptions;

/// The cookie's name (the one leptos_i18n uses, so a choice made with earlier versions still counts).
pub const COOKIE: &str = "i18n_pref_locale";

/// Remembers the choice for a year, for every page of this robot.
pub fn remember(locale: Locale) {
    #[cfg(feature = "hydrate")]
    {
        use wasm_bindgen::JsCast;
        let document = web_sys::window().and_then(|window| window.document());
        if let Some(document) = document.and_then(|d| d.dyn_into::<web_sys::HtmlDocument>().ok()) {
            // A refused cookie (privacy settings) only means the choice is not remembered.
            let _ = document.set_cookie(&format!("{COOKIE}={locale}; path=/; max-age=31536000; samesite=lax"));
        }
    }
    #[cfg(not(feature = "hydrate"))]
    let _ = locale;
}

/// What the server tells leptos_i18n the person prefers: the remembered choice, else the browser's languages.
pub fn request_languages() -> UseLocalesOptions {
    UseLocalesOptions::default().ssr_lang_header_getter(|| {
        #[cfg(feature = "ssr")]
        {
            let parts = leptos::prelude::use_context::<http::request::Parts>()?;
            let header = |name| parts.headers.get(name).and_then(|value| value.to_str().ok());
            preferred(header(http::header::COOKIE), header(http::header::ACCEPT_LANGUAGE))
        }
        #[cfg(not(feature = "ssr"))]
        None
    })
}

/// The `Accept-Language`-style answer: the cookie's language when there is one, else the header as it came.
pub fn preferred(cookie_header: Option<&str>, accept_language: Option<&str>) -> Option<String> {
    let chosen = cookie_header.and_then(|cookies| {
        cookies
            .split(';')
            .filter_map(|pair| pair.trim().split_once('='))
            .find(|(name, _)| *name == COOKIE)
            .map(|(_, value)| value.trim().to_owned())
    });
    chosen
        .filter(|value| !value.is_empty())
        .or_else(|| accept_language.map(str::to_owned))
}

#[cfg(test)]
mod tests {
    use super::preferred;

    #[test]
    fn the_remembered_choice_comes_before_the_browser_languages() {
        let fr = Some("fr-FR,fr;q=0.9");
        assert_eq!(
            preferred(Some("a=1; i18n_pref_locale=en; b=2"), fr).as_deref(),
            Some("en")
        );
        assert_eq!(
            preferred(Some("i18n_pref_locale=fr"), Some("en-GB")).as_deref(),
            Some("fr")
        );
        assert_eq!(preferred(Some("other=1"), fr).as_deref(), fr);
        assert_eq!(preferred(Some("i18n_pref_locale="), fr).as_deref(), fr);
        assert_eq!(preferred(None, fr).as_deref(), fr);
        assert_eq!(preferred(None, None), None);
    }
}
