//! Programmed sequences over real HTTP: saved and validated, run, paused, resumed, aborted, and preempted by
//! each cause with its reason.
// A test that meets unexpected data should panic with it; helpers outside #[test] functions too.
#![allow(clippy::unwrap_used)]

mod common;

use common::{next_motion_event, temp_config, Server};
use serde_json::Value;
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

fn save(server: &Server, name: &str, steps: &str) {
    let answer = server.post(
        "/api/sequences/save",
        &format!(r#"{{"name":"{name}","steps":{steps}}}"#),
    );
    assert_eq!(answer.status, 200, "{}", answer.text());
}

/// Waits until the sequence run in the state has ended; returns the state.
fn wait_for_end(server: &Server, limit: Duration) -> Value {
    let deadline = Instant::now() + limit;
    loop {
        let state = server.state();
        let run = &state["sequence_run"];
        if run["running"] == false && state["motion"].is_null() {
            assert!(!run["ended"].is_null(), "{state}");
            return state;
        }
        assert!(
            Instant::now() < deadline,
            "the sequence did not end within {limit:?}: {state}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Runs `name`, expects it to end with `cause`; returns the reason (state and event agree) and the final state.
fn run_until_preempted(server: &Server, name: &str, cause: &str, during: impl FnOnce(&Server)) -> (String, Value) {
    let mut events = server.events();
    let answer = server.post("/api/sequences/run", &format!(r#"{{"name":"{name}"}}"#));
    assert_eq!(answer.status, 200, "{}", answer.text());
    during(server);
    let state = wait_for_end(server, Duration::from_secs(30));
    let ended = &state["sequence_run"]["ended"];
    assert_eq!(ended["cause"], cause, "{state}");
    let reason = ended["reason"].as_str().unwrap().to_string();
    let event = loop {
        let event = next_motion_event(&mut events, "motion_stopped", Duration::from_secs(5));
        if event["reason"] == reason.as_str() {
            break event;
        }
    };
    assert_eq!(event["motion"], format!("sequence \"{name}\""), "{event}");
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

#[test]
fn sequences_are_validated_naming_the_step_and_field_and_survive_a_restart() {
    let config = temp_config("seq-crud");
    let server = Server::start(&config);
    assert_eq!(server.post("/api/positions/save", r#"{"name":"home"}"#).status, 200);
    let steps = r#"[{"kind":"go_to","target":[1.45,1.5,1.0]},
        {"kind":"repeat","times":2,"steps":[{"kind":"move_by","delta":[0,0.02,0]},{"kind":"wait","seconds":0.1}]},
        {"kind":"go_to_position","name":"home"}]"#;
    save(&server, "tour", steps);
    let file_before = std::fs::read_to_string(&config).unwrap();
    let cases = [
        (r#"{"name":"s","steps":[]}"#, 400, "steps"),
        (r#"{"name":" ","steps":[{"kind":"wait","seconds":1}]}"#, 400, "name"),
        (
            r#"{"name":"s","steps":[{"kind":"wait","seconds":1},{"kind":"wait","seconds":0}]}"#,
            400,
            "steps[1].seconds",
        ),
        (
            r#"{"name":"s","steps":[{"kind":"move_by","delta":[0,1e999,0]}]}"#,
            400,
            "steps[0]",
        ),
        (
            r#"{"name":"s","steps":[{"kind":"repeat","times":0,"steps":[{"kind":"wait","seconds":1}]}]}"#,
            400,
            "steps[0].times",
        ),
        (
            r#"{"name":"s","steps":[{"kind":"repeat","times":2,"steps":[{"kind":"repeat","times":2,"steps":[]}]}]}"#,
            400,
            "steps[0].steps[0].kind",
        ),
        (
            r#"{"name":"s","steps":[{"kind":"go_to_position","name":"nowhere"}]}"#,
            400,
            "steps[0].name",
        ),
        (
            r#"{"name":"s","steps":[{"kind":"wait","seconds":1},{"kind":"go_to","target":[1.5,1.5,5]}]}"#,
            422,
            "steps[1].target",
        ),
        (r#"{"name":"s","steps":[{"kind":"fly"}]}"#, 400, "steps[0]"),
        (
            r#"{"name":"s","steps":[{"kind":"wait","seconds":1,"speed":3}]}"#,
            400,
            "steps[0]",
        ),
        (
            r#"{"name":"s","steps":[{"kind":"repeat","times":1000,"steps":[{"kind":"wait","seconds":1},{"kind":"wait","seconds":1},{"kind":"wait","seconds":1},{"kind":"wait","seconds":1},{"kind":"wait","seconds":1},{"kind":"wait","seconds":1},{"kind":"wait","seconds":1},{"kind":"wait","seconds":1},{"kind":"wait","seconds":1},{"kind":"wait","seconds":1},{"kind":"wait","seconds":1}]}]}"#,
            400,
            "steps",
        ),
    ];
    for (body, status, field) in cases {
        let answer = server.post("/api/sequences/save", body);
        assert_eq!(answer.status, status, "{body}: {}", answer.text());
        let json = answer.json();
        let named = json["field"].as_str().unwrap_or_default();
        assert!(
            named.starts_with(field),
            "{body}: field {named:?} should name {field:?}: {json}"
        );
        assert!(!json["reason"].as_str().unwrap_or_default().is_empty(), "{json}");
    }
    assert_eq!(
        std::fs::read_to_string(&config).unwrap(),
        file_before,
        "refused sequences change nothing"
    );
    assert_eq!(server.post("/api/sequences/run", r#"{"name":"nope"}"#).status, 404);
    assert!(server.terminate().success());

    let server = Server::start(&config);
    let list = server.get("/api/sequences").json();
    assert_eq!(list[0]["name"], "tour", "{list}");
    assert_eq!(list[0]["steps"][1]["kind"], "repeat", "{list}");
    assert_eq!(list[0]["steps"][1]["steps"][1]["seconds"], 0.1, "{list}");
    assert_eq!(server.post("/api/sequences/delete", r#"{"name":"tour"}"#).status, 200);
    assert_eq!(server.get("/api/sequences").json(), serde_json::json!([]));
    let again = server.post("/api/sequences/delete", r#"{"name":"tour"}"#);
    assert_eq!(
        (again.status, again.json()["field"].as_str()),
        (404, Some("name")),
        "{}",
        again.text()
    );
}

#[test]
fn a_sequence_runs_its_steps_under_the_lock_pauses_resumes_and_finishes() {
    let server = Server::start(&temp_config("seq-run"));
    let steps = r#"[{"kind":"go_to","target":[1.45,1.5,1.0]},
        {"kind":"repeat","times":2,"steps":[{"kind":"move_by","delta":[0,0.02,0]},{"kind":"wait","seconds":0.1}]}]"#;
    save(&server, "tour", steps);
    let none = server.post("/api/sequences/pause", "");
    assert_eq!(
        (none.status, none.json()["field"].as_str()),
        (409, Some("sequence")),
        "{}",
        none.text()
    );
    let answer = server.post("/api/sequences/run", r#"{"name":"tour"}"#);
    assert_eq!(answer.status, 200, "{}", answer.text());
    assert_eq!(answer.json()["motion"], "sequence \"tour\"");
    let busy = server.post("/api/move", r#"{"target":[1.4,1.4,1.0]}"#);
    assert_eq!(
        (busy.status, busy.json()["moving"].as_str()),
        (409, Some("sequence \"tour\"")),
        "{}",
        busy.text()
    );
    assert_eq!(server.post("/api/sequences/run", r#"{"name":"tour"}"#).status, 409);
    let state = server.state();
    assert_eq!(state["sequence_run"]["name"], "tour", "{state}");
    assert_eq!(state["sequence_run"]["steps"], 2, "{state}");

    // 5 mm into the first step's 5 cm line.
    wait_until_moved(&server, 0.005);
    let paused = server.post("/api/sequences/pause", "");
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
        (
            b["sequence_run"]["paused"].as_bool(),
            b["sequence_run"]["running"].as_bool()
        ),
        (Some(true), Some(true))
    );
    assert_eq!(b["motion"], "sequence \"tour\"", "the lock stays held while paused");

    let resumed = server.post("/api/sequences/resume", "");
    assert_eq!(resumed.json()["paused"], false, "{}", resumed.text());
    // The repeat shows in the progress at some point.
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut saw_second_repeat = false;
    while Instant::now() < deadline && server.state()["sequence_run"]["running"] == true {
        let state = server.state();
        saw_second_repeat |= state["sequence_run"]["repeat"]["iteration"] == 2;
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(saw_second_repeat, "the progress shows the second repetition");
    let state = wait_for_end(&server, Duration::from_secs(10));
    assert_eq!(state["sequence_run"]["ended"]["cause"], "finished", "{state}");
    assert!(distance(position(&state), [1.45, 1.54, 1.0]) < 2e-4, "{state}");
}

#[test]
fn abort_brakes_and_ends_the_sequence() {
    let server = Server::start(&temp_config("seq-abort"));
    save(
        &server,
        "far",
        r#"[{"kind":"go_to","target":[1.2,1.2,1.0]},{"kind":"wait","seconds":1}]"#,
    );
    let (reason, state) = run_until_preempted(&server, "far", "aborted", |server| {
        wait_until_moved(server, 0.01);
        let aborted = server.post("/api/sequences/abort", "");
        assert_eq!(aborted.status, 200, "{}", aborted.text());
    });
    assert!(reason.contains("aborted during step 1"), "{reason}");
    assert!(distance(position(&state), [1.2, 1.2, 1.0]) > 0.1, "{state}");
}

#[test]
fn the_emergency_stop_preempts_a_sequence() {
    let server = Server::start(&temp_config("seq-estop"));
    save(
        &server,
        "slow",
        r#"[{"kind":"move_by","delta":[0.02,0,0]},{"kind":"wait","seconds":5}]"#,
    );
    let (reason, _) = run_until_preempted(&server, "slow", "emergency_stop", |server| {
        // In the 5 s wait after the first step.
        server.wait_for("the wait step", Duration::from_secs(20), |s| {
            s["sequence_run"]["step"] == 1
        });
        assert_eq!(server.post("/api/stop", "").status, 200);
    });
    assert_eq!(reason, "emergency stop");
}

#[test]
fn a_step_the_workspace_check_refuses_preempts_a_sequence_naming_the_step() {
    let server = Server::start(&temp_config("seq-workspace"));
    save(
        &server,
        "down",
        r#"[{"kind":"move_by","delta":[0,0,0.02]},{"kind":"move_by","delta":[0,0,-5]}]"#,
    );
    let (reason, state) = run_until_preempted(&server, "down", "workspace", |_| {});
    assert!(
        reason.starts_with("step 2 (move by") && reason.contains("below the floor"),
        "{reason}"
    );
    assert!(
        distance(position(&state), [1.5, 1.5, 1.02]) < 2e-4,
        "the first step ran: {state}"
    );
}

#[test]
fn a_coil_fault_preempts_a_sequence() {
    let server = Server::start(&temp_config("seq-fault"));
    save(&server, "long", r#"[{"kind":"go_to","target":[1.2,1.5,1.0]}]"#);
    let (reason, _) = run_until_preempted(&server, "long", "coil_fault", |server| {
        wait_until_moved(server, 0.01);
        assert_eq!(
            server.post("/api/sim/fault", r#"{"coil":"B","fault":"detach"}"#).status,
            200
        );
    });
    assert!(
        reason.contains("coil fault during step 1") && reason.contains("coil B"),
        "{reason}"
    );
}

#[test]
fn a_step_above_the_tension_limit_preempts_a_sequence() {
    let config = temp_config("seq-tension");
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
        reason.starts_with("step 2 (move by") && reason.contains("tension limit"),
        "{reason}"
    );
    assert!(reason.contains("2.00 N"), "{reason}");
    assert!(distance(position(&state), start) < 1e-6, "nothing moved: {state}");
}
