//! The classroom over real HTTP: who may move the robot (teacher PIN, viewers, hand-off).
// A test that meets unexpected data should panic with it; helpers outside #[test] functions too.
#![allow(clippy::unwrap_used)]

mod common;

use common::{next_motion_event, temp_config, Response, Server};
use serde_json::Value;
use std::time::Duration;

const PIN: &str = "2468";

/// A server whose configuration sets the teacher PIN.
fn locked_server(name: &str, time_scale: f64) -> Server {
    let config = temp_config(name);
    std::fs::write(&config, format!("teacher_pin = \"{PIN}\"\n")).unwrap();
    Server::start_with(&config, time_scale)
}

/// The value a response sets for cookie `name`.
fn set_cookie(response: &Response, name: &str) -> Option<String> {
    response
        .head
        .lines()
        .filter_map(|line| {
            line.strip_prefix("set-cookie: ")
                .or_else(|| line.strip_prefix("Set-Cookie: "))
        })
        .find_map(|cookie| cookie.strip_prefix(&format!("{name}=")).map(str::to_string))
}

/// A device with its cookies, as a browser keeps them.
struct Device<'a> {
    server: &'a Server,
    cookies: Vec<(String, String)>,
}

impl<'a> Device<'a> {
    /// A new device: its first request gets it a client cookie.
    fn new(server: &'a Server) -> Self {
        let mut device = Device {
            server,
            cookies: Vec::new(),
        };
        let session = device.get("/api/session");
        assert_eq!(session.status, 200, "{}", session.text());
        assert!(
            device.cookies.iter().any(|(name, _)| name == "cablebot_client"),
            "{}",
            session.head
        );
        device
    }

    fn send(&mut self, method: &str, path: &str, body: &str) -> Response {
        let header = if self.cookies.is_empty() {
            String::new()
        } else {
            let pairs: Vec<String> = self.cookies.iter().map(|(k, v)| format!("{k}={v}")).collect();
            format!("Cookie: {}\r\n", pairs.join("; "))
        };
        let response = self.server.request(method, path, &header, body);
        for name in ["cablebot_client", "cablebot_teacher"] {
            if let Some(cookie) = set_cookie(&response, name) {
                let value = cookie.split(';').next().unwrap_or_default().to_string();
                self.cookies.retain(|(k, _)| k != name);
                if !cookie.contains("Max-Age=0") {
                    self.cookies.push((name.to_string(), value));
                }
            }
        }
        response
    }

    fn get(&mut self, path: &str) -> Response {
        self.send("GET", path, "")
    }

    fn post(&mut self, path: &str, body: &str) -> Response {
        self.send("POST", path, body)
    }

    fn id(&mut self) -> String {
        self.get("/api/session").json()["client"].as_str().unwrap().to_string()
    }

    fn unlock(&mut self) {
        let answer = self.post("/api/session/unlock", &format!(r#"{{"pin":"{PIN}"}}"#));
        assert_eq!(answer.status, 200, "{}", answer.text());
        assert_eq!(answer.json()["role"], "teacher");
    }
}

/// Every motion endpoint with a body it would accept from someone allowed.
const MOTIONS: [(&str, &str); 12] = [
    ("/api/move", r#"{"target":[1.4,1.4,1.0]}"#),
    ("/api/jog", r#"{"axis":"x","delta":0.05}"#),
    ("/api/jog/hold", r#"{"axis":"x","direction":1}"#),
    ("/api/coil/step", r#"{"coil":"A","turns":0.5}"#),
    ("/api/coil/run", r#"{"coil":"A","direction":"wind"}"#),
    ("/api/coil/zero", r#"{"coil":"A"}"#),
    ("/api/coil/restore", "{}"),
    ("/api/positions/save", r#"{"name":"desk"}"#),
    ("/api/positions/go", r#"{"name":"desk"}"#),
    ("/api/positions/delete", r#"{"name":"desk"}"#),
    (
        "/api/robot/coils",
        r#"{"coils":[[0.1,0,2],[3.1,0,2],[3.1,3,2],[0.1,3,2]]}"#,
    ),
    ("/api/sim/fault", r#"{"coil":"A","fault":"detach"}"#),
];

fn assert_viewer(answer: &Response, what: &str) {
    assert_eq!(answer.status, 403, "{what}: {}", answer.text());
    let json = answer.json();
    assert_eq!(json["error"], "viewer", "{what}: {json}");
    assert!(!json["reason"].as_str().unwrap_or_default().is_empty(), "{json}");
}

#[test]
fn without_a_pin_everyone_drives_and_the_session_says_demo() {
    let server = Server::start_with(&temp_config("demo"), 4.0);
    let mut device = Device::new(&server);
    let session = device.get("/api/session").json();
    assert_eq!(session["demo"], true, "{session}");
    assert_eq!(session["role"], "demo", "{session}");
    assert_eq!(session["may_drive"], true, "{session}");
    let jog = device.post("/api/jog", r#"{"axis":"z","delta":0.02}"#);
    assert_eq!(jog.status, 200, "{}", jog.text());
    // A script without cookies drives too.
    server.wait_until_idle(Duration::from_secs(10));
    assert_eq!(server.post("/api/jog", r#"{"axis":"z","delta":-0.02}"#).status, 200);
    let unlock = device.post("/api/session/unlock", r#"{"pin":"1234"}"#);
    assert_eq!(
        (unlock.status, unlock.json()["error"].as_str()),
        (409, Some("demo")),
        "{}",
        unlock.text()
    );
}

#[test]
fn with_a_pin_a_viewer_moves_nothing_but_reads_everything_and_may_stop() {
    let server = locked_server("viewer", 4.0);
    let before = server.state();
    let mut viewer = Device::new(&server);
    let session = viewer.get("/api/session").json();
    assert_eq!(
        (session["demo"].as_bool(), session["role"].as_str()),
        (Some(false), Some("viewer")),
        "{session}"
    );
    assert_eq!(session["may_drive"], false);
    for (path, body) in MOTIONS {
        assert_viewer(&viewer.post(path, body), path);
        // A script without any cookie is a viewer too.
        assert_viewer(&server.post(path, body), path);
    }
    for path in [
        "/api/programs/save",
        "/api/programs/run",
        "/api/challenge/start",
        "/api/session/hand",
    ] {
        assert_viewer(&viewer.post(path, "{}"), path);
    }
    assert_eq!(viewer.get("/api/state").status, 200);
    assert_eq!(viewer.get("/api/robot").status, 200);
    assert_eq!(viewer.get("/api/positions").status, 200);
    assert_eq!(
        viewer.post("/api/kinematics/ik", r#"{"point":[1.5,1.5,1.0]}"#).status,
        200
    );
    let stop = viewer.post("/api/stop", "");
    assert_eq!(stop.status, 200, "{}", stop.text());
    assert_eq!(stop.json()["stopped"], true);
    // A publication after the last refusal (at once on a change, every 500 ms at rest).
    let last = server.state()["sequence"].as_u64().unwrap();
    let after = server.wait_for("a fresh state", Duration::from_secs(10), |s| {
        s["sequence"].as_u64().unwrap() > last
    });
    assert_eq!(after["position"], before["position"], "nothing moved");
    assert_eq!(after["coils"][0]["status"], "zeroed", "no fault was injected");
}

#[test]
fn the_pin_opens_a_teacher_session_that_drives_and_lock_ends_it() {
    let server = locked_server("teacher", 4.0);
    let mut teacher = Device::new(&server);
    let answer = teacher.post("/api/session/unlock", &format!(r#"{{"pin":"{PIN}"}}"#));
    assert_eq!(answer.status, 200, "{}", answer.text());
    let cookie = set_cookie(&answer, "cablebot_teacher").unwrap();
    for attribute in ["HttpOnly", "SameSite=Strict", "Path=/"] {
        assert!(cookie.contains(attribute), "{cookie}");
    }
    assert_eq!(teacher.get("/api/session").json()["role"], "teacher");
    let jog = teacher.post("/api/jog", r#"{"axis":"z","delta":0.02}"#);
    assert_eq!(jog.status, 200, "{}", jog.text());
    server.wait_until_idle(Duration::from_secs(10));
    assert_eq!(teacher.post("/api/positions/save", r#"{"name":"desk"}"#).status, 200);
    // A forged teacher cookie is nothing.
    let forged = server.request(
        "POST",
        "/api/jog",
        "Cookie: cablebot_teacher=00000000000000000000000000000000\r\n",
        r#"{"axis":"z","delta":0.02}"#,
    );
    assert_viewer(&forged, "forged cookie");

    let locked = teacher.post("/api/session/lock", "");
    assert_eq!(locked.status, 200, "{}", locked.text());
    assert!(set_cookie(&locked, "cablebot_teacher").unwrap().contains("Max-Age=0"));
    assert_eq!(locked.json()["role"], "viewer");
    assert_viewer(&teacher.post("/api/jog", r#"{"axis":"z","delta":0.02}"#), "after lock");
}

#[test]
fn pin_attempts_are_limited_per_address_with_a_clear_wait() {
    let server = locked_server("pin-limit", 1.0);
    let mut device = Device::new(&server);
    for attempt in 1..=5 {
        let answer = device.post("/api/session/unlock", r#"{"pin":"0000"}"#);
        assert_eq!(answer.status, 403, "attempt {attempt}: {}", answer.text());
        let json = answer.json();
        assert_eq!(
            (json["error"].as_str(), json["field"].as_str()),
            (Some("wrong_pin"), Some("pin")),
            "{json}"
        );
    }
    // Even the right PIN is refused now, with how long to wait.
    let answer = device.post("/api/session/unlock", &format!(r#"{{"pin":"{PIN}"}}"#));
    assert_eq!(answer.status, 429, "{}", answer.text());
    let json = answer.json();
    assert_eq!(
        (json["error"].as_str(), json["field"].as_str()),
        (Some("rate_limited"), Some("pin")),
        "{json}"
    );
    let reason = json["reason"].as_str().unwrap();
    let wait: u64 = reason
        .split("wait ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no wait in {reason:?}"));
    assert!((50..=60).contains(&wait), "{reason}");
    assert!(
        answer.head.to_ascii_lowercase().contains("retry-after:"),
        "{}",
        answer.head
    );
    assert_eq!(device.get("/api/session").json()["role"], "viewer");
    let bad = device.post("/api/session/unlock", r#"{"code":"2468"}"#);
    assert_eq!(
        (bad.status, bad.json()["field"].as_str()),
        (400, Some("code")),
        "{}",
        bad.text()
    );
}

#[test]
fn handing_control_lets_exactly_that_device_move_and_taking_it_back_ends_it() {
    let server = locked_server("hand", 4.0);
    let mut teacher = Device::new(&server);
    teacher.unlock();
    let mut alice = Device::new(&server);
    let mut bob = Device::new(&server);
    assert_eq!(alice.post("/api/session/name", r#"{"name":"Alice"}"#).status, 200);
    let alice_id = alice.id();
    // The teacher sees the connected devices; a student may not list them.
    let clients = teacher.get("/api/session/clients");
    assert_eq!(clients.status, 200, "{}", clients.text());
    let clients = clients.json();
    let listed: Vec<&Value> = clients.as_array().unwrap().iter().collect();
    assert!(listed.len() >= 3, "{clients}");
    let entry = listed.iter().find(|c| c["id"] == alice_id.as_str()).unwrap();
    assert_eq!(entry["name"], "Alice", "{clients}");
    assert_eq!(entry["ip"], "127.0.0.1", "{clients}");
    assert!(listed.iter().any(|c| c["you"] == true), "{clients}");
    assert_viewer(&bob.get("/api/session/clients"), "student lists devices");
    assert_viewer(
        &alice.post("/api/session/hand", &format!(r#"{{"client":"{alice_id}"}}"#)),
        "self-hand",
    );

    let unknown = teacher.post("/api/session/hand", r#"{"client":"c-nobody"}"#);
    assert_eq!(
        (unknown.status, unknown.json()["field"].as_str()),
        (404, Some("client")),
        "{}",
        unknown.text()
    );
    let handed = teacher.post("/api/session/hand", &format!(r#"{{"client":"{alice_id}"}}"#));
    assert_eq!(handed.status, 200, "{}", handed.text());
    assert_eq!(handed.json()["driver"]["id"], alice_id.as_str());
    let session = alice.get("/api/session").json();
    assert_eq!(
        (session["role"].as_str(), session["may_drive"].as_bool()),
        (Some("driver"), Some(true)),
        "{session}"
    );
    assert_eq!(bob.get("/api/session").json()["driver"]["name"], "Alice");

    let jog = alice.post("/api/jog", r#"{"axis":"z","delta":0.02}"#);
    assert_eq!(jog.status, 200, "{}", jog.text());
    assert_viewer(
        &bob.post("/api/jog", r#"{"axis":"z","delta":0.02}"#),
        "the other student",
    );
    server.wait_until_idle(Duration::from_secs(10));
    // The driver drives; setting the robot up stays the teacher's.
    let zero = alice.post("/api/coil/zero", r#"{"coil":"A"}"#);
    assert_eq!(
        (zero.status, zero.json()["error"].as_str()),
        (403, Some("teacher_only")),
        "{}",
        zero.text()
    );

    // Taking control back ends the student's hold-to-jog: its heartbeats are refused from then on.
    let mut events = server.events();
    assert_eq!(
        alice.post("/api/jog/hold", r#"{"axis":"x","direction":-1}"#).status,
        200
    );
    assert_eq!(alice.post("/api/jog/heartbeat", "").status, 200);
    let taken = teacher.post("/api/session/take", "");
    assert_eq!(taken.status, 200, "{}", taken.text());
    assert!(taken.json()["driver"].is_null());
    assert_viewer(&alice.post("/api/jog/heartbeat", ""), "heartbeat after take-back");
    let stopped = next_motion_event(&mut events, "motion_stopped", Duration::from_secs(10));
    assert!(
        stopped["reason"].as_str().unwrap().starts_with("heartbeat lost"),
        "{stopped}"
    );
    server.wait_until_idle(Duration::from_secs(10));
    assert_viewer(
        &alice.post("/api/jog", r#"{"axis":"z","delta":-0.02}"#),
        "after take-back",
    );
    assert_eq!(alice.get("/api/session").json()["role"], "viewer");
    assert_eq!(teacher.post("/api/jog", r#"{"axis":"z","delta":-0.02}"#).status, 200);
}

fn x_of(state: &Value) -> f64 {
    state["position"][0]
        .as_f64()
        .unwrap_or_else(|| panic!("no position: {state}"))
}

#[test]
fn hold_to_jog_goes_on_while_heartbeats_come_and_stops_within_half_a_second_when_they_stop() {
    let server = Server::start(&temp_config("hold-heartbeat"));
    let mut events = server.events();
    let start = x_of(&server.state());
    let answer = server.post("/api/jog/hold", r#"{"axis":"x","direction":1}"#);
    assert_eq!(answer.status, 200, "{}", answer.text());
    assert_eq!(answer.json()["motion"], "hold-to-jog x +");
    // Heartbeats every 100 ms for 1.5 s: three times the timeout, and it keeps going.
    let mut last_beat = std::time::Instant::now();
    let mut last_x = start;
    for i in 0..15 {
        std::thread::sleep(Duration::from_millis(100));
        let beat = server.post("/api/jog/heartbeat", "");
        last_beat = std::time::Instant::now();
        assert_eq!(beat.status, 200, "heartbeat {i}: {}", beat.text());
        assert_eq!(beat.json()["holding"], true);
        if i % 5 == 4 {
            let state = server.state();
            assert_eq!(state["motion"], "hold-to-jog x +", "{state}");
            assert!(x_of(&state) > last_x, "still moving along +x: {state}");
            last_x = x_of(&state);
        }
    }
    // Then silence: the motion stops, saying why, within 500 ms of the last heartbeat plus one 20 ms tick.
    let stopped = next_motion_event(&mut events, "motion_stopped", Duration::from_secs(10));
    let after = last_beat.elapsed();
    let reason = stopped["reason"].as_str().unwrap();
    assert!(reason.starts_with("heartbeat lost"), "{stopped}");
    let silence: f64 = reason
        .split("for ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no duration in {reason:?}"));
    assert!((0.5..=0.52).contains(&silence), "{reason}");
    // Not before the timeout, measured here too (the server's own figure above is the upper bound: this
    // side's clock also counts the machine's load).
    assert!(after >= Duration::from_millis(450), "{after:?}");
    let state = server.wait_until_idle(Duration::from_secs(10));
    let braked_at = x_of(&state);
    assert!(braked_at > start + 0.05, "it moved: {start} → {braked_at}");
    // Two publications later (at once on a change, every 500 ms at rest) it has not moved.
    let from = state["sequence"].as_u64().unwrap();
    let later = server.wait_for("two more publications", Duration::from_secs(10), |s| {
        s["sequence"].as_u64().unwrap() >= from + 2
    });
    assert!((x_of(&later) - braked_at).abs() < 1e-6, "and stands still");
    let late = server.post("/api/jog/heartbeat", "");
    assert_eq!(
        (late.status, late.json()["field"].as_str()),
        (409, Some("hold")),
        "{}",
        late.text()
    );
}

#[test]
fn a_released_hold_brakes_on_its_line_and_the_boundary_ends_one_with_its_reason() {
    let config = temp_config("hold-release");
    // A floor 10 cm below home, so the boundary is close.
    std::fs::write(&config, "[robot.limits]\nfloor_z_m = 0.9\n").unwrap();
    let server = Server::start(&config);
    let mut events = server.events();
    for (body, field) in [
        (r#"{"axis":"x","direction":2}"#, "direction"),
        (r#"{"axis":"w","direction":1}"#, "axis"),
        (r#"{"axis":"x"}"#, "direction"),
        (r#"{"axis":"x","direction":1,"speed":2}"#, "speed"),
    ] {
        let answer = server.post("/api/jog/hold", body);
        assert_eq!(
            (answer.status, answer.json()["field"].as_str()),
            (400, Some(field)),
            "{body}: {}",
            answer.text()
        );
    }
    assert_eq!(
        server.post("/api/jog/release", "").json()["released"],
        false,
        "nothing to release"
    );

    let before = server.state();
    assert_eq!(
        server.post("/api/jog/hold", r#"{"axis":"y","direction":-1}"#).status,
        200
    );
    let busy = server.post("/api/move", r#"{"target":[1.4,1.4,1.0]}"#);
    assert_eq!(
        (busy.status, busy.json()["moving"].as_str()),
        (409, Some("hold-to-jog y -")),
        "{}",
        busy.text()
    );
    // Heartbeats until it has moved 6 mm along -y, then the release.
    let y_before = before["position"][1].as_f64().unwrap();
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    loop {
        assert_eq!(server.post("/api/jog/heartbeat", "").status, 200);
        let y = server.state()["position"][1].as_f64().unwrap();
        if y < y_before - 0.006 {
            break;
        }
        assert!(std::time::Instant::now() < deadline, "the hold does not move: {y}");
        std::thread::sleep(Duration::from_millis(50));
    }
    let released = server.post("/api/jog/release", "");
    assert_eq!(released.json()["released"], true, "{}", released.text());
    let finished = next_motion_event(&mut events, "motion_finished", Duration::from_secs(10));
    assert_eq!(finished["motion"], "hold-to-jog y -");
    let state = server.wait_until_idle(Duration::from_secs(10));
    let (y0, y1) = (
        before["position"][1].as_f64().unwrap(),
        state["position"][1].as_f64().unwrap(),
    );
    assert!(y1 < y0 - 0.005, "it moved along -y: {y0} → {y1}");
    assert!(
        (state["position"][0].as_f64().unwrap() - 1.5).abs() < 2e-4,
        "on its line: {state}"
    );

    // Down to the floor, heartbeats all along: it ends at the boundary and says so.
    assert_eq!(
        server.post("/api/jog/hold", r#"{"axis":"z","direction":-1}"#).status,
        200
    );
    let stopped = loop {
        std::thread::sleep(Duration::from_millis(100));
        if server.post("/api/jog/heartbeat", "").status != 200 {
            break next_motion_event(&mut events, "motion_stopped", Duration::from_secs(10));
        }
    };
    let reason = stopped["reason"].as_str().unwrap();
    assert!(
        reason.contains("workspace boundary") && reason.contains("floor"),
        "{stopped}"
    );
    let z = server.wait_until_idle(Duration::from_secs(10))["position"][2]
        .as_f64()
        .unwrap();
    assert!((z - 0.9).abs() < 2e-3, "at the floor: {z}");
    // At the boundary, holding further down is refused at once, naming the rule.
    let refused = server.post("/api/jog/hold", r#"{"axis":"z","direction":-1}"#);
    assert_eq!(
        (refused.status, refused.json()["field"].as_str()),
        (422, Some("direction")),
        "{}",
        refused.text()
    );

    // The emergency stop ends a hold too.
    let up = server.post("/api/jog/hold", r#"{"axis":"z","direction":1}"#);
    assert_eq!(up.status, 200, "{}", up.text());
    assert_eq!(server.post("/api/stop", "").status, 200);
    let stopped = next_motion_event(&mut events, "motion_stopped", Duration::from_secs(10));
    assert_eq!(stopped["reason"], "emergency stop", "{stopped}");
}

#[test]
fn a_challenge_is_timed_its_distance_shown_live_and_success_detected_at_rest() {
    let server = Server::start(&temp_config("challenge-success"));
    let mut events = server.events();
    let start = server.post(
        "/api/challenge/start",
        r#"{"target":[1.5,1.5,0.95],"radius_m":0.01,"mode":"cartesian","student":"Alice"}"#,
    );
    assert_eq!(start.status, 200, "{}", start.text());
    // The timer runs.
    let state = server.wait_for("the challenge's timer", Duration::from_secs(10), |s| {
        s["challenge"]["elapsed_s"].as_f64().is_some_and(|t| t > 0.05)
    });
    let challenge = &state["challenge"];
    assert_eq!(
        (challenge["mode"].as_str(), challenge["student"].as_str()),
        (Some("cartesian"), Some("Alice"))
    );
    assert!(
        (challenge["distance_m"].as_f64().unwrap() - 0.05).abs() < 1e-6,
        "{state}"
    );
    assert!(challenge["elapsed_s"].as_f64().unwrap() > 0.05, "{state}");
    // In Cartesian mode the coil buttons and the shortcuts are off; a second challenge waits.
    for (path, body) in [
        ("/api/coil/step", r#"{"coil":"A","turns":0.5}"#),
        ("/api/coil/run", r#"{"coil":"A","direction":"wind"}"#),
        ("/api/positions/go", r#"{"name":"x"}"#),
        ("/api/programs/run", r#"{"name":"x"}"#),
    ] {
        let answer = server.post(path, body);
        assert_eq!(
            (answer.status, answer.json()["error"].as_str()),
            (409, Some("challenge")),
            "{path}: {}",
            answer.text()
        );
    }
    let again = server.post(
        "/api/challenge/start",
        r#"{"target":[1.4,1.5,1.0],"radius_m":0.01,"mode":"coils"}"#,
    );
    assert_eq!(
        (again.status, again.json()["field"].as_str()),
        (409, Some("challenge")),
        "{}",
        again.text()
    );

    // 3 cm down: 2 cm short, the challenge goes on with the new distance.
    assert_eq!(server.post("/api/jog", r#"{"axis":"z","delta":-0.03}"#).status, 200);
    let state = server.wait_until_idle(Duration::from_secs(5));
    let distance = state["challenge"]["distance_m"]
        .as_f64()
        .unwrap_or_else(|| panic!("{state}"));
    assert!((distance - 0.02).abs() < 2e-4, "{state}");
    // 2 cm more: the platform passes within 1 cm while moving; success only counts once it stands still.
    assert_eq!(server.post("/api/jog", r#"{"axis":"z","delta":-0.02}"#).status, 200);
    let ended = next_motion_event(&mut events, "challenge_ended", Duration::from_secs(5));
    let result = &ended["result"];
    assert_eq!(
        (result["success"].as_bool(), result["student"].as_str()),
        (Some(true), Some("Alice")),
        "{ended}"
    );
    assert!(
        result["distance_m"].as_f64().unwrap() < 1e-3,
        "detected at rest, not on the way: {ended}"
    );
    assert!(result["time_s"].as_f64().unwrap() > 0.5, "{ended}");
    assert!(server.state()["challenge"].is_null());
    let results = server.get("/api/challenge/results").json();
    assert_eq!(results.as_array().unwrap().len(), 1, "{results}");
    assert_eq!(results[0]["mode"], "cartesian");
    // The controls are all back.
    assert_eq!(server.post("/api/coil/step", r#"{"coil":"A","turns":0.1}"#).status, 200);
}

#[test]
fn in_coils_mode_a_student_has_only_the_coil_buttons_and_a_stopped_round_is_a_failure_in_the_csv() {
    let server = locked_server("challenge-coils", 4.0);
    let mut teacher = Device::new(&server);
    teacher.unlock();
    let mut student = Device::new(&server);
    assert_eq!(teacher.post("/api/positions/save", r#"{"name":"home"}"#).status, 200);
    for (body, status, field) in [
        (
            r#"{"target":[1.4,1.5,1.0],"radius_m":0,"mode":"coils"}"#,
            400,
            "radius_m",
        ),
        (r#"{"target":[1.4,1.5,1.0],"radius_m":0.02,"mode":"feet"}"#, 400, "mode"),
        (r#"{"target":"nowhere","radius_m":0.02,"mode":"coils"}"#, 404, "target"),
        (
            r#"{"target":[1.5,1.5,5.0],"radius_m":0.02,"mode":"coils"}"#,
            422,
            "target",
        ),
        (r#"{"target":"home","radius_m":0.02,"mode":"coils"}"#, 409, "target"),
        (
            r#"{"target":[1.4,1.5,1.0],"radius_m":0.02,"mode":"coils","time":3}"#,
            400,
            "time",
        ),
    ] {
        let answer = teacher.post("/api/challenge/start", body);
        assert_eq!(
            (answer.status, answer.json()["field"].as_str()),
            (status, Some(field)),
            "{body}: {}",
            answer.text()
        );
    }
    assert_viewer(
        &student.post(
            "/api/challenge/start",
            r#"{"target":[1.4,1.5,1.0],"radius_m":0.02,"mode":"coils"}"#,
        ),
        "student starts",
    );
    let started = teacher.post(
        "/api/challenge/start",
        r#"{"target":[1.4,1.5,1.0],"radius_m":0.02,"mode":"coils","student":"Smith, Bob"}"#,
    );
    assert_eq!(started.status, 200, "{}", started.text());
    let student_id = student.id();
    assert_eq!(
        teacher
            .post("/api/session/hand", &format!(r#"{{"client":"{student_id}"}}"#))
            .status,
        200
    );
    let jog = student.post("/api/jog", r#"{"axis":"x","delta":-0.1}"#);
    assert_eq!(
        (jog.status, jog.json()["error"].as_str()),
        (409, Some("challenge")),
        "{}",
        jog.text()
    );
    assert!(
        jog.json()["reason"].as_str().unwrap().contains("coils mode"),
        "{}",
        jog.text()
    );
    let step = student.post("/api/coil/step", r#"{"coil":"B","turns":-0.5}"#);
    assert_eq!(step.status, 200, "{}", step.text());
    server.wait_until_idle(Duration::from_secs(10));
    let own = student.post("/api/challenge/stop", "");
    assert_eq!(
        (own.status, own.json()["error"].as_str()),
        (403, Some("teacher_only")),
        "{}",
        own.text()
    );
    let stopped = teacher.post("/api/challenge/stop", "");
    assert_eq!(stopped.status, 200, "{}", stopped.text());
    assert_eq!(stopped.json()["success"], false);
    assert_eq!(
        teacher.post("/api/challenge/stop", "").status,
        409,
        "nothing left to stop"
    );

    let csv = student.get("/api/challenge/results.csv");
    assert_eq!(csv.status, 200);
    assert!(
        csv.head.to_ascii_lowercase().contains("content-type: text/csv"),
        "{}",
        csv.head
    );
    let text = csv.text();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2, "{text}");
    assert_eq!(
        lines[0],
        "student,mode,time_s,success,judged_by_eye,distance_m,radius_m,target_x,target_y,target_z"
    );
    assert!(lines[1].starts_with("\"Smith, Bob\",coils,"), "{text}");
    assert!(lines[1].contains(",false,"), "{text}");
    assert!(lines[1].ends_with(",0.0200,1.4000,1.5000,1.0000"), "{text}");
}
