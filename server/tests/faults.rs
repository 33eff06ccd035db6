//! Faults during a motion, injected into the simulated robot (`/api/sim/fault`), and a server killed in the
//! middle of a move: no panic, every coil stopped, the fault named, the configuration intact, the position
//! either known or clearly marked unknown. And many motion requests at the same instant: exactly one runs.
// A test that meets unexpected data should panic with it; helpers outside #[test] functions too.
#![allow(clippy::unwrap_used)]

mod common;

use cablebot::config::{Config, ConfigStore};
use common::{next_motion_event, temp_config, Server};
use serde_json::Value;
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::sync::Barrier;
use std::time::{Duration, Instant};

/// The file as the server would load it on its next start (the same loader and checks).
fn load(path: &Path) -> Config {
    ConfigStore::open(path)
        .unwrap_or_else(|error| panic!("the configuration does not load: {error}"))
        .get()
}

fn without_lengths(mut config: Config) -> Config {
    config.last_lengths = None;
    config
}

/// Every coil is attached and zeroed.
fn all_zeroed(state: &Value) -> bool {
    state["coils"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["status"] == "zeroed")
}

/// Nothing turns and no motion holds the lock.
fn at_rest(state: &Value) -> bool {
    state["motion"].is_null()
        && state["moving"] == false
        && state["coils"]
            .as_array()
            .unwrap()
            .iter()
            .all(|coil| coil["moving"] == false)
}

fn steps(state: &Value) -> Vec<f64> {
    state["coils"]
        .as_array()
        .unwrap()
        .iter()
        .map(|coil| coil["steps"].as_f64().unwrap())
        .collect()
}

/// Stopped for good: the counts are the same two publications later (the monitor publishes at once when a
/// count changes, and every 500 ms at rest).
fn assert_stays_still(server: &Server) {
    let first = server.state();
    let before = steps(&first);
    let from = first["sequence"].as_u64().unwrap();
    let after = server.wait_for("two more publications", Duration::from_secs(10), |s| {
        s["sequence"].as_u64().unwrap() >= from + 2
    });
    assert_eq!(steps(&after), before, "a coil still turns: {after}");
}

/// Starts a long move (several seconds), with a saved position in the configuration beforehand.
fn moving_server(name: &str) -> (Server, std::path::PathBuf, std::io::BufReader<TcpStream>) {
    let config = temp_config(name);
    let server = Server::start(&config);
    assert_eq!(server.post("/api/positions/save", r#"{"name":"desk"}"#).status, 200);
    let events = server.events();
    let still = steps(&server.state());
    let answer = server.post("/api/move", r#"{"target":[0.9,0.9,0.8]}"#);
    assert_eq!(answer.status, 200, "{}", answer.text());
    // Under way: the motion holds the lock and the coils have turned (`moving` alone says whether a shaft
    // turns at this instant; between two setpoints all may rest).
    server.wait_for("the move to turn the coils", Duration::from_secs(10), |s| {
        !s["motion"].is_null() && steps(s) != still
    });
    (server, config, events)
}

#[test]
fn a_coil_that_detaches_mid_move_ends_it_stops_every_coil_and_marks_the_position_unknown() {
    let (server, config, mut events) = moving_server("detach-mid-move");
    let before = load(&config);
    assert_eq!(
        server.post("/api/sim/fault", r#"{"coil":"B","fault":"detach"}"#).status,
        200
    );
    let stopped = next_motion_event(&mut events, "motion_stopped", Duration::from_secs(10));
    let reason = stopped["reason"].as_str().unwrap();
    assert!(reason.contains("coil B: motor not detected"), "{stopped}");
    let state = server.wait_for("every coil at rest", Duration::from_secs(10), at_rest);
    assert_stays_still(&server);
    assert_eq!(state["coils"][1]["status"], "error", "{state}");
    assert_eq!(state["coils"][1]["message"], "motor not detected", "{state}");
    assert!(
        state["position"].is_null(),
        "B's length is unknown, so is the position: {state}"
    );
    assert!(state["lengths"][1].is_null(), "{state}");
    // A new move is refused naming the coil, not "busy": the lock was released.
    let refused = server.post("/api/move", r#"{"target":[1.5,1.5,1.0]}"#);
    assert_eq!(refused.status, 409, "{}", refused.text());
    assert_eq!(refused.json()["error"], "not_ready");
    assert_eq!(refused.json()["field"], "B");
    assert_eq!(
        load(&config),
        before,
        "nothing was written: the lengths were not all known"
    );
}

#[test]
fn a_failed_drive_command_mid_move_ends_it_names_the_coil_and_keeps_the_position() {
    let (server, config, mut events) = moving_server("fail-mid-move");
    let before = load(&config);
    let fault = r#"{"coil":"C","fault":"fail_next","message":"cable snagged"}"#;
    assert_eq!(server.post("/api/sim/fault", fault).status, 200);
    let stopped = next_motion_event(&mut events, "motion_stopped", Duration::from_secs(10));
    assert!(
        stopped["reason"]
            .as_str()
            .unwrap()
            .contains("coil C: communication failed: cable snagged"),
        "{stopped}"
    );
    let state = server.wait_for("every coil at rest", Duration::from_secs(10), at_rest);
    assert_stays_still(&server);
    // Every coil is still attached and zeroed: the position is known, and the cables stopped in step.
    assert!(all_zeroed(&state), "{state}");
    assert!(!state["position"].is_null(), "{state}");
    assert!(state["residual_mm"].as_f64().unwrap() < 1.0, "{state}");
    let after = load(&config);
    assert_eq!(without_lengths(after.clone()), without_lengths(before));
    let remembered = after.last_lengths.expect("the lengths where it stopped are remembered");
    for (file, live) in remembered.iter().zip(state["lengths"].as_array().unwrap()) {
        assert!(
            (file - live.as_f64().unwrap()).abs() < 1e-9,
            "{remembered:?} vs {state}"
        );
    }
    // Only that one command failed: the robot takes orders again.
    assert_eq!(server.post("/api/jog", r#"{"axis":"z","delta":0.02}"#).status, 200);
}

#[test]
fn a_drive_that_answers_slowly_mid_move_ends_it_and_cannot_hold_up_the_emergency_stop() {
    let (server, config, mut events) = moving_server("slow-mid-move");
    let before = load(&config);
    let slow = r#"{"coil":"D","fault":"slow","delay_ms":300}"#;
    assert_eq!(server.post("/api/sim/fault", slow).status, 200);
    let stopped = next_motion_event(&mut events, "motion_stopped", Duration::from_secs(10));
    let reason = stopped["reason"].as_str().unwrap();
    assert!(
        reason.contains("coil D") && reason.contains("did not answer within 100 ms"),
        "{stopped}"
    );
    let state = server.wait_for("every coil at rest", Duration::from_secs(10), at_rest);
    assert_stays_still(&server);
    assert!(!state["position"].is_null(), "{state}");
    assert!(state["residual_mm"].as_f64().unwrap() < 5.0, "{state}");
    assert_eq!(without_lengths(load(&config)), without_lengths(before));

    // A drive that takes 3 s to answer delays the stop's answer by the stop's own wait only (API.md: 250 ms),
    // and is named. The answer waited that long at least, and came long before the drive took the order.
    let slow_for = Duration::from_millis(3000);
    let slower = r#"{"coil":"D","fault":"slow","delay_ms":3000}"#;
    assert_eq!(server.post("/api/sim/fault", slower).status, 200);
    let started = Instant::now();
    let stop = server.post("/api/stop", "");
    let took = started.elapsed();
    eprintln!("the stop answered after {took:?} (a drive 3 s slow)");
    assert_eq!(stop.status, 200, "{}", stop.text());
    assert!(took >= Duration::from_millis(250), "the stop gave up after {took:?}");
    assert!(took < slow_for, "the stop waited for the slow drive: {took:?}");
    let failures = stop.json()["failures"].clone();
    assert_eq!(failures.as_array().map(Vec::len), Some(1), "{failures}");
    assert_eq!(failures[0]["coil"], "D", "{failures}");
    assert_eq!(
        failures[0]["reason"],
        "communication failed: the drive did not take the stop within 250 ms; the order is still on its way",
        "{failures}"
    );
    // … and said as a code, which the page shows in its language.
    assert_eq!(
        failures[0]["said"],
        serde_json::json!({"code": "fault", "fault": {"kind": "stop_not_taken", "ms": 250}}),
        "{failures}"
    );
    // The link is fast again: the robot moves again, once the stop still on its way to D has landed (nothing
    // shows it but the time it was given).
    let fast = r#"{"coil":"D","fault":"slow","delay_ms":0}"#;
    assert_eq!(server.post("/api/sim/fault", fast).status, 200);
    std::thread::sleep((started + slow_for).saturating_duration_since(Instant::now()));
    let jog = server.post("/api/jog", r#"{"axis":"z","delta":0.02}"#);
    assert_eq!(jog.status, 200, "{}", jog.text());
    let mut events = server.events();
    next_motion_event(&mut events, "motion_finished", Duration::from_secs(5));
}

#[test]
fn a_server_killed_mid_move_restarts_with_its_configuration_intact() {
    let config = temp_config("kill-mid-move");
    let server = Server::start_with(&config, 4.0);
    assert_eq!(server.post("/api/positions/save", r#"{"name":"desk"}"#).status, 200);
    let program = r#"{"name":"up and down","source":"move by (0, 0, 0.1)\nwait 1 s\n"}"#;
    assert_eq!(server.post("/api/programs/save", program).status, 200);
    assert_eq!(server.post("/api/jog", r#"{"axis":"x","delta":0.1}"#).status, 200);
    server.wait_until_idle(Duration::from_secs(10));
    let before = load(&config);
    assert!(before.last_lengths.is_some());
    let still = steps(&server.state());
    assert_eq!(server.post("/api/move", r#"{"target":[0.9,0.9,0.8]}"#).status, 200);
    server.wait_for("the move to turn the coils", Duration::from_secs(10), |s| {
        !s["motion"].is_null() && steps(s) != still
    });
    drop(server); // SIGKILL, mid-move.

    assert_eq!(load(&config), before, "the file is the one from before the move");
    let server = Server::start_with(&config, 4.0);
    let state = server.state();
    // The simulated robot starts over, zeroed at home: its position is known (a real robot's boards forget
    // their counts, and every coil would say "not zeroed", with the last lengths offered to restore).
    assert!(all_zeroed(&state), "{state}");
    assert!(!state["position"].is_null(), "{state}");
    assert_eq!(server.get("/api/positions").json()[0]["name"], "desk");
    assert_eq!(server.get("/api/programs").json()[0]["name"], "up and down");
    assert_eq!(server.post("/api/jog", r#"{"axis":"z","delta":0.02}"#).status, 200);
}

/// Opens `count` connections and writes each request but its last byte; when every thread is ready, all
/// send the last byte at once. Returns each answer's status and body.
fn all_at_once(server: &Server, requests: &[(&str, String)]) -> Vec<(u16, Value)> {
    let barrier = Barrier::new(requests.len());
    std::thread::scope(|scope| {
        let handles: Vec<_> = requests
            .iter()
            .map(|(path, body)| {
                let barrier = &barrier;
                scope.spawn(move || {
                    let mut stream = TcpStream::connect(&server.addr).unwrap();
                    stream.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
                    let message = format!(
                        "POST {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\nContent-Type: application/json\r\n\
                         Content-Length: {}\r\n\r\n{body}",
                        server.addr,
                        body.len()
                    );
                    let (head, last) = message.as_bytes().split_at(message.len() - 1);
                    stream.write_all(head).unwrap();
                    stream.flush().unwrap();
                    barrier.wait();
                    stream.write_all(last).unwrap();
                    let mut raw = Vec::new();
                    stream.read_to_end(&mut raw).unwrap();
                    let text = String::from_utf8_lossy(&raw).to_string();
                    let status: u16 = text.split(' ').nth(1).unwrap().parse().unwrap();
                    let body = text.split("\r\n\r\n").nth(1).unwrap_or_default();
                    (status, serde_json::from_str(body).unwrap_or(Value::Null))
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

#[test]
fn of_a_hundred_motions_sent_at_the_same_instant_exactly_one_runs() {
    let server = Server::start(&temp_config("hundred-at-once"));
    assert_eq!(server.post("/api/positions/save", r#"{"name":"home"}"#).status, 200);
    let program = r#"{"name":"dip","source":"move by (0, 0, -0.3)\n"}"#;
    assert_eq!(server.post("/api/programs/save", program).status, 200);
    let mut events = server.events();
    let still = steps(&server.state());
    // Five kinds of motion, twenty of each, interleaved.
    let requests: Vec<(&str, String)> = (0..100)
        .map(|i| match i % 5 {
            0 => (
                "/api/move",
                format!(r#"{{"target":[1.2,1.3,{:.2}]}}"#, 0.8 + 0.001 * i as f64),
            ),
            1 => ("/api/jog", r#"{"axis":"x","delta":-0.3}"#.to_string()),
            2 => ("/api/coil/step", r#"{"coil":"A","turns":2}"#.to_string()),
            3 => ("/api/programs/run", r#"{"name":"dip"}"#.to_string()),
            _ => ("/api/jog/hold", r#"{"axis":"y","direction":1}"#.to_string()),
        })
        .collect();
    let answers = all_at_once(&server, &requests);
    let accepted: Vec<&Value> = answers.iter().filter(|(s, _)| *s == 200).map(|(_, b)| b).collect();
    assert_eq!(accepted.len(), 1, "{answers:?}");
    let running = accepted[0]["motion"].as_str().unwrap();
    for (status, body) in answers.iter().filter(|(status, _)| *status != 200) {
        assert_eq!(*status, 409, "{body}");
        assert_eq!(body["error"], "busy", "{body}");
        assert_eq!(body["moving"], running, "{body}");
    }
    // It moves the robot; then the stop ends it.
    server.wait_for("the motion to move the robot", Duration::from_secs(10), |s| {
        steps(s) != still
    });
    assert_eq!(server.post("/api/stop", "").status, 200);
    server.wait_for("rest", Duration::from_secs(10), at_rest);
    // Every motion event up to the stop: exactly one motion started, the accepted one.
    let mut started = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut line = String::new();
    loop {
        assert!(Instant::now() < deadline, "no motion_stopped event");
        line.clear();
        std::io::BufRead::read_line(&mut events, &mut line).unwrap();
        let Some(event) = line
            .strip_prefix("data: ")
            .and_then(|data| serde_json::from_str::<Value>(data.trim()).ok())
        else {
            continue;
        };
        match event["event"].as_str() {
            Some("motion_started") => started.push(event["motion"].clone()),
            Some("motion_stopped") => break,
            _ => {}
        }
    }
    assert_eq!(started, vec![Value::from(running)]);
}
