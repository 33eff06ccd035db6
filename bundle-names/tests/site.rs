//! The step on a bundle folder shaped like cargo-leptos's (`--split --precompress`, `hash-files`).

use cablebot_bundle_names::names::content_hash;
use cablebot_bundle_names::site::{rename_site, Outcome, CONTENT_NAMED};
use std::io::Read;
use std::path::Path;

const MAIN: &str = "cablebot.m41n.js";
const LOADER: &str = "__wasm_split.l0ad.js";

fn built(folder: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let pkg = folder.join("pkg");
    std::fs::create_dir_all(&pkg).expect("pkg");
    let files = [
        (
            MAIN,
            format!("import*as n from\"./{LOADER}\";export function initSync(){{}}"),
        ),
        (
            LOADER,
            format!("import {{ initSync }} from \"/pkg/{MAIN}\";load('chunk_1.c1.wasm');"),
        ),
        ("chunk_1.c1.wasm", "\0asm".to_string()),
        ("cablebot.w4sm.wasm", "\0asm main".to_string()),
    ];
    for (name, text) in files {
        std::fs::write(pkg.join(name), &text).expect("file");
        for suffix in [".br", ".gz"] {
            std::fs::write(pkg.join(format!("{name}{suffix}")), "compressed").expect("file");
        }
    }
    let hashes = folder.join("hash.txt");
    std::fs::write(&hashes, "js: m41n\nwasm: w4sm\ncss: c55\nmanifest: m4n\nsplit: l0ad\n").expect("list");
    (pkg, hashes)
}

fn value(list: &str, key: &str) -> String {
    list.lines()
        .find_map(|line| line.strip_prefix(&format!("{key}: ")))
        .unwrap_or_else(|| panic!("no {key} in {list}"))
        .to_string()
}

#[test]
fn the_two_scripts_are_renamed_compressed_listed_and_the_old_ones_removed() {
    let folder = tempfile::tempdir().expect("temporary folder");
    let (pkg, hashes) = built(folder.path());
    let Outcome::Renamed { main, loader } = rename_site(&pkg, &hashes).expect("renamed") else {
        panic!("nothing renamed");
    };
    assert_eq!((main.0.as_str(), loader.0.as_str()), (MAIN, LOADER));
    let list = std::fs::read_to_string(&hashes).expect("list");
    assert_eq!(format!("cablebot.{}.js", value(&list, "js")), main.1);
    assert_eq!(format!("__wasm_split.{}.js", value(&list, "split")), loader.1);
    assert_eq!(
        (value(&list, "wasm"), value(&list, "css"), value(&list, "manifest")),
        ("w4sm".into(), "c55".into(), "m4n".into())
    );
    assert!(list.lines().any(|line| line == CONTENT_NAMED), "{list}");

    let main_text = std::fs::read_to_string(pkg.join(&main.1)).expect("new main script");
    assert_eq!(format!("cablebot.{}.js", content_hash(&[&main_text])), main.1);
    assert!(main_text.contains(&format!("./{}", loader.1)));
    let loader_text = std::fs::read_to_string(pkg.join(&loader.1)).expect("new loader");
    assert!(loader_text.contains(&format!("/pkg/{}", main.1)) && loader_text.contains("chunk_1.c1.wasm"));
    for (name, text) in [(&main.1, &main_text), (&loader.1, &loader_text)] {
        let mut brotli = String::new();
        brotli::Decompressor::new(std::fs::File::open(pkg.join(format!("{name}.br"))).expect(".br"), 4096)
            .read_to_string(&mut brotli)
            .expect("brotli");
        let mut gzip = String::new();
        flate2::read::GzDecoder::new(std::fs::File::open(pkg.join(format!("{name}.gz"))).expect(".gz"))
            .read_to_string(&mut gzip)
            .expect("gzip");
        assert_eq!((&brotli, &gzip), (text, text), "{name}");
    }
    for old in [MAIN, LOADER] {
        for suffix in ["", ".br", ".gz"] {
            assert!(
                !pkg.join(format!("{old}{suffix}")).exists(),
                "{old}{suffix} is still there"
            );
        }
    }
    assert!(pkg.join("chunk_1.c1.wasm.br").exists() && pkg.join("cablebot.w4sm.wasm").exists());
    assert_eq!(
        rename_site(&pkg, &hashes),
        Ok(Outcome::AlreadyNamed),
        "a second run changes nothing"
    );
    assert_eq!(std::fs::read_to_string(&hashes).expect("list"), list);
}

#[test]
fn a_build_without_chunks_is_left_as_it_is() {
    let folder = tempfile::tempdir().expect("temporary folder");
    let (pkg, hashes) = built(folder.path());
    std::fs::write(&hashes, "js: m41n\nwasm: w4sm\ncss: c55\n").expect("list");
    assert_eq!(rename_site(&pkg, &hashes), Ok(Outcome::NoChunks));
    assert!(pkg.join(MAIN).exists() && pkg.join(LOADER).exists());
}

#[test]
fn a_file_that_names_a_renamed_script_stops_the_step_before_it_changes_anything() {
    let folder = tempfile::tempdir().expect("temporary folder");
    let (pkg, hashes) = built(folder.path());
    std::fs::write(pkg.join("other.js"), format!("import \"./{LOADER}\"")).expect("file");
    let list = std::fs::read_to_string(&hashes).expect("list");
    let refusal = rename_site(&pkg, &hashes).expect_err("another file names the loader");
    assert!(refusal.contains("other.js") && refusal.contains(LOADER), "{refusal}");
    assert_eq!(std::fs::read_to_string(&hashes).expect("list"), list);
    assert!(pkg.join(MAIN).exists() && pkg.join(LOADER).exists());
}

#[test]
fn a_missing_script_is_named() {
    let folder = tempfile::tempdir().expect("temporary folder");
    let (pkg, hashes) = built(folder.path());
    std::fs::remove_file(pkg.join(LOADER)).expect("remove");
    let refusal = rename_site(&pkg, &hashes).expect_err("no loader");
    assert!(refusal.contains(LOADER), "{refusal}");
}
