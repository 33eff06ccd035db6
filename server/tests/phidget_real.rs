//! The release server — `make build`'s one build, the Phidget backend built in and linked against Phidgets' REAL
//! libphidget22, which it finds beside itself — started with `--backend phidget` and no board attached: every
//! coil says "motor not detected", every motion is refused naming its coil, STOP is still taken, nothing
//! panics. It needs that build, so it is ignored by a plain `cargo test`; `make api-release` runs it:
//! `CABLEBOT_SERVER=target/release/cablebot cargo test -p cablebot --test phidget_real -- --ignored`.
//! (The install test checks the same of the installed package, as root; this runs for everyone.)

mod common;

use common::{server_binary, server_command, temp_config, Server};
use std::io::{BufRead, BufReader};
use std::process::Stdio;
use std::time::{Duration, Instant};

#[test]
#[ignore = "needs the release build with the Phidget backend: CABLEBOT_SERVER=… (make api-release)"]
fn four_coils_without_boards_report_motor_not_detected() {
    assert!(
        std::env::var_os("CABLEBOT_SERVER").is_some(),
        "set CABLEBOT_SERVER to the release build (make api-release)"
    );
    let config = temp_config("phidget-real");
    // A short wait for each missing board, so the start is quick.
    std::fs::write(&config, "[phidget]\nopen_timeout_ms = 300\n").expect("config written");
    let log = config.with_file_name("stderr.log");
    let start = Instant::now();
    let mut child = server_command(&config, &["--backend", "phidget"], &[("NO_COLOR", "1")])
        .stdout(Stdio::piped())
        .stderr(std::fs::File::create(&log).expect("log file"))
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", server_binary().display()));
    let mut line = String::new();
    BufReader::new(child.stdout.take().expect("stdout is piped"))
        .read_line(&mut line)
        .expect("the server prints its address");
    let stderr = || without_colours(&std::fs::read_to_string(&log).unwrap_or_default());
    let addr = line
        .trim()
        .strip_prefix("cablebot listening on http://")
        .unwrap_or_else(|| panic!("the Phidget backend did not start: {line:?}\n{}", stderr()))
        .to_string();
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "the start took {:?}",
        start.elapsed()
    );
    let server = Server::adopt(child, addr);

    let state = server.state();
    let coils = state["coils"].as_array().expect("coils");
    assert_eq!(coils.len(), 4, "{state}");
    for coil in coils {
        assert_eq!(coil["status"], "error", "{coil}");
        assert_eq!(coil["message"], "motor not detected", "{coil}");
    }
    // Every coil refuses to turn, by its own name; a move is refused at the first coil.
    for name in ["A", "B", "C", "D"] {
        let turned = server.post("/api/coil/step", &format!(r#"{{"coil": "{name}", "turns": 0.5}}"#));
        assert_eq!(turned.status, 409, "{name}: {}", turned.text());
        assert_eq!(
            (turned.json()["error"].clone(), turned.json()["field"].clone()),
            ("not_ready".into(), name.into()),
            "{name}: {}",
            turned.text()
        );
    }
    let moved = server.post("/api/move", r#"{"target": [1.5, 1.5, 1.0]}"#);
    assert_eq!(moved.status, 409, "{}", moved.text());
    assert_eq!(moved.json()["field"], "A", "{}", moved.text());
    let stopped = server.post("/api/stop", "{}");
    assert_eq!(stopped.status, 200, "STOP is always taken: {}", stopped.text());
    assert_eq!(server.get("/").status, 200);
    drop(server);
    let stderr = stderr();
    for name in ["A", "B", "C", "D"] {
        assert!(
            stderr.contains(&format!("motor not detected coil={name}")),
            "the start did not say coil {name}'s motor is missing:\n{stderr}"
        );
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// The log without its terminal colours (`ESC [ … m`), for plain text searches.
fn without_colours(log: &str) -> String {
    let mut plain = String::with_capacity(log.len());
    let mut chars = log.chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            chars.by_ref().find(|&c| c == 'm');
        } else {
            plain.push(c);
        }
    }
    plain
}
