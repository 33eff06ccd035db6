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

/// The language the server renders this request's page in (as leptos_i18n chooses it from `request_languages`):
/// the shell names that language's texts file in the page's head (`crate::texts`).
pub fn request_locale() -> Locale {
    #[cfg(feature = "ssr")]
    {
        let parts = leptos::prelude::use_context::<http::request::Parts>();
        let header = |name| {
            parts
                .as_ref()
                .and_then(|parts| parts.headers.get(name))
                .and_then(|value| value.to_str().ok())
        };
        locale_of(preferred(header(http::header::COOKIE), header(http::header::ACCEPT_LANGUAGE)).as_deref())
    }
    #[cfg(not(feature = "ssr"))]
    Locale::default()
}

/// The language an `Accept-Language`-style list picks: its first one that is French or English, else English.
pub fn locale_of(preferred: Option<&str>) -> Locale {
    use leptos_i18n::Locale as _;
    let languages: Vec<&str> = preferred
        .unwrap_or_default()
        .split(',')
        .map(|language| language.split(';').next().unwrap_or_default().trim())
        .filter(|language| !language.is_empty())
        .collect();
    Locale::find_locale(&languages)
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
    use super::{locale_of, preferred};
    use crate::i18n::Locale;

    #[test]
    fn the_page_language_is_the_first_known_one() {
        assert_eq!(locale_of(Some("fr-FR,fr;q=0.9,en;q=0.8")), Locale::fr);
        assert_eq!(locale_of(Some("de-DE, en-GB;q=0.8, fr;q=0.5")), Locale::en);
        assert_eq!(locale_of(Some("fr")), Locale::fr);
        assert_eq!(locale_of(Some("de")), Locale::en);
        assert_eq!(locale_of(None), Locale::en);
    }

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
