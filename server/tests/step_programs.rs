//! Programs written from steps — what sequences were — over real HTTP: saved and checked (naming the line),
//! run by name under the lock, paused, resumed, aborted, and preempted by each cause with its reason and the
//! same `ended.cause` a sequence ended with; and the sequences' API, gone, saying where to go.
// A test that meets unexpected data should panic with it; helpers outside #[test] functions too.
#![allow(clippy::unwrap_used)]

mod common;

use cablebot_shared::program_steps::{read, write, StepProgram};
use cablebot_shared::reactive::Lang;
use common::{next_motion_event, temp_config, Server};
use serde_json::{json, Value};
use std::time::{Duration, Instant};

fn position(state: &Value) -> [f64; 3] {
    let p = state["position"]
        .as_array()
        .unwrap_or_else(|| panic!("no position in {state}"));
    [p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), p[2].as_f64().unwrap()]
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The program the step editor writes for these steps (as the JSON of a sequence's steps).
fn steps_text(steps: &str) -> String {
    let program = StepProgram {
        notes: Vec::new(),
        steps: serde_json::from_str(steps).unwrap(),
    };
    write(&program, Lang::En)
}

/// Saves the steps as the program `name`; returns its text.
fn save(server: &Server, name: &str, steps: &str) -> String {
    let source = steps_text(steps);
    let answer = server.post(
        "/api/programs/save",
        &json!({ "name": name, "source": source }).to_string(),
    );
    assert_eq!(answer.status, 200, "{}", answer.text());
    source
}

fn run(server: &Server, name: &str) -> common::Response {
    server.post("/api/programs/run", &json!({ "name": name }).to_string())
}

/// Waits until the program run in the state has ended; returns the state.
fn wait_for_end(server: &Server, limit: Duration) -> Value {
    let deadline = Instant::now() + limit;
    loop {
        let state = server.state();
        let run = &state["program"];
        if run["running"] == false && state["motion"].is_null() {
            assert!(!run["ended"].is_null(), "{state}");
            return state;
        }
        assert!(
            Instant::now() < deadline,
            "the program did not end within {limit:?}: {state}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Runs `name`, expects it to end with `cause`; returns the reason (state and event agree) and the final state.
fn run_until_preempted(server: &Server, name: &str, cause: &str, during: impl FnOnce(&Server)) -> (String, Value) {
    let mut events = server.events();
    let answer = run(server, name);
    assert_eq!(answer.status, 200, "{}", answer.text());
    during(server);
    let state = wait_for_end(server, Duration::from_secs(30));
    let ended = &state["program"]["ended"];
    assert_eq!(ended["cause"], cause, "{state}");
    let reason = ended["reason"].as_str().unwrap().to_string();
    let event = loop {
        let event = next_motion_event(&mut events, "motion_stopped", Duration::from_secs(5));
        if event["reason"] == reason.as_str() {
            break event;
        }
    };
    assert_eq!(event["motion"], format!("program \"{name}\""), "{event}");
    // The lock is free again: a jog runs, or, after a coil fault, is refused naming the coil that is not
    // ready (not "busy").
    let jog = server.post("/api/jog", r#"{"axis":"x","delta":0.01}"#);
    if cause == "coil_fault" {
        assert_eq!(jog.status, 409, "{}", jog.text());
        assert_eq!(jog.json()["error"], "not_ready", "{}", jog.text());
        assert_eq!(jog.json()["field"], "B", "{}", jog.text());
    } else {
        assert_eq!(jog.status, 200, "{}", jog.text());
    }
    (reason, state)
}

/// Waits until the platform is at least `metres` away from where it was when called.
fn wait_until_moved(server: &Server, metres: f64) {
    let from = position(&server.state());
    server.wait_for("the platform to move", Duration::from_secs(20), |s| {
        !s["position"].is_null() && distance(position(s), from) >= metres
    });
}

/// Every coil's motor count, A first.
fn counts(state: &Value) -> Vec<f64> {
    state["coils"]
        .as_array()
        .unwrap()
        .iter()
        .map(|coil| coil["steps"].as_f64().unwrap())
        .collect()
}

/// The lines the running program waits in.
fn active_lines(state: &Value) -> Vec<u64> {
    state["program"]["active"]
        .as_array()
        .map(|spans| spans.iter().filter_map(|s| s["start"]["line"].as_u64()).collect())
        .unwrap_or_default()
}

#[test]
fn a_program_of_steps_is_checked_naming_its_line_and_survives_a_restart() {
    let config = temp_config("steps-crud");
    let server = Server::start(&config);
    assert_eq!(server.post("/api/positions/save", r#"{"name":"home"}"#).status, 200);
    let steps = r#"[{"kind":"go_to","target":[1.45,1.5,1.0]},
        {"kind":"repeat","times":2,"steps":[{"kind":"move_by","delta":[0,0.02,0]},{"kind":"wait","seconds":0.1}]},
        {"kind":"go_to_position","name":"home"}]"#;
    let source = save(&server, "tour", steps);
    assert_eq!(
        source,
        "move to (1.45, 1.5, 1)\nrepeat 2 {\n  move by (0, 0.02, 0)\n  wait 0.1 s\n}\ngo \"home\"\n"
    );
    let file_before = std::fs::read_to_string(&config).unwrap();
    // Each refusal names the field, and for the text the line (and column) of the step at fault.
    let cases = [
        (json!({"name": " ", "source": "wait 1 s\n"}), 400, "name", None),
        (
            json!({"name": "s", "source": "wait 1 s\nwait -1 s\n"}),
            400,
            "source",
            Some(2),
        ),
        (
            json!({"name": "s", "source": "move by (0, 1e999, 0)\n"}),
            400,
            "source",
            Some(1),
        ),
        (
            json!({"name": "s", "source": "repeat 2.5 {\n  wait 1 s\n}\n"}),
            400,
            "source",
            Some(1),
        ),
        (
            json!({"name": "s", "source": "go \"nowhere\"\n"}),
            400,
            "source",
            Some(1),
        ),
        (
            json!({"name": "s", "source": "wait 1 s\nmove to (1.5, 1.5, 5)\n"}),
            400,
            "source",
            Some(2),
        ),
        (json!({"name": "s", "source": "fly\n"}), 400, "source", Some(1)),
        (
            json!({"name": "s", "steps": [{"kind": "wait", "seconds": 1}]}),
            400,
            "",
            None,
        ),
    ];
    for (body, status, field, line) in cases {
        let answer = server.post("/api/programs/save", &body.to_string());
        assert_eq!(answer.status, status, "{body}: {}", answer.text());
        let json = answer.json();
        let named = json["field"].as_str().unwrap_or_default();
        assert!(
            named.starts_with(field),
            "{body}: field {named:?} should name {field:?}: {json}"
        );
        if let Some(line) = line {
            let said = &json["said"];
            let at = said["line"]
                .as_u64()
                .or_else(|| said["diagnostics"][0]["span"]["start"]["line"].as_u64());
            assert_eq!(at, Some(line), "{body}: {json}");
        }
        assert!(!json["reason"].as_str().unwrap_or_default().is_empty(), "{json}");
    }
    assert_eq!(
        std::fs::read_to_string(&config).unwrap(),
        file_before,
        "refused programs change nothing"
    );
    let nope = run(&server, "nope");
    assert_eq!(
        (nope.status, nope.json()["field"].as_str()),
        (404, Some("name")),
        "{}",
        nope.text()
    );
    let both = server.post("/api/programs/run", r#"{"name":"tour","source":"wait 1 s"}"#);
    assert_eq!(both.status, 400, "{}", both.text());
    assert!(server.terminate().success());

    let server = Server::start(&config);
    let list = server.get("/api/programs").json();
    assert_eq!(list[0]["name"], "tour", "{list}");
    let kept = list[0]["source"].as_str().unwrap();
    assert_eq!(kept, source, "the text kept to the byte");
    let (shown, _) = read(kept).expect("still steps");
    assert_eq!(shown.steps, serde_json::from_str::<Vec<_>>(steps).unwrap());
    assert_eq!(server.post("/api/programs/delete", r#"{"name":"tour"}"#).status, 200);
    assert_eq!(server.get("/api/programs").json(), json!([]));
    let again = server.post("/api/programs/delete", r#"{"name":"tour"}"#);
    assert_eq!(
        (again.status, again.json()["field"].as_str()),
        (404, Some("name")),
        "{}",
        again.text()
    );
}

#[test]
fn a_program_of_steps_runs_by_name_under_the_lock_pauses_resumes_and_finishes() {
    let server = Server::start(&temp_config("steps-run"));
    let steps = r#"[{"kind":"go_to","target":[1.45,1.5,1.0]},
        {"kind":"repeat","times":2,"steps":[{"kind":"move_by","delta":[0,0.02,0]},{"kind":"wait","seconds":0.1}]}]"#;
    save(&server, "tour", steps);
    let none = server.post("/api/programs/pause", "");
    assert_eq!(
        (none.status, none.json()["field"].as_str()),
        (409, Some("program")),
        "{}",
        none.text()
    );
    let answer = run(&server, "tour");
    assert_eq!(answer.status, 200, "{}", answer.text());
    assert_eq!(answer.json()["motion"], "program \"tour\"");
    let busy = server.post("/api/move", r#"{"target":[1.4,1.4,1.0]}"#);
    assert_eq!(
        (busy.status, busy.json()["moving"].as_str()),
        (409, Some("program \"tour\"")),
        "{}",
        busy.text()
    );
    assert_eq!(run(&server, "tour").status, 409);
    let state = server.state();
    assert_eq!(state["program"]["name"], "tour", "{state}");
    assert_eq!(
        state["motion_name"],
        json!({"kind": "program", "name": "tour"}),
        "{state}"
    );

    // 5 mm into the first step's 5 cm line.
    wait_until_moved(&server, 0.005);
    let paused = server.post("/api/programs/pause", "");
    assert_eq!(paused.status, 200, "{}", paused.text());
    assert_eq!(paused.json()["paused"], true);
    // It brakes, then stands still: the counts stay the same over two publications (the monitor publishes
    // at once when a count changes, every 500 ms at rest).
    let deadline = Instant::now() + Duration::from_secs(20);
    let b = loop {
        let a = server.state();
        let from = a["sequence"].as_u64().unwrap();
        let b = server.wait_for("two more publications", Duration::from_secs(20), |s| {
            s["sequence"].as_u64().unwrap() >= from + 2
        });
        if counts(&a) == counts(&b) && b["moving"] == false {
            break b;
        }
        assert!(Instant::now() < deadline, "does not stand still while paused: {b}");
    };
    assert!(
        distance(position(&b), [1.45, 1.5, 1.0]) > 0.005,
        "paused before the first target: {b}"
    );
    assert_eq!(
        (b["program"]["paused"].as_bool(), b["program"]["running"].as_bool()),
        (Some(true), Some(true))
    );
    assert_eq!(b["motion"], "program \"tour\"", "the lock stays held while paused");
    assert_eq!(active_lines(&b), [1], "waits in its first step: {b}");

    let resumed = server.post("/api/programs/resume", "");
    assert_eq!(resumed.json()["paused"], false, "{}", resumed.text());
    // The repeat's steps show in the state at some point: the lines the program waits in.
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut saw = std::collections::BTreeSet::new();
    while Instant::now() < deadline && server.state()["program"]["running"] == true {
        saw.extend(active_lines(&server.state()));
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(saw.contains(&3) && saw.contains(&4), "the repeat's steps: {saw:?}");
    let state = wait_for_end(&server, Duration::from_secs(10));
    assert_eq!(state["program"]["ended"]["cause"], "finished", "{state}");
    assert!(distance(position(&state), [1.45, 1.54, 1.0]) < 2e-4, "{state}");
}

#[test]
fn abort_brakes_and_ends_the_program_of_steps() {
    let server = Server::start(&temp_config("steps-abort"));
    save(
        &server,
        "far",
        r#"[{"kind":"go_to","target":[1.2,1.2,1.0]},{"kind":"wait","seconds":1}]"#,
    );
    let (reason, state) = run_until_preempted(&server, "far", "aborted", |server| {
        wait_until_moved(server, 0.01);
        let aborted = server.post("/api/programs/abort", "");
        assert_eq!(aborted.status, 200, "{}", aborted.text());
    });
    assert_eq!(reason, "aborted");
    assert!(distance(position(&state), [1.2, 1.2, 1.0]) > 0.1, "{state}");
}

#[test]
fn the_emergency_stop_preempts_a_program_of_steps() {
    let server = Server::start(&temp_config("steps-estop"));
    save(
        &server,
        "slow",
        r#"[{"kind":"move_by","delta":[0.02,0,0]},{"kind":"wait","seconds":5}]"#,
    );
    let (reason, _) = run_until_preempted(&server, "slow", "emergency_stop", |server| {
        // In the 5 s wait after the first step.
        server.wait_for("the wait step", Duration::from_secs(20), |s| active_lines(s) == [2]);
        assert_eq!(server.post("/api/stop", "").status, 200);
    });
    assert_eq!(reason, "emergency stop");
}

#[test]
fn a_step_the_workspace_check_refuses_preempts_the_program_naming_its_line() {
    let server = Server::start(&temp_config("steps-workspace"));
    save(
        &server,
        "down",
        r#"[{"kind":"move_by","delta":[0,0,0.02]},{"kind":"move_by","delta":[0,0,-5]}]"#,
    );
    let (reason, state) = run_until_preempted(&server, "down", "workspace", |_| {});
    assert!(
        reason.starts_with("line 2, column 1:") && reason.contains("below the floor"),
        "{reason}"
    );
    assert_eq!(state["program"]["ended"]["said"]["line"], 2, "{state}");
    assert!(
        distance(position(&state), [1.5, 1.5, 1.02]) < 2e-4,
        "the first step ran: {state}"
    );
}

#[test]
fn a_coil_fault_preempts_a_program_of_steps() {
    let server = Server::start(&temp_config("steps-fault"));
    save(&server, "long", r#"[{"kind":"go_to","target":[1.2,1.5,1.0]}]"#);
    let (reason, _) = run_until_preempted(&server, "long", "coil_fault", |server| {
        wait_until_moved(server, 0.01);
        assert_eq!(
            server.post("/api/sim/fault", r#"{"coil":"B","fault":"detach"}"#).status,
            200
        );
    });
    assert!(
        reason.starts_with("line 1, column 1:") && reason.contains("coil B"),
        "{reason}"
    );
}

#[test]
fn a_step_above_the_tension_limit_preempts_the_program() {
    let config = temp_config("steps-tension");
    // At home every cable carries about 1.2 N; 0.7 m higher a cable needs about 3.5 N.
    std::fs::write(&config, "[robot.statics]\nmax_tension_n = 2.0\n").unwrap();
    let server = Server::start(&config);
    let start = position(&server.state());
    save(
        &server,
        "up",
        r#"[{"kind":"wait","seconds":0.1},{"kind":"move_by","delta":[0,0,0.7]}]"#,
    );
    let (reason, state) = run_until_preempted(&server, "up", "tension_limit", |_| {});
    assert!(
        reason.starts_with("line 2, column 1:") && reason.contains("tension limit"),
        "{reason}"
    );
    assert!(reason.contains("2.00 N"), "{reason}");
    assert!(distance(position(&state), start) < 1e-6, "nothing moved: {state}");
}

#[test]
fn a_saved_position_deleted_before_its_step_ends_the_program_as_invalid() {
    let server = Server::start(&temp_config("steps-invalid"));
    assert_eq!(server.post("/api/positions/save", r#"{"name":"desk"}"#).status, 200);
    save(
        &server,
        "to the desk",
        r#"[{"kind":"wait","seconds":1},{"kind":"go_to_position","name":"desk"}]"#,
    );
    let (reason, _) = run_until_preempted(&server, "to the desk", "invalid", |server| {
        assert_eq!(server.post("/api/positions/delete", r#"{"name":"desk"}"#).status, 200);
    });
    assert!(
        reason.starts_with("line 2, column 1:") && reason.contains("desk"),
        "{reason}"
    );
}

#[test]
fn the_sequences_api_is_gone_and_says_where_to_go_in_both_languages() {
    let server = Server::start(&temp_config("sequences-gone"));
    for (method, path) in [
        ("GET", "/api/sequences"),
        ("POST", "/api/sequences/save"),
        ("POST", "/api/sequences/run"),
        ("POST", "/api/sequences/abort"),
        ("DELETE", "/api/sequences/anything/else"),
    ] {
        for (language, words) in [("en", "use /api/programs"), ("fr", "utilisez /api/programs")] {
            let answer = server.request(
                method,
                path,
                &format!("Accept-Language: {language}\r\n"),
                r#"{"name":"square"}"#,
            );
            assert_eq!(answer.status, 410, "{method} {path}: {}", answer.text());
            let json = answer.json();
            assert_eq!(json["error"], "gone", "{json}");
            assert_eq!(
                json["said"],
                json!({"code": "sequences_gone", "programs": "/api/programs"})
            );
            assert_eq!(json["lang"], language, "{json}");
            assert!(json["sentence"].as_str().unwrap().contains(words), "{json}");
            assert!(json["reason"].as_str().unwrap().contains("/api/programs"), "{json}");
        }
    }
}
