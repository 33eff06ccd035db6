//! The addresses a phone may open: printed at start under the first line and answered by `GET /api/addresses`.
//! Loopback only here (a server bound to every address would listen on the machine's network); the choice for
//! `0.0.0.0` is unit-tested in `server/src/addresses.rs`.

mod common;

use common::{server_command, temp_config, Server};
use std::io::{BufRead, BufReader};
use std::process::Stdio;

#[test]
fn a_server_on_loopback_says_that_one_address_on_stdout_and_over_the_api() {
    let mut child = server_command(&temp_config("addresses"), &[], &[])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("the server starts");
    let mut stdout = BufReader::new(child.stdout.take().expect("stdout is piped"));
    let mut line = |what: &str| {
        let mut line = String::new();
        stdout.read_line(&mut line).unwrap_or_else(|e| panic!("{what}: {e}"));
        line.trim_end().to_string()
    };
    let first = line("the listening line");
    let addr = first
        .strip_prefix("cablebot listening on http://")
        .unwrap_or_else(|| panic!("unexpected first line {first:?}"))
        .to_string();
    assert_eq!(line("the address to open"), format!("open in a browser: http://{addr}"));

    let server = Server::adopt(child, addr.clone());
    let answer = server.get("/api/addresses");
    assert_eq!(answer.status, 200, "{}", answer.text());
    // Without --tls there is no HTTPS address (tests/tls.rs has them).
    assert_eq!(
        answer.json(),
        serde_json::json!({ "urls": [format!("http://{addr}")], "https_urls": [] })
    );
}

#[test]
fn the_qr_code_of_a_page_at_the_own_address_is_an_svg_and_any_other_link_is_refused() {
    let server = Server::start(&temp_config("addresses-qr"));
    let own = format!("http://{}", server.addr);
    let answer = server.get(&format!("/api/addresses/qr.svg?url={own}/platform"));
    assert_eq!(answer.status, 200, "{}", answer.text());
    let head = answer.head.to_ascii_lowercase();
    assert!(head.contains("content-type: image/svg+xml"), "{}", answer.head);
    assert!(head.contains("cache-control: no-cache"), "{}", answer.head);
    let svg = answer.text();
    assert!(svg.contains("<svg") && svg.contains("<path"), "{svg}");
    // A longer URL needs more modules: the drawing depends on what it encodes.
    let longer = server.get(&format!("/api/addresses/qr.svg?url={own}/platform%2F"));
    assert_eq!(longer.status, 200, "{}", longer.text());
    assert_ne!(longer.text(), svg);

    let refused = |query: &str, field: &str| {
        let answer = server.get(&format!("/api/addresses/qr.svg{query}"));
        assert_eq!(answer.status, 400, "{query}: {}", answer.text());
        let body = answer.json();
        assert_eq!(body["error"], "invalid", "{query}: {body}");
        assert_eq!(body["field"], field, "{query}: {body}");
        body["reason"].as_str().unwrap_or_default().to_string()
    };
    assert!(refused("?url=https://example.com/platform", "url").contains("addresses"));
    assert!(refused(&format!("?url={own}/elsewhere"), "url").contains("not a page"));
    assert!(refused("", "url").contains("missing"));
    refused(&format!("?url={own}&url={own}"), "url");
    refused(&format!("?url={own}&size=9"), "size");
}
