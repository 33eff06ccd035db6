//! Starts the real `cablebot` binary on a free port and talks HTTP to it, as a browser would.

mod common;

use common::{temp_config, Server};
use std::process::Command;

#[test]
fn pages_are_rendered_on_the_server_with_the_navigation_bar() {
    let server = Server::start(&temp_config("pages"));
    for (path, title) in [("/", "Control"), ("/setup", "Setup"), ("/calibration", "Calibration")] {
        let response = server.get(path);
        let (status, html) = (response.status, response.text());
        assert_eq!(status, 200, "{path}");
        assert!(
            html.contains(&format!("<title>{title} · cablebot</title>")),
            "{path}: {html}"
        );
        // The heading's text may be followed by a hydration marker (`<h1>Control<!></h1>`).
        assert!(html.contains(&format!("<h1>{title}<")), "{path}");
        for link in [r#"href="/""#, r#"href="/setup""#, r#"href="/calibration""#] {
            assert!(html.contains(link), "{path} lacks the nav link {link}");
        }
        assert!(html.contains("/pkg/cablebot.wasm"), "{path} loads the hydration bundle");
    }
    assert!(server.terminate().success(), "SIGTERM ends the server cleanly");
}

#[test]
fn the_platform_phones_page_carries_its_texts_in_the_readers_language_and_loads_its_script() {
    let site = temp_config("platform-site").with_file_name("site");
    std::fs::create_dir_all(&site).expect("site folder");
    std::fs::write(site.join("platform.js"), "// the script").expect("script");
    let server = Server::start_args(
        &temp_config("platform-page"),
        &["--site-root", site.to_str().expect("utf-8 path")],
        &[],
    );
    let page = server.get("/platform");
    assert_eq!(page.status, 200);
    let html = page.text();
    assert!(
        html.contains("<title>Phone on the platform · cablebot</title>"),
        "{html}"
    );
    for part in [
        r#"id="platform-start""#,
        r#"src="/platform.js""#,
        r#"data-text="out_of_range""#,
        "{field} = {value} is beyond ±{limit}",
        r#"class="estop""#,
    ] {
        assert!(html.contains(part), "/platform lacks {part}");
    }
    let french = server.request("GET", "/platform", "Accept-Language: fr-FR,fr;q=0.9\r\n", "");
    let html = french.text();
    assert!(
        html.contains("<title>Téléphone sur la plateforme · cablebot</title>"),
        "{html}"
    );
    assert!(html.contains("{field} = {value} dépasse ±{limit}"), "{html}");

    // The script is checked again at every load: after an upgrade no phone keeps yesterday's.
    let script = server.get("/platform.js");
    assert_eq!(script.status, 200);
    assert_eq!(script.text(), "// the script");
    assert!(
        script.head.to_ascii_lowercase().contains("cache-control: no-cache"),
        "{}",
        script.head
    );
}

#[test]
fn unknown_pages_answer_404_inside_the_app() {
    let server = Server::start(&temp_config("404"));
    let response = server.get("/no-such-page");
    assert_eq!(response.status, 404);
    assert!(response.text().contains("Page not found"));
}

#[test]
fn responses_are_compressed_when_the_browser_accepts_it() {
    let server = Server::start(&temp_config("gzip"));
    let response = server.request("GET", "/", "Accept-Encoding: gzip\r\n", "");
    assert_eq!(response.status, 200);
    assert!(
        response.head.to_ascii_lowercase().contains("content-encoding: gzip"),
        "{}",
        response.head
    );
    assert!(!response.text().contains("<title>"), "the body is not plain HTML");
    // And it is the page, gzipped.
    let body = if response
        .head
        .to_ascii_lowercase()
        .contains("transfer-encoding: chunked")
    {
        dechunk(&response.body)
    } else {
        response.body.clone()
    };
    let mut html = String::new();
    std::io::Read::read_to_string(&mut flate2::read::GzDecoder::new(&body[..]), &mut html).expect("a gzip body");
    assert!(html.contains("<title>Control · cablebot</title>"), "{html}");
    assert!(html.contains("/pkg/cablebot.wasm"), "{html}");
}

/// The body of a `Transfer-Encoding: chunked` answer (`<size in hex>\r\n<bytes>\r\n`…, ending with size 0).
fn dechunk(mut raw: &[u8]) -> Vec<u8> {
    let mut body = Vec::new();
    loop {
        let end = raw.windows(2).position(|w| w == b"\r\n").expect("a chunk size line");
        let size_text = String::from_utf8_lossy(&raw[..end]);
        let size =
            usize::from_str_radix(size_text.split(';').next().unwrap_or_default().trim(), 16).expect("a hex size");
        if size == 0 {
            return body;
        }
        body.extend_from_slice(&raw[end + 2..end + 2 + size]);
        raw = &raw[end + 2 + size + 2..];
    }
}

#[test]
fn a_broken_config_file_stops_the_server_with_a_message_naming_the_file() {
    let config = temp_config("broken");
    std::fs::write(&config, "this is = = not toml").expect("written");
    let output = Command::new(env!("CARGO_BIN_EXE_cablebot"))
        .args(["--addr", "127.0.0.1:0", "--config"])
        .arg(&config)
        .output()
        .expect("runs");
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains(&config.display().to_string()), "{stderr}");
    assert!(stderr.contains("not valid"), "{stderr}");
}

#[test]
fn help_explains_every_flag() {
    let output = Command::new(env!("CARGO_BIN_EXE_cablebot"))
        .arg("--help")
        .output()
        .expect("runs");
    assert!(output.status.success());
    let help = String::from_utf8_lossy(&output.stdout);
    // Every flag with the environment variable that can set it instead.
    for (flag, env) in [
        ("--addr", "CABLEBOT_ADDR"),
        ("--config", "CABLEBOT_CONFIG"),
        ("--backend", "CABLEBOT_BACKEND"),
        ("--sim-time-scale", "CABLEBOT_SIM_TIME_SCALE"),
        ("--sim-coil-error-m", "CABLEBOT_SIM_COIL_ERROR_M"),
        ("--site-root", "LEPTOS_SITE_ROOT"),
        ("--site-pkg-dir", "LEPTOS_SITE_PKG_DIR"),
        ("--output-name", "LEPTOS_OUTPUT_NAME"),
    ] {
        let line = help
            .lines()
            .position(|line| line.trim_start().starts_with(flag))
            .unwrap_or_else(|| panic!("--help lacks {flag}:\n{help}"));
        // Its entry runs until the next flag's line.
        let entry: String = help
            .lines()
            .skip(line)
            .take_while({
                let mut first = true;
                move |l| std::mem::take(&mut first) || !l.trim_start().starts_with("--")
            })
            .collect();
        assert!(entry.contains(env), "{flag} does not name {env}:\n{entry}");
    }
    for flag in ["--help", "--version"] {
        assert!(help.contains(flag), "--help lacks {flag}:\n{help}");
    }
    // And nothing the parser knows is left out.
    for argument in <cablebot::cli::Args as clap::CommandFactory>::command().get_arguments() {
        if let Some(long) = argument.get_long() {
            assert!(help.contains(&format!("--{long}")), "--help lacks --{long}:\n{help}");
        }
    }
}
