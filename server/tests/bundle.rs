//! What a phone downloads: content-named bundle files cached for good, compressed once at build time, pages
//! always checked again; and the STOP button's plain form, which works before (or without) the bundle.

mod common;

use common::{next_motion_event, temp_config, Server};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// A built site as `cargo leptos build --release --precompress` with `hash-files` leaves it, in a temporary
/// folder: the three files under content names, `.br` and `.gz` beside them, the WASM chunks and their loader
/// (`--split`), and the hash list.
fn built_site(name: &str) -> (PathBuf, PathBuf) {
    let root = temp_config(name).with_file_name("site");
    let pkg = root.join("pkg");
    std::fs::create_dir_all(&pkg).expect("pkg folder");
    for (file, body) in [
        ("cablebot.h1js.js", "export default async function init() {}"),
        ("cablebot.h2wasm.wasm", "\0asm not really"),
        ("cablebot.h3css.css", "body { color: black }"),
        (
            "__wasm_split.h4split.js",
            "export const load = 'split_control_maths.h5chunk.wasm';",
        ),
        ("split_control_maths.h5chunk.wasm", "\0asm a chunk"),
    ] {
        std::fs::write(pkg.join(file), body).expect("bundle file");
        // Stand-ins for the build's compressed copies: the server must send these bytes as they are.
        std::fs::write(pkg.join(format!("{file}.br")), format!("brotli of {file}")).expect("br file");
        std::fs::write(pkg.join(format!("{file}.gz")), format!("gzip of {file}")).expect("gz file");
    }
    let hashes = root.join("hash.txt");
    std::fs::write(&hashes, "js: h1js\nwasm: h2wasm\ncss: h3css\nsplit: h4split\n").expect("hash file");
    (root, hashes)
}

fn start(name: &str, site: &Path, hashes: &Path) -> Server {
    // A folder of its own: `temp_config` empties the one it names, and the site lives in `built_site`'s.
    Server::start_args(
        &temp_config(&format!("{name}-server")),
        &[
            "--site-root",
            site.to_str().expect("utf-8 path"),
            "--hash-file",
            hashes.to_str().expect("utf-8 path"),
        ],
        &[],
    )
}

fn header<'a>(response: &'a common::Response, name: &str) -> Option<&'a str> {
    response.head.lines().find_map(|line| {
        let (key, value) = line.split_once(':')?;
        key.trim().eq_ignore_ascii_case(name).then(|| value.trim())
    })
}

#[test]
fn pages_name_the_content_hashed_files_and_are_never_taken_from_a_cache_unchecked() {
    let (site, hashes) = built_site("hashed-pages");
    let server = start("hashed-pages", &site, &hashes);
    for path in ["/", "/setup", "/calibration"] {
        let page = server.get(path);
        assert_eq!(page.status, 200, "{path}");
        let html = page.text();
        for file in [
            "/pkg/cablebot.h1js.js",
            "/pkg/cablebot.h2wasm.wasm",
            "/pkg/cablebot.h3css.css",
        ] {
            assert!(html.contains(file), "{path} does not name {file}");
        }
        assert!(!html.contains("/pkg/cablebot.wasm"), "{path} names the unhashed bundle");
        assert_eq!(
            header(&page, "cache-control"),
            Some("no-cache"),
            "{path}: {}",
            page.head
        );
    }
}

#[test]
fn bundle_files_are_cached_for_a_year_and_sent_as_the_build_compressed_them() {
    let (site, hashes) = built_site("hashed-files");
    let server = start("hashed-files", &site, &hashes);
    let wasm = server.request("GET", "/pkg/cablebot.h2wasm.wasm", "Accept-Encoding: gzip, br\r\n", "");
    assert_eq!(wasm.status, 200, "{}", wasm.head);
    assert_eq!(
        header(&wasm, "cache-control"),
        Some("public, max-age=31536000, immutable")
    );
    assert_eq!(header(&wasm, "content-encoding"), Some("br"), "{}", wasm.head);
    assert_eq!(
        wasm.text(),
        "brotli of cablebot.h2wasm.wasm",
        "the build's file, not compressed again"
    );

    let js = server.request("GET", "/pkg/cablebot.h1js.js", "Accept-Encoding: gzip\r\n", "");
    assert_eq!(header(&js, "content-encoding"), Some("gzip"), "{}", js.head);
    assert_eq!(js.text(), "gzip of cablebot.h1js.js");

    let plain = server.request("GET", "/pkg/cablebot.h3css.css", "", "");
    assert_eq!(header(&plain, "content-encoding"), None, "{}", plain.head);
    assert_eq!(plain.text(), "body { color: black }");

    // Yesterday's name after an upgrade: not found, and that answer is not kept for a year.
    let gone = server.get("/pkg/cablebot.wasm");
    assert_eq!(gone.status, 404);
    assert_ne!(
        header(&gone, "cache-control"),
        Some("public, max-age=31536000, immutable")
    );
}

#[test]
fn the_chunks_loader_is_checked_at_every_visit_and_the_chunks_are_kept() {
    let (site, hashes) = built_site("split-files");
    let server = start("split-files", &site, &hashes);
    // Asked for with the page's other files, not once the main script has arrived.
    assert!(server
        .get("/")
        .text()
        .contains(r#"<link rel="modulepreload" href="/pkg/__wasm_split.h4split.js""#));
    // cargo-leptos's name for it does not change when the chunks it names do: a cached one could name
    // yesterday's chunks.
    let loader = server.get("/pkg/__wasm_split.h4split.js");
    assert_eq!(loader.status, 200, "{}", loader.head);
    assert_eq!(header(&loader, "cache-control"), Some("no-cache"));
    let chunk = server.get("/pkg/split_control_maths.h5chunk.wasm");
    assert_eq!(chunk.status, 200, "{}", chunk.head);
    assert_eq!(
        header(&chunk, "cache-control"),
        Some("public, max-age=31536000, immutable")
    );
}

#[test]
fn a_chunks_loader_named_after_its_content_is_kept_for_good() {
    let (site, hashes) = built_site("split-named");
    // As the build step after cargo-leptos (bundle-names/) leaves the list.
    std::fs::write(
        &hashes,
        "js: h1js\nwasm: h2wasm\ncss: h3css\nsplit: h4split\nsplit-content-named: true\n",
    )
    .expect("hash file");
    let server = start("split-named", &site, &hashes);
    let loader = server.get("/pkg/__wasm_split.h4split.js");
    assert_eq!(loader.status, 200, "{}", loader.head);
    assert_eq!(
        header(&loader, "cache-control"),
        Some("public, max-age=31536000, immutable")
    );
}

#[test]
fn without_hashes_the_bundle_keeps_its_names_and_is_checked_on_every_load() {
    let (site, _) = built_site("plain-files");
    std::fs::write(site.join("pkg/cablebot.wasm"), "\0asm plain").expect("plain wasm");
    let server = start("plain-files", &site, &site.join("no-such-hash.txt"));
    assert!(server.get("/").text().contains("/pkg/cablebot.wasm"));
    let wasm = server.get("/pkg/cablebot.wasm");
    assert_eq!(wasm.status, 200);
    assert_eq!(header(&wasm, "cache-control"), Some("no-cache"));
}

#[test]
fn the_stop_form_stops_a_move_and_sends_the_browser_back_to_its_page() {
    let server = Server::start(&temp_config("stop-form"));
    let mut events = server.events();
    let started = server.post("/api/move", r#"{"target": [0.2, 0.0, 0.0], "relative": true}"#);
    assert_eq!(started.status, 200, "{}", started.text());
    server.wait_for("the move to start", Duration::from_secs(20), |state| {
        state["moving"] == true
    });
    // What a browser sends for `<form method="post">` with one button and no fields.
    let stop = server.request_raw(
        "POST",
        "/api/stop",
        &format!(
            "Content-Type: application/x-www-form-urlencoded\r\nOrigin: http://{0}\r\nReferer: http://{0}/setup\r\n",
            server.addr
        ),
        b"",
    );
    assert_eq!(stop.status, 303, "{}", stop.head);
    assert_eq!(header(&stop, "location"), Some("/setup"));
    next_motion_event(&mut events, "motion_stopped", Duration::from_secs(20));
    server.wait_for("the robot to stand still", Duration::from_secs(20), |state| {
        state["moving"] == false
    });
    // A script still gets JSON.
    let scripted = server.post("/api/stop", "");
    assert_eq!(scripted.status, 200);
    assert_eq!(scripted.json()["stopped"], true);
}

#[test]
fn the_page_renders_the_stop_form_and_the_bundle_notes() {
    let server = Server::start(&temp_config("stop-form-html"));
    let html = server.get("/").text();
    // The opening tag of the form whose class is the STOP's (other forms come before it on the page).
    let form = html
        .split("<form ")
        .filter_map(|form| form.split('>').next())
        .find(|tag| tag.contains("estop-form"))
        .expect("the STOP form");
    assert!(
        form.contains(r#"method="post""#) && form.contains(r#"action="/api/stop""#),
        "{form}"
    );
    assert!(
        html.contains(r#"type="submit" id="estop""#),
        "the STOP button submits the form"
    );
    assert!(html.contains(r#"id="bundle-loading""#) && html.contains(r#"id="bundle-failed""#));
    assert!(html.contains("data-bundle"), "the loader marks a failed bundle");
}

#[test]
fn a_page_names_only_its_language_texts_which_are_kept_for_a_year() {
    use cablebot_app::i18n::Locale;
    use cablebot_app::texts;
    let server = Server::start(&temp_config("texts-files"));
    for (accept, mine, other) in [
        ("en-GB,en;q=0.9", Locale::en, Locale::fr),
        ("fr-FR,fr;q=0.9", Locale::fr, Locale::en),
    ] {
        let page = server.request("GET", "/", &format!("Accept-Language: {accept}\r\n"), "");
        let html = page.text();
        assert!(
            html.contains(&texts::url(mine)),
            "{accept}: the page does not name {}",
            texts::url(mine)
        );
        assert!(
            !html.contains(&texts::url(other)),
            "{accept}: the page names the other language's texts"
        );
    }
    // The remembered choice wins over the browser's languages, as for the page's words.
    let page = server.request("GET", "/", "Accept-Language: en\r\nCookie: i18n_pref_locale=fr\r\n", "");
    assert!(page.text().contains(&texts::url(Locale::fr)));

    for locale in [Locale::en, Locale::fr] {
        let answer = server.request("GET", &texts::url(locale), "", "");
        assert_eq!(answer.status, 200, "{}", answer.head);
        assert_eq!(
            header(&answer, "cache-control"),
            Some("public, max-age=31536000, immutable")
        );
        assert!(header(&answer, "content-type")
            .unwrap_or_default()
            .starts_with("application/json"));
        let strings: Vec<String> = serde_json::from_str(&answer.text()).expect("a JSON array of texts");
        assert_eq!(answer.text(), texts::json(locale));
        assert!(strings.len() > 900, "{locale:?}: {} texts", strings.len());
        let compressed = server.request("GET", &texts::url(locale), "Accept-Encoding: gzip, br\r\n", "");
        assert_eq!(
            header(&compressed, "content-encoding"),
            Some("br"),
            "{}",
            compressed.head
        );
        // Brotli'd at the bundle's quality: what the browser reads back is the same texts.
        let mut read_back = String::new();
        std::io::Read::read_to_string(
            &mut brotli::Decompressor::new(compressed.body.as_slice(), 4096),
            &mut read_back,
        )
        .expect("brotli");
        assert_eq!(read_back, texts::json(locale));
        assert!(
            compressed.body.len() * 3 < read_back.len(),
            "{} bytes brotli'd",
            compressed.body.len()
        );
    }
    // A name from another build: not found, and that answer is not kept.
    let gone = server.request("GET", "/texts/fr.0000000000000000.json", "", "");
    assert_eq!(gone.status, 404);
    assert_eq!(header(&gone, "cache-control"), Some("no-store"));
}
