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
pub mod sequence_program;
pub mod shell;
pub mod text;
pub mod wire;

// The translations (locales/en.json, locales/fr.json): build.rs generates the `i18n` module.
include!(concat!(env!("OUT_DIR"), "/i18n/mod.rs"));

pub use app::App;
pub use shell::shell;

/// The WASM entry: takes over the server-rendered page in the browser.
#[cfg(feature = "hydrate")]
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn hydrate() {
    console_error_panic_hook::set_once();
    leptos::mount::hydrate_body(App);
}
