//! Each language's texts as a file of their own (issue 31): the browser's bundle carries none of them; the page
//! fetches its own language's before it hydrates (the page's head preloads it) and the other one when someone
//! switches. The files are named after their content and kept by the browser for a year, like the bundle, so a
//! second visit, or a second switch, even offline, fetches nothing.
//!
//! build.rs writes each language's texts as a JSON array, in the order the generated `i18n` module indexes them,
//! and, in the browser's build, makes that module read them here (`strings`) instead of from its own data.

use crate::i18n::Locale;

/// The files' names (`<locale>.<content hash>.json`), the same in the server's build and the browser's.
mod names {
    include!(concat!(env!("OUT_DIR"), "/texts_names.rs"));
}

/// Where the server sends the texts.
pub const ROUTE: &str = "/texts";

/// The address of `locale`'s texts, e.g. `/texts/fr.0123456789abcdef.json`.
pub fn url(locale: Locale) -> String {
    format!("{ROUTE}/{}", file_name(locale))
}

/// The file name of `locale`'s texts.
pub fn file_name(locale: Locale) -> &'static str {
    match locale {
        Locale::en => names::EN,
        Locale::fr => names::FR,
    }
}

/// `locale`'s texts as the JSON array the browser fetches (the server's side).
pub fn json(locale: Locale) -> &'static str {
    match locale {
        Locale::en => include_str!(concat!(env!("OUT_DIR"), "/texts_en.json")),
        Locale::fr => include_str!(concat!(env!("OUT_DIR"), "/texts_fr.json")),
    }
}

/// The language whose file is `name`, if it is one of the two (the server's route).
pub fn by_file_name(name: &str) -> Option<Locale> {
    [Locale::en, Locale::fr]
        .into_iter()
        .find(|locale| file_name(*locale) == name)
}

#[cfg(feature = "hydrate")]
mod table {
    use super::Locale;
    use std::sync::OnceLock;

    /// The texts of each language once fetched, for the page's whole life.
    static TABLES: [OnceLock<&'static [&'static str]>; 2] = [OnceLock::new(), OnceLock::new()];

    fn slot(locale: Locale) -> &'static OnceLock<&'static [&'static str]> {
        &TABLES[match locale {
            Locale::en => 0,
            Locale::fr => 1,
        }]
    }

    /// The texts of `locale`, as the generated module indexes them; empty strings while they are not there
    /// (which only a language used before its file came would see: hydration waits for the page's own, and
    /// the switch for the other's).
    pub fn strings<const N: usize>(locale: Locale) -> &'static [&'static str; N] {
        let loaded = slot(locale).get().and_then(|texts| <&[&str; N]>::try_from(*texts).ok());
        loaded.unwrap_or_else(|| Box::leak(Box::new([""; N])))
    }

    pub fn loaded(locale: Locale) -> bool {
        slot(locale).get().is_some()
    }

    pub fn install(locale: Locale, texts: Vec<String>) {
        let texts: Vec<&'static str> = texts.into_iter().map(|text| &*String::leak(text)).collect();
        let _ = slot(locale).set(Vec::leak(texts));
    }
}

#[cfg(feature = "hydrate")]
pub use table::{loaded, strings};

/// Fetches `locale`'s texts unless they are here already (from the browser's cache after the first time).
#[cfg(feature = "hydrate")]
pub async fn load(locale: Locale) -> Result<(), String> {
    if table::loaded(locale) {
        return Ok(());
    }
    let response = gloo_net::http::Request::get(&url(locale))
        .send()
        .await
        .map_err(|error| error.to_string())?;
    if !response.ok() {
        return Err(format!("{} {}", response.status(), response.url()));
    }
    let text = response.text().await.map_err(|error| error.to_string())?;
    // The browser's JSON.parse, each string taken as it is: serde_json's text parser is then not in the WASM,
    // and the thousand texts do not go through a `serde_json::Value` before the page can hydrate.
    use wasm_bindgen::JsCast;
    let not_texts = || format!("{} is not a JSON array of strings", url(locale));
    let array: js_sys::Array = js_sys::JSON::parse(&text)
        .ok()
        .and_then(|value| value.dyn_into().ok())
        .ok_or_else(not_texts)?;
    let texts: Vec<String> = array
        .iter()
        .map(|text| text.as_string())
        .collect::<Option<_>>()
        .ok_or_else(not_texts)?;
    table::install(locale, texts);
    Ok(())
}

/// The page's language, as the server rendered it (`<html lang>`, which leptos_i18n reads too).
#[cfg(feature = "hydrate")]
pub fn page_locale() -> Locale {
    web_sys::window()
        .and_then(|window| window.document())
        .and_then(|document| document.document_element())
        .and_then(|html| html.get_attribute("lang"))
        .and_then(|lang| lang.parse().ok())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_language_has_its_own_file_named_after_its_content() {
        assert_ne!(file_name(Locale::en), file_name(Locale::fr));
        assert!(file_name(Locale::en).starts_with("en.") && file_name(Locale::en).ends_with(".json"));
        assert!(file_name(Locale::fr).starts_with("fr.") && file_name(Locale::fr).ends_with(".json"));
        assert_eq!(by_file_name(file_name(Locale::fr)), Some(Locale::fr));
        assert_eq!(by_file_name("fr.json"), None);
        assert_eq!(url(Locale::en), format!("/texts/{}", file_name(Locale::en)));
    }

    #[test]
    fn the_files_hold_the_texts_the_generated_module_indexes() {
        for locale in [Locale::en, Locale::fr] {
            let texts: Vec<String> = serde_json::from_str(json(locale)).expect("a JSON array of strings");
            // The server's build keeps the texts in the module: the file must list the same, in its order.
            let compiled = match locale {
                Locale::en => crate::i18n::I18nKeys::__get_en_translations__().as_slice(),
                Locale::fr => crate::i18n::I18nKeys::__get_fr_translations__().as_slice(),
            };
            assert_eq!(texts, compiled, "{locale:?}");
        }
        let fr: Vec<String> = serde_json::from_str(json(Locale::fr)).unwrap();
        assert!(fr.iter().any(|text| text == "Carte de l'espace de travail"));
    }
}
