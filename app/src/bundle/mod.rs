//! The bundle's file names, and the script that loads it.
//!
//! With `hash-files` cargo-leptos names the files after their content (`cablebot.3f9a….wasm`) and writes the
//! hashes to `hash.txt` beside the server binary (`--hash-file` names another). Content-named files can be cached for a year
//! (`immutable`): a new build has new names, and the HTML (never cached) names the new ones at once.

use leptos::prelude::LeptosOptions;
use std::sync::OnceLock;

/// The paths of the bundle's three files as the page names them (`/pkg/cablebot.<hash>.js`, …).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BundleFiles {
    pub js: String,
    pub wasm: String,
    pub css: String,
    /// The loader of the WASM chunks (`/pkg/__wasm_split.<hash>.js`, `cargo leptos build --split`), which the
    /// main script imports.
    pub split: Option<String>,
    /// Whether the loader's name is a content name (`split-content-named: true`, written by the build step
    /// `cablebot-bundle-names`, bundle-names/). cargo-leptos alone names it before writing the chunks' names in,
    /// so that a new build can keep its name: then it is asked for again at every visit (`SPLIT_LOADER_PREFIX`).
    pub split_content_named: bool,
    /// Whether the names carry a content hash (then they may be cached forever).
    pub hashed: bool,
}

/// How the chunks' loader's name starts, in the bundle's folder.
pub const SPLIT_LOADER_PREFIX: &str = "__wasm_split.";

impl BundleFiles {
    /// The names for these options, read once: `hash.txt` beside the running binary when the build hashed the
    /// files, the plain names otherwise.
    pub fn get(options: &LeptosOptions) -> &'static BundleFiles {
        static FILES: OnceLock<BundleFiles> = OnceLock::new();
        FILES.get_or_init(|| {
            let hashes = options
                .hash_files
                .then(|| {
                    // An absolute path stays as it is (`join` replaces the folder).
                    let exe = std::env::current_exe().ok()?;
                    std::fs::read_to_string(exe.parent()?.join(options.hash_file.as_ref())).ok()
                })
                .flatten();
            Self::from_hashes(options, hashes.as_deref())
        })
    }

    /// The names for the contents of a `hash.txt` (`js: …`, `wasm: …`, `css: …` lines), or plain names.
    pub fn from_hashes(options: &LeptosOptions, hashes: Option<&str>) -> BundleFiles {
        let lookup = |kind: &str| {
            hashes?.lines().find_map(|line| {
                let (file, hash) = line.split_once(':')?;
                (file.trim() == kind).then(|| hash.trim().to_string())
            })
        };
        let name = |kind: &str| {
            let base = format!("/{}/{}", options.site_pkg_dir, options.output_name);
            match lookup(kind) {
                Some(hash) => format!("{base}.{hash}.{kind}"),
                None => format!("{base}.{kind}"),
            }
        };
        BundleFiles {
            split: lookup("split").map(|hash| format!("/{}/{SPLIT_LOADER_PREFIX}{hash}.js", options.site_pkg_dir)),
            split_content_named: lookup("split-content-named").as_deref() == Some("true"),
            hashed: ["js", "wasm", "css"].iter().all(|kind| lookup(kind).is_some()),
            js: name("js"),
            wasm: name("wasm"),
            css: name("css"),
        }
    }

    /// The inline module script that loads and starts the bundle, marking `<html data-bundle="failed">` when it
    /// cannot (the page then says so, and its STOP form keeps working).
    pub fn loader(&self) -> String {
        format!(
            "{}({:?},{:?});",
            include_str!("load.js").trim().trim_end_matches(';'),
            self.js,
            self.wasm
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options() -> LeptosOptions {
        LeptosOptions::builder().output_name("cablebot").build()
    }

    #[test]
    fn hashed_names_come_from_the_hash_file() {
        let files = BundleFiles::from_hashes(&options(), Some("js: abc\nwasm: def\ncss: 123\n"));
        assert_eq!(files.js, "/pkg/cablebot.abc.js");
        assert_eq!(files.wasm, "/pkg/cablebot.def.wasm");
        assert_eq!(files.css, "/pkg/cablebot.123.css");
        assert!(files.hashed);
        assert_eq!(files.split, None, "a build without chunks has no chunk loader");
        let split = BundleFiles::from_hashes(&options(), Some("js: abc\nwasm: def\ncss: 123\nsplit: 456\n"));
        assert_eq!(split.split.as_deref(), Some("/pkg/__wasm_split.456.js"));
        assert!(!split.split_content_named, "cargo-leptos's own name for the loader");
        let renamed = BundleFiles::from_hashes(
            &options(),
            Some("js: abc\nwasm: def\ncss: 123\nsplit: 789\nsplit-content-named: true\n"),
        );
        assert!(renamed.split_content_named);
    }

    #[test]
    fn without_a_hash_file_the_names_are_plain_and_not_cacheable() {
        let files = BundleFiles::from_hashes(&options(), None);
        assert_eq!(files.wasm, "/pkg/cablebot.wasm");
        assert!(!files.hashed);
        let partial = BundleFiles::from_hashes(&options(), Some("js: abc\n"));
        assert_eq!(partial.js, "/pkg/cablebot.abc.js");
        assert!(!partial.hashed, "a file without its hash must not be cached forever");
    }

    #[test]
    fn the_loader_names_both_files() {
        let files = BundleFiles::from_hashes(&options(), Some("js: abc\nwasm: def\ncss: 1\n"));
        let script = files.loader();
        assert!(script.contains("\"/pkg/cablebot.abc.js\""), "{script}");
        assert!(script.contains("\"/pkg/cablebot.def.wasm\""), "{script}");
        assert!(script.contains("failed"), "{script}");
    }
}
