//! cablebot's web layer: the Leptos app rendered on the server and hydrated in the browser.
pub mod app;
pub mod bundle;
pub mod client;
pub mod components;
pub mod format;
pub mod geometry_said;
pub mod json;
pub mod language;
pub mod live;
pub mod page;
pub mod pages;
pub mod program_said;
pub mod said;
pub mod shell;
pub mod text;
pub mod texts;
pub mod wire;

// The translations (locales/en.json, locales/fr.json): build.rs generates the `i18n` module.
include!(concat!(env!("OUT_DIR"), "/i18n/mod.rs"));

pub use app::App;
pub use shell::shell;

/// The WASM entry: takes over the server-rendered page in the browser. Setup's and Calibration's code is a chunk
/// of its own (`pages::lazy_pages`), fetched first with the page's language's texts (`texts`); if either cannot be,
/// the promise fails and the page says that its program did not load (`bundle/load.js`), its STOP form still
/// working.
#[cfg(feature = "hydrate")]
#[wasm_bindgen::prelude::wasm_bindgen]
pub async fn hydrate() -> Result<(), wasm_bindgen::JsValue> {
    console_error_panic_hook::set_once();
    // The page's texts (preloaded by its head) and its page's chunk, both before hydrating.
    let (texts, page) = futures::join!(
        texts::load(texts::page_locale()),
        pages::lazy_pages::preload(page::Page::current())
    );
    texts.map_err(|error| wasm_bindgen::JsValue::from_str(&error))?;
    page.map_err(|error| wasm_bindgen::JsValue::from_str(&error.to_string()))?;
    leptos::mount::hydrate_body(App);
    Ok(())
}
