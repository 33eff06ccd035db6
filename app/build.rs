//! Generates the `i18n` module from locales/en.json and locales/fr.json (leptos_i18n): a missing key in
//! either language is a build error, not a blank label.
//!
//! Each language's texts are also written as a JSON array (`texts_en.json`, `texts_fr.json` in `OUT_DIR`,
//! named after their content in `texts_names.rs`), which the server sends at `/texts/<name>`. In the browser's
//! build (feature `hydrate`) the generated module is rewritten to read its texts from those arrays at run time
//! (`crate::texts`) instead of carrying both languages as data: the page fetches only its own language, and
//! the other one when someone switches (docs/PERFORMANCE.md, issue 31).

use leptos_i18n_build::{Config, ParseOptions, TranslationsInfos};
use std::error::Error;
use std::hash::{Hash, Hasher};
use std::path::PathBuf;

const LOCALES: [&str; 2] = ["en", "fr"];

fn main() -> Result<(), Box<dyn Error>> {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=Cargo.toml");
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").ok_or("OUT_DIR is not set")?);
    let out = out_dir.join("i18n");
    // interpolate_display: sentences with numbers also as plain strings (attributes, notices).
    let options = ParseOptions::default().interpolate_display(true);
    let translations = TranslationsInfos::parse(Config::new("en")?.add_locale("fr")?.parse_options(options))?;
    translations.emit_diagnostics();
    translations.rerun_if_locales_changed();
    translations.generate_i18n_module(out.clone())?;
    let module_path = out.join("mod.rs");
    let mut module = std::fs::read_to_string(&module_path)?;
    let mut names = String::new();
    for locale in LOCALES {
        let strings = locale_strings(&module, locale)?;
        let json = serde_json::to_string(&strings)?;
        let mut hasher = std::hash::DefaultHasher::new();
        json.hash(&mut hasher);
        let name = format!("{locale}.{:016x}.json", hasher.finish());
        std::fs::write(out_dir.join(format!("texts_{locale}.json")), &json)?;
        names.push_str(&format!("pub const {}: &str = {name:?};\n", locale.to_uppercase()));
    }
    std::fs::write(out_dir.join("texts_names.rs"), names)?;
    if std::env::var_os("CARGO_FEATURE_HYDRATE").is_some() {
        for locale in LOCALES {
            module = texts_at_run_time(&module, locale)?;
        }
        // What read the arrays at compile time reads them when called.
        for (from, to) in [
            ("const I18N_TRANSLATIONS :", "let I18N_TRANSLATIONS :"),
            (
                "const S : & str = l_i18n_crate :: __private :: index_translations",
                "let S : & str = l_i18n_crate :: __private :: index_translations",
            ),
            ("pub const fn ", "pub fn "),
        ] {
            module = module.replace(from, to);
        }
        // The texts' `const`s became `let`s whose names are the generator's.
        module = module.replacen("pub mod i18n {", "pub mod i18n { # ! [allow (non_snake_case)]", 1);
        std::fs::write(&module_path, module)?;
    }
    Ok(())
}

/// Where `locale`'s array of texts is in the generated module: the span of `[ "…" , … ,]` and its length.
fn strings_span(module: &str, locale: &str) -> Result<(usize, usize, usize), Box<dyn Error>> {
    let unit = format!("TranslationUnit for I18nKeys_{locale} {{");
    let start = module
        .find(&unit)
        .ok_or("the generated module has no translation unit")?;
    let declaration = "const STRINGS : & [& str ; ";
    let at = start
        + module[start..]
            .find(declaration)
            .ok_or("no STRINGS in the translation unit")?;
    let count_at = at + declaration.len();
    let count_end = count_at + module[count_at..].find("usize").ok_or("no STRINGS length")?;
    let count: usize = module[count_at..count_end].parse()?;
    let open = count_end + module[count_end..].find("= & [").ok_or("no STRINGS array")?;
    // The array's end: the first `]` outside a string literal.
    let bytes = module.as_bytes();
    let (mut index, mut in_string) = (open + "= & [".len(), false);
    while index < bytes.len() {
        match bytes[index] {
            b'\\' if in_string => index += 1,
            b'"' => in_string = !in_string,
            b']' if !in_string => return Ok((open + "= & ".len(), index + 1, count)),
            _ => {}
        }
        index += 1;
    }
    Err("the STRINGS array does not end".into())
}

/// `locale`'s texts, in the order the generated code indexes them.
fn locale_strings(module: &str, locale: &str) -> Result<Vec<String>, Box<dyn Error>> {
    let (start, end, count) = strings_span(module, locale)?;
    let array: syn::ExprArray = syn::parse_str(&module[start..end])?;
    let strings = array
        .elems
        .iter()
        .map(|element| match element {
            syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(text),
                ..
            }) => Ok(text.value()),
            _ => Err("a text that is not a string literal"),
        })
        .collect::<Result<Vec<_>, _>>()?;
    if strings.len() != count {
        return Err(format!("{locale}: {} texts, the module says {count}", strings.len()).into());
    }
    Ok(strings)
}

/// The module with `locale`'s texts read from `crate::texts` at run time: the array left empty (`""` each) and
/// its accessor a plain function.
fn texts_at_run_time(module: &str, locale: &str) -> Result<String, Box<dyn Error>> {
    let (start, end, count) = strings_span(module, locale)?;
    let module = format!("{}[\"\" ; {count}usize]{}", &module[..start], &module[end..]);
    let getter = format!(
        "pub const fn get_translations () -> & 'static [& 'static str ; {count}usize] {{ < Self as l_i18n_crate :: __private :: fetch_translations :: TranslationUnit > :: STRINGS }}"
    );
    // The accessor in `locale`'s own `impl` (the other language's reads the same when both have as many texts).
    let own = format!("impl I18nKeys_{locale} {{");
    let at = module
        .find(&own)
        .and_then(|start| module[start..].find(&getter).map(|offset| start + offset))
        .ok_or(format!("{locale}: the translations' accessor is not as expected"))?;
    let run_time = format!(
        "pub fn get_translations () -> & 'static [& 'static str ; {count}usize] {{ crate :: texts :: strings :: < {count}usize > (Locale :: {locale}) }}"
    );
    Ok(format!("{}{run_time}{}", &module[..at], &module[at + getter.len()..]))
}
