//! Generates the `i18n` module from locales/en.json and locales/fr.json (leptos_i18n): a missing key in
//! either language is a build error, not a blank label.

use leptos_i18n_build::{Config, ParseOptions, TranslationsInfos};
use std::error::Error;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn Error>> {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=Cargo.toml");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").ok_or("OUT_DIR is not set")?).join("i18n");
    // interpolate_display: sentences with numbers also as plain strings (attributes, notices).
    let options = ParseOptions::default().interpolate_display(true);
    let translations = TranslationsInfos::parse(Config::new("en")?.add_locale("fr")?.parse_options(options))?;
    translations.emit_diagnostics();
    translations.rerun_if_locales_changed();
    translations.generate_i18n_module(out)?;
    Ok(())
}
