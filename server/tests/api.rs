//! The JSON API over real HTTP against the server with the simulated robot.
// A test that meets unexpected data should panic with it; helpers outside #[test] functions too.
#![allow(clippy::unwrap_used)]

mod common;

use common::{temp_config, Server};
use serde_json::Value;
use std::io::BufRead;
use std::time::{Duration, Instant};

fn position(state: &Value) -> [f64; 3] {
    let p = state["position"]
        .as_array()
        .unwrap_or_else(|| panic!("no position in {state}"));
    [p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), p[2].as_f64().unwrap()]
}

/// Every coil's motor count, A first.
fn steps(state: &Value) -> Vec<f64> {
    state["coils"]
        .as_array()
        .unwrap()
        .iter()
        .map(|coil| coil["steps"].as_f64().unwrap())
        .collect()
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn the_simulated_robot_starts_zeroed_at_home_and_reports_its_state() {
    let server = Server::start(&temp_config("state"));
    let state = server.state();
    assert!(distance(position(&state), [1.5, 1.5, 1.0]) < 1e-6, "{state}");
    assert!(state["residual_mm"].as_f64().unwrap() < 1e-3);
    let coils = state["coils"].as_array().unwrap();
    assert_eq!(coils.len(), 4);
    for (coil, name) in coils.iter().zip(["A", "B", "C", "D"]) {
        assert_eq!(coil["name"], name);
        assert_eq!(coil["status"], "zeroed");
        // √(1.5² + 1.5² + 1²) = √5.5 m from every coil of the 3 m square at 2 m.
        assert!(
            (coil["length"].as_f64().unwrap() - 5.5_f64.sqrt()).abs() < 1e-6,
            "{coil}"
        );
    }
}

#[test]
fn a_move_reaches_its_target_along_the_line() {
    let server = Server::start_with(&temp_config("move"), 1.0);
    let mut events = server.events();
    let start = position(&server.state());
    let target = [1.9, 1.2, 0.8];
    let answer = server.post("/api/move", r#"{"target":[1.9,1.2,0.8],"relative":false}"#);
    assert_eq!(answer.status, 200, "{}", answer.text());
    assert!(answer.json()["duration_s"].as_f64().unwrap() > 0.0);
    // Sample the platform from the event stream while it moves: it must stay within 0.2 mm of the line, as
    // ARCHITECTURE.md says (the setpoints lie within `line_tolerance_m`, 0.1 mm; measured 0.07–0.13 mm). At
    // the real time scale: a faster simulated robot turns a late tick of a busy machine into a larger step.
    let (dx, dy, dz) = (target[0] - start[0], target[1] - start[1], target[2] - start[2]);
    let length = (dx * dx + dy * dy + dz * dz).sqrt();
    let deadline = Instant::now() + Duration::from_secs(20);
    let (mut samples, mut worst, mut line) = (0, 0.0_f64, String::new());
    loop {
        line.clear();
        events.read_line(&mut line).expect("event stream");
        let Some(data) = line.strip_prefix("data: ") else {
            continue;
        };
        let state: Value = match serde_json::from_str(data.trim()) {
            Ok(state) => state,
            Err(_) => continue,
        };
        if state.get("position").is_none() {
            continue;
        }
        let p = position(&state);
        let t = ((p[0] - start[0]) * dx + (p[1] - start[1]) * dy + (p[2] - start[2]) * dz) / (length * length);
        let t = t.clamp(0.0, 1.0);
        let nearest = [start[0] + t * dx, start[1] + t * dy, start[2] + t * dz];
        worst = worst.max(distance(p, nearest));
        samples += 1;
        if distance(p, target) < 1e-4 && state["motion"].is_null() {
            break;
        }
        assert!(Instant::now() < deadline, "did not arrive: {state}");
    }
    assert!(samples >= 20, "only {samples} states during the move");
    eprintln!("{samples} states, at most {:.4} mm off the line", worst * 1e3);
    assert!(worst <= 0.2e-3, "left the line by {:.3} mm", worst * 1e3);
}

#[test]
fn a_move_after_one_coil_was_wound_alone_ends_at_its_target() {
    // Winding one coil by itself leaves four lengths that no single point fits: the line then starts from the
    // best-fit point, and that coil's drive is half a turn away from the line's first setpoint. It must catch
    // up while the line runs, not crawl there after the last setpoint (it used to take minutes).
    let server = Server::start(&temp_config("wound-then-move"));
    let step = server.post("/api/coil/step", r#"{"coil":"A","turns":0.5}"#);
    assert_eq!(step.status, 200, "{}", step.text());
    let wound = server.wait_until_idle(Duration::from_secs(10));
    assert!(wound["residual_mm"].as_f64().unwrap() > 1.0, "one coil off: {wound}");
    // The counts of the line's last setpoint.
    let ik = server.post("/api/kinematics/ik", r#"{"point":[1.5,1.5,1.0]}"#).json();
    let end: Vec<f64> = ik["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let mut events = server.events();
    let answer = server.post("/api/move", r#"{"target":[1.5,1.5,1.0]}"#);
    assert_eq!(answer.status, 200, "{}", answer.text());
    // B, C and D start at those counts (only A was wound): the line takes them away from there (it starts
    // from the best fit of the four lengths) and back. The first state in which they are back:
    let (mut line, mut left) = (String::new(), false);
    let deadline = Instant::now() + Duration::from_secs(60);
    let at_the_end = loop {
        assert!(Instant::now() < deadline, "B, C and D do not reach {end:?}");
        line.clear();
        events.read_line(&mut line).expect("event stream");
        let Some(Ok(state)) = line
            .strip_prefix("data: ")
            .map(|d| serde_json::from_str::<Value>(d.trim()))
        else {
            continue;
        };
        if state.get("coils").is_none() {
            continue;
        }
        let counts = steps(&state);
        let there = (1..4).all(|i| (counts[i] - end[i]).abs() <= 1.0);
        if left && there {
            break counts;
        }
        left |= !there;
    };
    // Then A arrives within a few dozen of the monitor's states (50 a second while a coil turns): it caught
    // up during the line (closing its gap over 25 setpoint periods) instead of crawling to its count for
    // minutes after the line's end. Counted in states, not seconds, so a busy machine does not change it.
    let mut states = 0;
    while (at_the_end[0] - end[0]).abs() > 1.0 {
        line.clear();
        events.read_line(&mut line).expect("event stream");
        let Some(Ok(state)) = line
            .strip_prefix("data: ")
            .map(|d| serde_json::from_str::<Value>(d.trim()))
        else {
            continue;
        };
        if state.get("coils").is_none() {
            continue;
        }
        states += 1;
        assert!(
            states < 500,
            "A still {} counts from its last count 500 states after the others arrived",
            (steps(&state)[0] - end[0]).abs()
        );
        if (steps(&state)[0] - end[0]).abs() <= 1.0 {
            break;
        }
    }
    eprintln!(
        "A was {} counts from its last count when B, C and D arrived, and there {states} states later",
        (at_the_end[0] - end[0]).abs()
    );
    let state = server.wait_until_idle(Duration::from_secs(60));
    assert!(distance(position(&state), [1.5, 1.5, 1.0]) < 1e-3, "{state}");
    assert!(state["residual_mm"].as_f64().unwrap() < 0.1, "{state}");
}

#[test]
fn of_many_simultaneous_moves_exactly_one_runs_and_the_rest_are_told_busy() {
    let server = Server::start(&temp_config("busy"));
    let answers: Vec<(u16, Value)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..100)
            .map(|_| {
                scope.spawn(|| {
                    let answer = server.post("/api/move", r#"{"target":[1.0,1.0,1.0]}"#);
                    (answer.status, answer.json())
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("thread")).collect()
    });
    let accepted = answers.iter().filter(|(status, _)| *status == 200).count();
    assert_eq!(accepted, 1, "{answers:?}");
    for (status, body) in answers.iter().filter(|(status, _)| *status != 200) {
        assert_eq!(*status, 409, "{body}");
        assert_eq!(body["error"], "busy");
        assert!(body["moving"].as_str().unwrap().contains("move to"), "{body}");
    }
}

#[test]
fn the_emergency_stop_ends_a_move_at_once_and_the_position_stays_consistent() {
    let server = Server::start(&temp_config("stop"));
    let still = server.state();
    assert_eq!(server.post("/api/move", r#"{"target":[0.8,0.8,0.7]}"#).status, 200);
    // Under way, a few centimetres along the line.
    let from = position(&still);
    server.wait_for("the platform to move 2 cm", Duration::from_secs(20), |s| {
        !s["position"].is_null() && distance(position(s), from) > 0.02
    });
    let before = position(&server.state());
    let stop = server.post("/api/stop", "");
    assert_eq!(stop.status, 200, "{}", stop.text());
    assert_eq!(stop.json()["stopped"], true);
    assert_eq!(stop.json()["failures"], serde_json::json!([]), "{}", stop.text());
    // At once: the line is abandoned (no more setpoints) and the platform brakes where it was, whatever the
    // machine's speed; the distances below say it, not a clock.
    let state = server.wait_until_idle(Duration::from_secs(20));
    let after = position(&state);
    assert!(
        distance(after, [0.8, 0.8, 0.7]) > 0.1,
        "stopped well before the target: {after:?}"
    );
    assert!(
        distance(after, before) < 0.05,
        "braked within a few cm: {before:?} → {after:?}"
    );
    assert!(state["residual_mm"].as_f64().unwrap() < 0.5, "{state}");
    // And the robot takes orders again.
    let jog = server.post("/api/jog", r#"{"axis":"z","delta":0.05}"#);
    assert_eq!(jog.status, 200, "{}", jog.text());
}

#[test]
fn bad_input_gets_a_4xx_naming_the_field_and_changes_nothing() {
    let config = temp_config("bad");
    let server = Server::start(&config);
    let before = server.state();
    let file_before = std::fs::read_to_string(&config).unwrap();
    let cases = [
        ("/api/move", r#"{"target":[NaN,1,1]}"#, 400, "target"),
        ("/api/move", r#"{"target":"here"}"#, 400, "target"),
        ("/api/move", r#"{"target":[1,1]}"#, 400, "target"),
        ("/api/move", r#"{"target":[1,1,1e999]}"#, 400, "target"),
        ("/api/move", r#"{"target":[1.5,1.5,5.0]}"#, 422, "target"),
        ("/api/move", r#"{"target":[9.0,1.5,1.0]}"#, 422, "target"),
        ("/api/move", r#"{"target":[1,1,1],"speed":3}"#, 400, "speed"),
        ("/api/jog", r#"{"axis":"w","delta":0.05}"#, 400, "axis"),
        ("/api/jog", r#"{"axis":"x","delta":"far"}"#, 400, "delta"),
        ("/api/coil/step", r#"{"coil":"Q","turns":0.5}"#, 404, "coil"),
        ("/api/coil/step", r#"{"coil":"A","turns":0}"#, 400, "turns"),
        (
            "/api/coil/run",
            r#"{"coil":"A","direction":"sideways"}"#,
            400,
            "direction",
        ),
        ("/api/coil/zero", r#"{"coil":"E"}"#, 404, "coil"),
        ("/api/positions/go", r#"{"name":"nowhere"}"#, 404, "name"),
        ("/api/positions/save", r#"{"name":"   "}"#, 400, "name"),
        ("/api/kinematics/ik", r#"{"point":[1,null,1]}"#, 400, "point"),
        ("/api/kinematics/fk", r#"{"lengths":[1,2]}"#, 422, "lengths"),
        (
            "/api/trilaterate",
            r#"{"distances":{"ab":3,"ac":4.24,"ad":3,"bc":3,"bd":4.24,"cd":9}}"#,
            422,
            "ACD",
        ),
        (
            "/api/trilaterate",
            r#"{"distances":{"ab":3,"ac":4.24,"ad":3,"bc":3,"bd":-4}}"#,
            400,
            "distances",
        ),
    ];
    for (path, body, status, field) in cases {
        let answer = server.post(path, body);
        assert_eq!(answer.status, status, "{path} {body}: {}", answer.text());
        let json = answer.json();
        let named = json["field"].as_str().unwrap_or_default();
        assert!(
            named.contains(field),
            "{path} {body}: field {named:?} should name {field:?}: {json}"
        );
        assert!(!json["reason"].as_str().unwrap_or_default().is_empty(), "{json}");
    }
    // A publication after the last refusal (every 500 ms at rest, at once on a change).
    let last = server.state()["sequence"].as_u64().unwrap();
    let after = server.wait_for("a fresh state", Duration::from_secs(10), |s| {
        s["sequence"].as_u64().unwrap() > last
    });
    assert_eq!(after["position"], before["position"]);
    assert_eq!(after["moving"], false);
    assert_eq!(
        std::fs::read_to_string(&config).unwrap(),
        file_before,
        "the config file is untouched"
    );
}

#[test]
fn saved_positions_survive_a_restart() {
    let config = temp_config("restart");
    let server = Server::start(&config);
    let saved = server.post("/api/positions/save", r#"{"name":"above the desk"}"#);
    assert_eq!(saved.status, 200, "{}", saved.text());
    assert!(server.terminate().success());

    let server = Server::start(&config);
    let positions = server.get("/api/positions").json();
    assert_eq!(positions[0]["name"], "above the desk", "{positions}");
    assert!(distance(position(&positions[0]), [1.5, 1.5, 1.0]) < 1e-6);
    assert_eq!(positions[0]["lengths"].as_array().unwrap().len(), 4);
    assert_eq!(
        server
            .post("/api/positions/delete", r#"{"name":"above the desk"}"#)
            .status,
        200
    );
    assert_eq!(server.get("/api/positions").json(), serde_json::json!([]));
}

#[test]
fn the_event_stream_sends_the_state_often_during_a_move() {
    let server = Server::start(&temp_config("events"));
    let mut events = server.events();
    assert_eq!(server.post("/api/jog", r#"{"axis":"x","delta":0.1}"#).status, 200);
    let started = Instant::now();
    let (mut states, mut on_the_line, mut line) = (0, 0, String::new());
    while started.elapsed() < Duration::from_millis(500) {
        line.clear();
        events.read_line(&mut line).expect("event stream");
        if line.starts_with("event: state") {
            states += 1;
        }
        // Every state while the line runs says the robot moves, also between two setpoints.
        if let Some(Ok(state)) = line.strip_prefix("data: ").map(serde_json::from_str::<Value>) {
            if !state["target"].is_null() {
                on_the_line += 1;
                assert_eq!(state["moving"], true, "{state}");
            }
        }
    }
    // ≥ 20 per second promised during motion.
    assert!(states >= 10, "{states} states in 0.5 s");
    assert!(on_the_line >= 10, "{on_the_line} states on the line in 0.5 s");
}

#[test]
fn a_coil_is_zeroed_at_its_mark_whatever_the_truth() {
    let server = Server::start_with(&temp_config("zero"), 10.0);
    assert_eq!(
        server.post("/api/coil/step", r#"{"coil":"B","turns":-0.5}"#).status,
        200
    );
    let state = server.wait_until_idle(Duration::from_secs(10));
    // Half a turn of the seed's drum: 3.5 cm of cable paid out.
    let b = state["coils"][1]["length"].as_f64().unwrap();
    assert!((b - 5.5_f64.sqrt() - 0.035).abs() < 1e-4, "{b}");
    let zeroed = server.post("/api/coil/zero", r#"{"coil":"B"}"#);
    assert_eq!(zeroed.status, 200, "{}", zeroed.text());
    server.wait_for("B's length at its mark", Duration::from_secs(10), |s| {
        (s["coils"][1]["length"].as_f64().unwrap() - 1.0).abs() < 1e-9
    });
}

#[test]
fn the_coil_coordinates_change_at_run_time_and_survive_a_restart() {
    let config = temp_config("coils");
    let server = Server::start(&config);
    // Every coil 10 cm further along x: the cables keep their lengths, so the platform is 10 cm further too.
    let moved = r#"{"coils":[[0.1,0,2],[3.1,0,2],[3.1,3,2],[0.1,3,2]]}"#;
    let answer = server.post("/api/robot/coils", moved);
    assert_eq!(answer.status, 200, "{}", answer.text());
    let expected = serde_json::json!([[0.1, 0.0, 2.0], [3.1, 0.0, 2.0], [3.1, 3.0, 2.0], [0.1, 3.0, 2.0]]);
    assert_eq!(answer.json()["robot"]["coils"], expected);
    assert_eq!(server.get("/api/robot").json()["robot"]["coils"], expected);
    let state = server.state();
    assert_eq!(state["coils"][1]["anchor"], expected[1], "{state}");
    assert!(distance(position(&state), [1.6, 1.5, 1.0]) < 1e-6, "{state}");
    for coil in state["coils"].as_array().unwrap() {
        assert!(
            (coil["length"].as_f64().unwrap() - 5.5_f64.sqrt()).abs() < 1e-6,
            "{coil}"
        );
    }
    // The new geometry is the one motions use.
    let jog = server.post("/api/jog", r#"{"axis":"z","delta":0.02}"#);
    assert_eq!(jog.status, 200, "{}", jog.text());
    let state = server.wait_until_idle(Duration::from_secs(10));
    assert!(distance(position(&state), [1.6, 1.5, 1.02]) < 1e-4, "{state}");
    assert!(server.terminate().success());

    let server = Server::start(&config);
    assert_eq!(server.get("/api/robot").json()["robot"]["coils"], expected);
    assert_eq!(server.state()["coils"][3]["anchor"], expected[3]);
}

#[test]
fn bad_coil_coordinates_are_refused_naming_the_coil_and_change_nothing() {
    let config = temp_config("bad-coils");
    let server = Server::start(&config);
    let robot_before = server.get("/api/robot").json();
    let file_before = std::fs::read_to_string(&config).unwrap();
    let cases = [
        (r#"{"coils":[[NaN,0,2],[3,0,2],[3,3,2],[0,3,2]]}"#, "coils[0]"),
        (r#"{"coils":[[0,0,2],[3,0,1e999],[3,3,2],[0,3,2]]}"#, "coils[1]"),
        (r#"{"coils":[[0,0,2],[3,0,2],[3,3,2]]}"#, "coils"),
        (r#"{"coils":[[0,0,2],[3,0,2],[3,3,2],[0,3,2],[1,1,2]]}"#, "coils"),
        (r#"{"coils":[[0,0,2],[3,0,2],[3,3,2],[3,3,2]]}"#, "coils[3]"),
        (r#"{"coils":[[0,0,2],[3,0,2],[3,0,1],[0,0,1]]}"#, "coils"),
        (r#"{"coils":[[0,0,2],[1,1,2],[2,2,2],[3,3,2]]}"#, "coils"),
        (r#"{"coils":[[0,0,2],[3,0,2],[3,3,2],[0,3,"high"]]}"#, "coils[3]"),
        (r#"{"coils":[[0,0,2],[3,0,2],[3,3,2],[0,3]]}"#, "coils[3]"),
        (r#"{"anchors":[]}"#, "anchors"),
    ];
    for (body, field) in cases {
        let answer = server.post("/api/robot/coils", body);
        assert_eq!(answer.status, 400, "{body}: {}", answer.text());
        let json = answer.json();
        let named = json["field"].as_str().unwrap_or_default();
        assert!(
            named.starts_with(field),
            "{body}: field {named:?} should name {field:?}: {json}"
        );
        assert!(!json["reason"].as_str().unwrap_or_default().is_empty(), "{json}");
    }
    assert_eq!(server.get("/api/robot").json(), robot_before);
    assert_eq!(
        std::fs::read_to_string(&config).unwrap(),
        file_before,
        "the config file is untouched"
    );
    assert!(distance(position(&server.state()), [1.5, 1.5, 1.0]) < 1e-6);
}

#[test]
fn the_coil_coordinates_cannot_change_while_something_moves() {
    let server = Server::start(&temp_config("coils-busy"));
    assert_eq!(server.post("/api/move", r#"{"target":[1.0,1.0,1.0]}"#).status, 200);
    let answer = server.post(
        "/api/robot/coils",
        r#"{"coils":[[0.1,0,2],[3.1,0,2],[3.1,3,2],[0.1,3,2]]}"#,
    );
    assert_eq!(answer.status, 409, "{}", answer.text());
    assert_eq!(answer.json()["error"], "busy");
    assert_eq!(
        server.get("/api/robot").json()["robot"]["coils"][0],
        serde_json::json!([0.0, 0.0, 2.0])
    );
}

#[test]
fn every_client_sees_the_planned_line_while_a_move_runs() {
    let server = Server::start(&temp_config("planned"));
    assert!(server.state()["target"].is_null() && server.state()["start"].is_null());
    let answer = server.post("/api/move", r#"{"target":[1.2,1.3,0.9]}"#);
    assert_eq!(answer.status, 200, "{}", answer.text());
    // Another client, which did not send the move, reads the state.
    let deadline = Instant::now() + Duration::from_secs(10);
    let state = loop {
        let state = server.state();
        if !state["target"].is_null() {
            break state;
        }
        assert!(
            Instant::now() < deadline,
            "no target in the state during the move: {state}"
        );
        std::thread::sleep(Duration::from_millis(10));
    };
    assert!(state["motion"].as_str().unwrap().contains("move to"), "{state}");
    let as_point = |v: &Value| -> [f64; 3] {
        let a = v.as_array().unwrap_or_else(|| panic!("not a point: {v}"));
        [a[0].as_f64().unwrap(), a[1].as_f64().unwrap(), a[2].as_f64().unwrap()]
    };
    assert!(distance(as_point(&state["target"]), [1.2, 1.3, 0.9]) < 1e-9, "{state}");
    assert!(distance(as_point(&state["start"]), [1.5, 1.5, 1.0]) < 1e-6, "{state}");
    // A relative move's target is the absolute point it goes to; both go away when the motion ends.
    let state = server.wait_until_idle(Duration::from_secs(20));
    assert!(state["target"].is_null() && state["start"].is_null(), "{state}");
    assert_eq!(
        server
            .post("/api/move", r#"{"target":[0.1,0,0],"relative":true}"#)
            .status,
        200
    );
    let state = server.wait_for("the relative move's target", Duration::from_secs(10), |s| {
        !s["target"].is_null()
    });
    assert!(distance(as_point(&state["target"]), [1.3, 1.3, 0.9]) < 1e-4, "{state}");
}

#[test]
fn a_detached_simulated_coil_turns_red_refuses_moves_and_comes_back_not_zeroed() {
    let server = Server::start(&temp_config("sim-detach"));
    let answer = server.post("/api/sim/fault", r#"{"coil":"a","fault":"detach"}"#);
    assert_eq!(answer.status, 200, "{}", answer.text());
    assert_eq!(answer.json()["coil"], "A");
    let state = server.wait_for("A in error", Duration::from_secs(10), |s| {
        s["coils"][0]["status"] == "error"
    });
    assert_eq!(state["coils"][0]["message"], "motor not detected", "{state}");
    assert!(state["position"].is_null(), "{state}");
    let refused = server.post("/api/move", r#"{"target":[1.4,1.4,1.0]}"#);
    assert_eq!(refused.status, 409, "{}", refused.text());
    let json = refused.json();
    assert_eq!(
        (json["error"].as_str(), json["field"].as_str()),
        (Some("not_ready"), Some("A")),
        "{json}"
    );
    assert!(
        json["reason"].as_str().unwrap().contains("motor not detected"),
        "{json}"
    );
    let step = server.post("/api/coil/step", r#"{"coil":"A","turns":0.5}"#);
    assert_eq!(
        (step.status, step.json()["field"].as_str()),
        (409, Some("A")),
        "{}",
        step.text()
    );

    assert_eq!(
        server.post("/api/sim/fault", r#"{"coil":"A","fault":"attach"}"#).status,
        200
    );
    let state = server.wait_for("A not zeroed", Duration::from_secs(10), |s| {
        s["coils"][0]["status"] == "not_zeroed"
    });
    assert!(state["coils"][0]["length"].is_null(), "{state}");
    let refused = server.post("/api/move", r#"{"target":[1.4,1.4,1.0]}"#);
    assert_eq!(
        (refused.status, refused.json()["field"].as_str()),
        (409, Some("A")),
        "{}",
        refused.text()
    );

    assert_eq!(server.post("/api/coil/zero", r#"{"coil":"A"}"#).status, 200);
    let state = server.wait_for("A zeroed", Duration::from_secs(10), |s| {
        s["coils"][0]["status"] == "zeroed"
    });
    assert!(
        (state["coils"][0]["length"].as_f64().unwrap() - 1.0).abs() < 1e-9,
        "{state}"
    );

    // The reset puts the whole simulated robot back as at start.
    let reset = server.post("/api/sim/reset", "");
    assert_eq!(reset.status, 200, "{}", reset.text());
    let state = server.state();
    assert!(distance(position(&state), [1.5, 1.5, 1.0]) < 1e-6, "{state}");
    assert!(
        state["coils"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["status"] == "zeroed"),
        "{state}"
    );
}

#[test]
fn injected_failures_and_slow_replies_reach_the_caller() {
    let server = Server::start_with(&temp_config("sim-faults"), 10.0);
    let fail = server.post(
        "/api/sim/fault",
        r#"{"coil":"B","fault":"fail_next","message":"cable snagged"}"#,
    );
    assert_eq!(fail.status, 200, "{}", fail.text());
    let step = server.post("/api/coil/step", r#"{"coil":"B","turns":0.25}"#);
    assert_eq!(step.status, 503, "{}", step.text());
    let json = step.json();
    assert_eq!(json["error"], "drive");
    assert!(
        json["reason"]
            .as_str()
            .unwrap()
            .contains("coil B: communication failed: cable snagged"),
        "{json}"
    );
    // Only the next command failed.
    assert_eq!(
        server.post("/api/coil/step", r#"{"coil":"B","turns":0.25}"#).status,
        200
    );
    server.wait_until_idle(Duration::from_secs(10));

    // A link 1 s slow: the step's answer waits for it; once it is fast again, the answer comes before that.
    let slow = server.post("/api/sim/fault", r#"{"coil":"C","fault":"slow","delay_ms":1000}"#);
    assert_eq!(slow.status, 200, "{}", slow.text());
    let started = Instant::now();
    assert_eq!(
        server.post("/api/coil/step", r#"{"coil":"C","turns":0.25}"#).status,
        200
    );
    assert!(
        started.elapsed() >= Duration::from_millis(1000),
        "{:?}",
        started.elapsed()
    );
    server.wait_until_idle(Duration::from_secs(10));
    assert_eq!(
        server
            .post("/api/sim/fault", r#"{"coil":"C","fault":"slow","delay_ms":0}"#)
            .status,
        200
    );
    let started = Instant::now();
    assert_eq!(
        server.post("/api/coil/step", r#"{"coil":"C","turns":-0.25}"#).status,
        200
    );
    assert!(
        started.elapsed() < Duration::from_millis(1000),
        "{:?}",
        started.elapsed()
    );

    for (body, status, field) in [
        (r#"{"coil":"Q","fault":"detach"}"#, 404, "coil"),
        (r#"{"coil":"A","fault":"explode"}"#, 400, "fault"),
        (r#"{"coil":"A","fault":"slow"}"#, 400, "delay_ms"),
        (r#"{"coil":"A","fault":"slow","delay_ms":-5}"#, 400, "delay_ms"),
        (r#"{"coil":"A","fault":"slow","delay_ms":60000}"#, 400, "delay_ms"),
        (r#"{"coil":"A","fault":"detach","delay_ms":10}"#, 400, "delay_ms"),
    ] {
        let answer = server.post("/api/sim/fault", body);
        assert_eq!(answer.status, status, "{body}: {}", answer.text());
        assert_eq!(answer.json()["field"], field, "{body}: {}", answer.text());
    }
    assert!(
        server.state()["coils"][0]["status"] == "zeroed",
        "a refused fault changes nothing"
    );
}

#[cfg(not(feature = "phidget"))]
#[test]
fn the_phidget_backend_of_a_build_without_it_says_how_to_get_it() {
    let (status, stderr) = common::run_to_exit(&temp_config("no-phidget"), &["--backend", "phidget"]);
    assert!(!status.success(), "{stderr}");
    assert!(stderr.contains("--features phidget"), "{stderr}");
}

#[test]
fn a_coil_that_lost_its_zero_gets_its_last_length_back() {
    let config = temp_config("restore");
    let server = Server::start_with(&config, 10.0);
    assert!(server.state()["restorable"].is_null());
    let nothing = server.post("/api/coil/restore", "{}");
    assert_eq!(nothing.status, 409, "{}", nothing.text());
    assert_eq!(nothing.json()["field"], "last_lengths");
    // A motion that ends with every coil zeroed leaves the lengths in the file.
    assert_eq!(server.post("/api/jog", r#"{"axis":"x","delta":0.1}"#).status, 200);
    let moved = server.wait_until_idle(Duration::from_secs(10));
    let here = position(&moved);
    let file = std::fs::read_to_string(&config).unwrap();
    assert!(file.contains("last_lengths"), "{file}");
    let lengths: Vec<f64> = moved["lengths"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_f64().unwrap())
        .collect();

    assert_eq!(
        server.post("/api/sim/fault", r#"{"coil":"C","fault":"detach"}"#).status,
        200
    );
    assert_eq!(
        server.post("/api/sim/fault", r#"{"coil":"C","fault":"attach"}"#).status,
        200
    );
    let state = server.wait_for("restorable", Duration::from_secs(10), |s| !s["restorable"].is_null());
    assert_eq!(state["coils"][2]["status"], "not_zeroed", "{state}");
    let offered: Vec<f64> = state["restorable"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_f64().unwrap())
        .collect();
    assert_eq!(offered.len(), 4);
    for (offered, known) in offered.iter().zip(&lengths) {
        assert!((offered - known).abs() < 1e-9, "{offered} vs {known}");
    }
    assert_eq!(
        server.post("/api/coil/restore", r#"{"coils":"all"}"#).status,
        400,
        "no fields"
    );

    let restored = server.post("/api/coil/restore", "{}");
    assert_eq!(restored.status, 200, "{}", restored.text());
    assert_eq!(restored.json()["restored"], serde_json::json!(["C"]));
    let state = server.state();
    assert!(state["restorable"].is_null(), "{state}");
    assert_eq!(state["coils"][2]["status"], "zeroed", "{state}");
    assert!(
        (state["coils"][2]["length"].as_f64().unwrap() - lengths[2]).abs() < 1e-6,
        "{state}"
    );
    // The drum did not turn meanwhile, so the position is the true one again.
    assert!(distance(position(&state), here) < 1e-5, "{state}");
    assert!(state["residual_mm"].as_f64().unwrap() < 0.01, "{state}");
    assert_eq!(
        server.post("/api/coil/restore", "").status,
        409,
        "nothing left to restore"
    );
}

#[test]
fn every_client_is_told_when_a_coil_changes_status() {
    let server = Server::start(&temp_config("status-events"));
    let mut events = server.events();
    assert_eq!(
        server.post("/api/sim/fault", r#"{"coil":"D","fault":"detach"}"#).status,
        200
    );
    let deadline = Instant::now() + Duration::from_secs(5);
    let mut line = String::new();
    loop {
        line.clear();
        events.read_line(&mut line).expect("event stream");
        if let Some(data) = line.strip_prefix("data: ") {
            if let Ok(event) = serde_json::from_str::<Value>(data.trim()) {
                if event["event"] == "coil_status_changed" {
                    assert_eq!(event["coil"], "D", "{event}");
                    assert_eq!(event["status"], "error", "{event}");
                    assert_eq!(event["message"], "motor not detected", "{event}");
                    break;
                }
            }
        }
        assert!(Instant::now() < deadline, "no coil_status_changed event");
    }
}
