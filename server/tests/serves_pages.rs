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
    for flag in [
        "--addr",
        "--config",
        "--site-root",
        "--site-pkg-dir",
        "--output-name",
        "LEPTOS_SITE_ROOT",
    ] {
        assert!(help.contains(flag), "--help lacks {flag}:\n{help}");
    }
}
