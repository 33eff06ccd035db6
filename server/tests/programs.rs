#![allow(clippy::unwrap_used)]

//! Reactive programs on the simulated robot, through the API as a page or a script uses it: refusals that name
//! the line and change nothing, one motion holding the lock, strong abort by a button and by a bump, the
//! emergency stop ending everything, and the instants on the event stream.

mod common;

use common::{next_motion_event, temp_config, Server};
use serde_json::json;
use std::time::Duration;

fn x(state: &serde_json::Value) -> f64 {
    state["position"][0].as_f64().unwrap()
}

fn run(server: &Server, source: &str) -> common::Response {
    server.post("/api/programs/run", &json!({ "source": source }).to_string())
}

/// Waits until the program is no longer running; returns how it ended.
fn ended(server: &Server, limit: Duration) -> serde_json::Value {
    let state = server.wait_for("the program's end", limit, |s| s["program"]["running"] == false);
    state["program"]["ended"].clone()
}

#[test]
fn a_program_that_cannot_run_is_refused_with_its_line_and_nothing_moves() {
    let server = Server::start(&temp_config("program-refused"));
    let before = server.state();
    let checked = server
        .post(
            "/api/programs/check",
            &json!({"source": "wait 1 s\nabort { move to (1, 1, 1) } whne bump"}).to_string(),
        )
        .json();
    assert_eq!(checked["ok"], false, "{checked}");
    let first = &checked["diagnostics"][0];
    assert_eq!(
        (first["span"]["start"]["line"].as_u64(), first["code"]["code"].as_str()),
        (Some(2), Some("expected")),
        "{checked}"
    );

    let refused = run(&server, "loop { emit x }");
    assert_eq!(
        (refused.status, refused.json()["field"].as_str()),
        (400, Some("source")),
        "{}",
        refused.text()
    );
    let said = &refused.json()["said"];
    assert_eq!(said["code"], "program_invalid", "{said}");
    assert_eq!(said["diagnostics"][0]["code"]["code"], "instantaneous_loop", "{said}");
    // The same refusal in words: the line and the column.
    assert!(
        refused.json()["reason"].as_str().unwrap().contains("line 1, column 1"),
        "{}",
        refused.text()
    );

    // A target outside the workspace, on line 3: refused before anything moves, naming the line.
    let outside = run(&server, "move to (1.5, 1.5, 0.9)\nwait 1 s\nmove to (1.5, 1.5, -2)");
    assert_eq!(outside.status, 400, "{}", outside.text());
    let said = &outside.json()["said"];
    assert_eq!(
        (said["code"].as_str(), said["line"].as_u64()),
        (Some("in_line"), Some(3)),
        "{said}"
    );
    assert_eq!(said["said"]["code"], "workspace_refused", "{said}");
    let unknown = run(&server, r#"go "nowhere""#);
    assert_eq!(
        unknown.json()["said"]["said"]["code"],
        "no_saved_position",
        "{}",
        unknown.text()
    );

    let after = server.state();
    assert_eq!(before["position"], after["position"]);
    assert!(after["program"].is_null() && after["motion"].is_null(), "{after}");
    assert_eq!(server.post("/api/programs/abort", "").status, 409, "nothing to abort");
}

#[test]
fn a_button_aborts_the_square_tour_at_once_and_the_then_block_brings_it_home() {
    let server = Server::start(&temp_config("program-square"));
    let mut events = server.events();
    let square = &server.get("/api/programs/examples").json()[0];
    assert_eq!(square["id"], "square_tour");
    let started = run(&server, square["en"].as_str().unwrap());
    assert_eq!(started.status, 200, "{}", started.text());
    // One motion at a time: the program holds the lock.
    let state = server.wait_for("the first line", Duration::from_secs(10), |s| s["moving"] == true);
    assert_eq!(state["program"]["buttons"], json!(["red"]), "{state}");
    let busy = server.post("/api/move", r#"{"target":[1.5,1.4,1.0]}"#);
    assert_eq!(
        (busy.status, busy.json()["error"].as_str()),
        (409, Some("busy")),
        "{}",
        busy.text()
    );
    assert_eq!(server.post("/api/programs/button", r#"{"button":"blue"}"#).status, 400);

    // Well under way to the first corner (1.2, 1.2, 1.0), the red button.
    server.wait_for("half way", Duration::from_secs(20), |s| x(s) < 1.4);
    assert_eq!(server.post("/api/programs/button", r#"{"button":"red"}"#).status, 200);
    // The button is present in one instant, which the event stream shows.
    let pressed = loop {
        let instant = next_motion_event(&mut events, "program_instant", Duration::from_secs(5));
        if instant["present"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s["button"] == "red")
        {
            break instant;
        }
    };
    assert!(pressed["instant"].as_u64().unwrap() > 0, "{pressed}");
    let end = ended(&server, Duration::from_secs(30));
    assert_eq!(end["cause"], "finished", "{end}");
    let home = server.wait_until_idle(Duration::from_secs(10));
    let p = &home["position"];
    let distance = ((p[0].as_f64().unwrap() - 1.5).powi(2) + (p[1].as_f64().unwrap() - 1.5).powi(2)).sqrt();
    assert!(distance < 2e-3, "home after the abort: {home}");
    // It never reached the corner: the line braked when the button came.
    assert_eq!(server.get("/api/state").json()["program"]["running"], false);
}

#[test]
fn a_bump_from_the_platform_preempts_a_line_and_the_emergency_stop_ends_a_program() {
    let server = Server::start(&temp_config("program-bump"));
    let started = run(
        &server,
        "abort {\n  move to (1.9, 1.5, 1.0)\n} when bump then {\n  emit hit\n}\nwait 60 s",
    );
    assert_eq!(started.status, 200, "{}", started.text());
    server.wait_for("on the way", Duration::from_secs(20), |s| x(s) > 1.6);
    let bumped = server.post("/api/sim/signal", r#"{"signal":"bump"}"#).json();
    assert_eq!(bumped["delivered"], true, "{bumped}");
    // Braked short of 1.9, then waiting its 60 s: the emergency stop ends it.
    let braked = server.wait_for("braked", Duration::from_secs(10), |s| {
        s["moving"] == false && x(s) > 1.6
    });
    assert!(x(&braked) < 1.85, "{braked}");
    assert_eq!(braked["program"]["running"], true, "{braked}");
    assert_eq!(server.post("/api/stop", "").status, 200);
    let end = ended(&server, Duration::from_secs(5));
    assert_eq!(end["cause"], "emergency_stop", "{end}");
    assert!(server.state()["motion"].is_null());
    assert_eq!(
        server.post("/api/sim/signal", r#"{"signal":"bump"}"#).json()["delivered"],
        false,
        "no program to get it"
    );
    let unknown = server.post("/api/sim/signal", r#"{"signal":"wobble"}"#);
    assert_eq!(
        (unknown.status, unknown.json()["field"].as_str()),
        (400, Some("signal")),
        "{}",
        unknown.text()
    );
}

#[test]
fn the_countdown_runs_beside_the_move_and_the_program_ends_when_both_have() {
    let server = Server::start(&temp_config("program-par"));
    let mut events = server.events();
    let countdown = &server.get("/api/programs/examples").json()[2];
    let started = run(&server, countdown["fr"].as_str().unwrap());
    assert_eq!(started.status, 200, "{}", started.text());
    let mut said = Vec::new();
    while said.len() < 4 {
        let instant = next_motion_event(&mut events, "program_instant", Duration::from_secs(20));
        for signal in instant["present"].as_array().unwrap() {
            if let Some(name) = signal["emitted"].as_str() {
                said.push(name.to_string());
            }
        }
    }
    assert_eq!(said, ["trois", "deux", "un", "zéro"]);
    let end = ended(&server, Duration::from_secs(30));
    assert_eq!(end["cause"], "finished", "{end}");
    let z = server.wait_until_idle(Duration::from_secs(10))["position"][2]
        .as_f64()
        .unwrap();
    assert!((z - 0.6).abs() < 2e-3, "the move ended too: {z}");
}

#[test]
fn a_program_awaits_the_challenge_won_and_moves_on() {
    let server = Server::start(&temp_config("program-challenge"));
    // Started before the round (during one, a program is not among the controls a student may use).
    let started = run(&server, "await challenge_done\nmove by (0, 0.1, 0)");
    assert_eq!(started.status, 200, "{}", started.text());
    let round = server.post(
        "/api/challenge/start",
        r#"{"target":[1.8,1.5,1.0],"radius_m":0.05,"mode":"cartesian"}"#,
    );
    assert_eq!(round.status, 200, "{}", round.text());
    let waiting = server.wait_for("the program waiting", Duration::from_secs(5), |s| {
        s["program"]["active"].as_array().is_some_and(|a| !a.is_empty())
    });
    assert_eq!(waiting["program"]["active"][0]["start"]["line"], 1, "{waiting}");
    // The teacher judges the round won: the program's await ends and its move runs.
    assert_eq!(server.post("/api/challenge/success", "").status, 200);
    let end = ended(&server, Duration::from_secs(20));
    assert_eq!(end["cause"], "finished", "{end}");
    let y = server.wait_until_idle(Duration::from_secs(10))["position"][1]
        .as_f64()
        .unwrap();
    assert!((y - 1.6).abs() < 2e-3, "moved on after the round: {y}");
}

#[test]
fn a_paused_program_brakes_its_line_stops_its_instants_and_takes_the_same_line_up_again() {
    let server = Server::start(&temp_config("program-pause"));
    assert_eq!(server.post("/api/programs/pause", "").status, 409, "nothing to pause");
    let started = run(&server, "move to (1.9, 1.5, 1.0)\nemit there");
    assert_eq!(started.status, 200, "{}", started.text());
    server.wait_for("on the way", Duration::from_secs(20), |s| x(s) > 1.6);
    let paused = server.post("/api/programs/pause", "");
    assert_eq!(paused.status, 200, "{}", paused.text());
    assert_eq!(paused.json()["paused"], true);
    let still = server.wait_for("braked", Duration::from_secs(10), |s| s["moving"] == false);
    assert!(x(&still) < 1.85, "braked short of the target: {still}");
    assert_eq!(still["program"]["paused"], true, "{still}");
    // While paused no instant passes, and the lock stays the program's.
    let instant = still["program"]["instant"].as_u64().unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let later = server.state();
    assert_eq!(later["program"]["instant"].as_u64(), Some(instant), "{later}");
    let moving = server.post("/api/move", r#"{"target":[1.0,1.0,1.0]}"#);
    assert_eq!(moving.status, 409, "{}", moving.text());
    let resumed = server.post("/api/programs/resume", "");
    assert_eq!(resumed.json()["paused"], false, "{}", resumed.text());
    let end = ended(&server, Duration::from_secs(30));
    assert_eq!(end["cause"], "finished", "{end}");
    assert!((x(&server.state()) - 1.9).abs() < 2e-3, "the same line, to its end");
}

#[test]
fn a_computation_that_fails_or_a_computed_move_outside_the_workspace_ends_the_program_at_its_line_and_column() {
    let server = Server::start(&temp_config("program-values"));
    // A division by a variable that is 0: accepted, then stopped at its place when it runs.
    let started = run(&server, "var d = 0\npause\nemit x(1 / d)");
    assert_eq!(started.status, 200, "{}", started.text());
    let end = ended(&server, Duration::from_secs(5));
    assert_eq!(end["cause"], "refused", "{end}");
    assert_eq!(end["said"]["code"], "program_error", "{end}");
    assert_eq!(
        end["said"]["error"]["division_by_zero"]["at"]["start"]["line"], 3,
        "{end}"
    );
    assert!(
        end["reason"]
            .as_str()
            .unwrap()
            .contains("line 3, column 8: division by zero"),
        "{end}"
    );
    // A move built from a value, far below the floor: refused when it starts, naming its line and column.
    let started = run(&server, "emit h(-5)\npause\nmove to (1.5, 1.5, ?h)");
    assert_eq!(started.status, 200, "{}", started.text());
    let end = ended(&server, Duration::from_secs(5));
    assert_eq!(end["cause"], "workspace", "{end}");
    assert_eq!(end["said"]["code"], "at_column", "{end}");
    assert_eq!(
        (end["said"]["line"].as_u64(), end["said"]["column"].as_u64()),
        (Some(3), Some(1)),
        "{end}"
    );
    // Values and variables come with the instants on the event stream, and the variables' names with the run.
    let started = run(&server, "var n = 1\nemit h(n * 0.5)\nwait 100 ms");
    assert_eq!(started.status, 200, "{}", started.text());
    assert_eq!(server.state()["program"]["variables"], json!(["n"]));
    ended(&server, Duration::from_secs(5));
}
