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
    assert_eq!(answer.json(), serde_json::json!({ "urls": [format!("http://{addr}")] }));
}
