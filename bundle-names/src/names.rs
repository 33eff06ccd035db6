//! The two scripts that name each other, renamed after their content.
//!
//! cargo-leptos names every bundle file after its content, but it names the WASM chunks' loader
//! (`__wasm_split.<hash>.js`) before it writes the chunks' names into it: a new build with new chunks can keep
//! the loader's name, so the loader cannot be cached for good. And the two scripts import each other (the main
//! script imports the loader; the loader imports the main script's `initSync`), so neither can simply be hashed
//! last. The cycle is broken by naming the loader after what decides both files: the loader and the main script
//! with their references to each other masked. Then the main script, which now names that loader, is named
//! after its own final content, and the loader names it. Same names, same contents: each name is a content name.
//!
//! Only the scripts' imports (`from "./…"`, `import("…")`) are renamed. The main script also uses the loader's
//! old name as a key of the WASM module's imports: that is the module name the main WASM file asks for (its
//! import section), not a file, and it stays.

use base64::Engine;
use sha2::{Digest, Sha256};

/// How the chunks' loader's name starts (`cargo leptos build --split`).
pub const LOADER_PREFIX: &str = "__wasm_split.";

/// Stand-ins for the names while the names are computed (a NUL never appears in a script).
const MAIN_MARK: &str = "\u{0}main script\u{0}";
const LOADER_MARK: &str = "\u{0}chunks' loader\u{0}";

/// A script: its file name in the bundle's folder and its text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Script {
    pub name: String,
    pub text: String,
}

/// The two scripts renamed: the main script (`<output>.<hash>.js`) and the chunks' loader.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Renamed {
    pub main: Script,
    pub loader: Script,
}

/// A content hash as cargo-leptos writes them: 16 bytes, URL-safe base64 without padding (22 characters).
pub fn content_hash(parts: &[&str]) -> String {
    let mut digest = Sha256::new();
    for part in parts {
        // Each part's length first, so that no two lists of parts hash alike.
        digest.update((part.len() as u64).to_le_bytes());
        digest.update(part.as_bytes());
    }
    base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(&digest.finalize()[..16])
}

/// `main` (`<output>.<hash>.js`) and `loader` (`__wasm_split.<hash>.js`), renamed after their content.
/// Refused, naming the file, when either does not name the other: then this is not a build with chunks.
pub fn rename(main: &Script, loader: &Script) -> Result<Renamed, String> {
    let (output, _) = main
        .name
        .split_once('.')
        .ok_or_else(|| format!("{}: not a bundle file name (<output>.<hash>.js)", main.name))?;
    if !loader.name.starts_with(LOADER_PREFIX) {
        return Err(format!(
            "{}: not the chunks' loader ({LOADER_PREFIX}<hash>.js)",
            loader.name
        ));
    }
    let main_masked = imports_renamed(&main.text, &loader.name, LOADER_MARK);
    if main_masked == main.text {
        return Err(format!("{}: does not import {}", main.name, loader.name));
    }
    let loader_masked = imports_renamed(&loader.text, &main.name, MAIN_MARK);
    if loader_masked == loader.text {
        return Err(format!("{}: does not import {}", loader.name, main.name));
    }
    let loader_name = format!("{LOADER_PREFIX}{}.js", content_hash(&[&loader_masked, &main_masked]));
    let main_text = main_masked.replace(LOADER_MARK, &loader_name);
    let main_name = format!("{output}.{}.js", content_hash(&[&main_text]));
    let loader_text = loader_masked.replace(MAIN_MARK, &main_name);
    Ok(Renamed {
        main: Script {
            name: main_name,
            text: main_text,
        },
        loader: Script {
            name: loader_name,
            text: loader_text,
        },
    })
}

/// `text` with the file `old` renamed `new` where it is imported: inside a quoted path (`"./old"`,
/// `"/pkg/old"`) that follows `from` or `import`. Any other mention of the name is left as it is.
fn imports_renamed(text: &str, old: &str, new: &str) -> String {
    let mut renamed = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(old) {
        let (before, after) = rest.split_at(at);
        let path_start = before.trim_end_matches(|c: char| c.is_ascii_alphanumeric() || "./_-".contains(c));
        let imported = path_start
            .strip_suffix(['"', '\''])
            .map(|code| code.trim_end().trim_end_matches('(').trim_end())
            .is_some_and(|code| code.ends_with("from") || code.ends_with("import"))
            && after[old.len()..].starts_with(['"', '\'']);
        renamed.push_str(before);
        renamed.push_str(if imported { new } else { old });
        rest = &after[old.len()..];
    }
    renamed.push_str(rest);
    renamed
}

/// The hash in a bundle file's name (`cablebot.<hash>.js` → `<hash>`).
pub fn hash_of(name: &str) -> Option<&str> {
    let stem = name.strip_suffix(".js")?;
    stem.rsplit_once('.').map(|(_, hash)| hash)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn built(chunk: &str, glue: &str) -> (Script, Script) {
        let main = Script {
            name: "cablebot.mainHashFromCargoLeptos.js".into(),
            text: format!(
                "import*as n from\"./__wasm_split.loaderHashBefore.js\";const imports={{\"./__wasm_split.loaderHashBefore.js\":n}};{glue}"
            ),
        };
        let loader = Script {
            name: "__wasm_split.loaderHashBefore.js".into(),
            text: format!("import {{ initSync }} from \"/pkg/cablebot.mainHashFromCargoLeptos.js\";load('{chunk}');"),
        };
        (main, loader)
    }

    /// The two scripts of a build whose loader names `chunk` and whose main script ends with `glue`, renamed.
    fn renamed(chunk: &str, glue: &str) -> Renamed {
        let (main, loader) = built(chunk, glue);
        rename(&main, &loader).expect("renamed")
    }

    #[test]
    fn each_script_names_the_other_by_its_new_name() {
        let (main, loader) = built("chunk_1.aaa.wasm", "export function initSync(){}");
        let renamed = rename(&main, &loader).expect("renamed");
        assert!(renamed
            .main
            .text
            .contains(&format!("from\"./{}\"", renamed.loader.name)));
        assert!(renamed
            .loader
            .text
            .contains(&format!("from \"/pkg/{}\"", renamed.main.name)));
        assert!(!renamed.loader.text.contains(main.name.as_str()));
        // The WASM module asks for its imports under the loader's old name: that key stays.
        assert!(renamed.main.text.contains("{\"./__wasm_split.loaderHashBefore.js\":n}"));
        assert!(!renamed.main.text.contains("from\"./__wasm_split.loaderHashBefore.js\""));
        assert!(renamed.main.name.starts_with("cablebot.") && renamed.loader.name.starts_with(LOADER_PREFIX));
        assert_eq!(hash_of(&renamed.loader.name).map(str::len), Some(22));
    }

    #[test]
    fn the_main_script_is_named_after_its_final_text() {
        let renamed = renamed("chunk_1.aaa.wasm", "export function initSync(){}");
        assert_eq!(
            hash_of(&renamed.main.name),
            Some(content_hash(&[&renamed.main.text]).as_str())
        );
    }

    #[test]
    fn new_chunks_rename_the_loader_and_the_main_script_that_imports_it() {
        let before = renamed("chunk_1.aaa.wasm", "export function initSync(){}");
        // cargo-leptos keeps the loader's name when only the chunks change: that is what this step is for.
        let after = renamed("chunk_1.bbb.wasm", "export function initSync(){}");
        assert_ne!(before.loader.name, after.loader.name);
        assert_ne!(before.main.name, after.main.name);
    }

    #[test]
    fn a_new_main_script_renames_the_loader_that_imports_it() {
        let before = renamed("chunk_1.aaa.wasm", "export function initSync(){}");
        let after = renamed("chunk_1.aaa.wasm", "export function initSync(){ return 2 }");
        assert_ne!(before.main.name, after.main.name);
        assert_ne!(
            before.loader.name, after.loader.name,
            "the loader's text names the new main script"
        );
    }

    #[test]
    fn the_same_build_gets_the_same_names() {
        let first = renamed("chunk_1.aaa.wasm", "export function initSync(){}");
        assert_eq!(renamed("chunk_1.aaa.wasm", "export function initSync(){}"), first);
    }

    #[test]
    fn only_imports_are_renamed() {
        let text =
            r#"import*as n from"./a.js";import { x } from './a.js';import("/pkg/a.js");const k={"./a.js":n};// a.js"#;
        assert_eq!(
            imports_renamed(text, "a.js", "b.js"),
            r#"import*as n from"./b.js";import { x } from './b.js';import("/pkg/b.js");const k={"./a.js":n};// a.js"#
        );
    }

    #[test]
    fn scripts_that_do_not_name_each_other_are_refused_by_name() {
        let (main, mut loader) = built("chunk_1.aaa.wasm", "");
        loader.text = "load('chunk_1.aaa.wasm')".into();
        let refusal = rename(&main, &loader).expect_err("no import of the main script");
        assert!(
            refusal.contains("__wasm_split.loaderHashBefore.js") && refusal.contains("does not import"),
            "{refusal}"
        );
        let plain = Script {
            name: "cablebot.abc.js".into(),
            text: "export {}".into(),
        };
        assert!(rename(&plain, &built("c", "").1)
            .expect_err("no loader")
            .contains("cablebot.abc.js"));
    }
}
