//! What the server says comes as a code with its numbers next to the English reason (docs/API.md, Errors), and
//! the drum radius edited from Setup.
// A test that meets unexpected data should panic with it; helpers outside #[test] functions too.
#![allow(clippy::unwrap_used)]

mod common;

use common::{next_motion_event, temp_config, Response, Server};
use std::time::Duration;

/// The refusal's `said` code, checked to be a code of its own (not the untranslated `detail`).
fn code(response: &Response) -> String {
    let body = response.json();
    let code = body["said"]["code"]
        .as_str()
        .unwrap_or_else(|| panic!("no said: {body}"))
        .to_string();
    assert_ne!(code, "detail", "{body}");
    assert!(!body["reason"].as_str().unwrap().is_empty(), "{body}");
    code
}

#[test]
fn refusals_and_what_the_server_pushes_carry_their_codes() {
    let server = Server::start(&temp_config("said"));
    let mut events = server.events();

    // 422 unreachable: the refusal itself, and the geometry's English words in `reason`.
    let below = server.post("/api/move", r#"{"target":[1.5,1.5,-1]}"#);
    assert_eq!(
        (below.status, code(&below).as_str()),
        (422, "unreachable"),
        "{}",
        below.text()
    );
    assert_eq!(below.json()["said"]["refusal"], below.json()["refusal"]);
    assert!(below.json()["reason"].as_str().unwrap().contains("below the floor"));

    // 409 busy, naming what moves as a code too.
    assert_eq!(server.post("/api/move", r#"{"target":[1.5,1.5,0.5]}"#).status, 200);
    let busy = server.post("/api/jog", r#"{"axis":"x","delta":0.05}"#);
    assert_eq!((busy.status, code(&busy).as_str()), (409, "busy"), "{}", busy.text());
    let moving = &busy.json()["said"]["moving"];
    assert_eq!(moving["kind"], "move_to", "{}", busy.text());
    assert_eq!(
        busy.json()["reason"],
        "busy: move to (1.500, 1.500, 0.500) is running; press Stop or wait for it to finish"
    );
    // The state names the motion from its next publication on (the monitor's 20 ms tick).
    let state = server.wait_for(
        "the state to name the move",
        std::time::Duration::from_secs(10),
        |state| !state["motion_name"].is_null(),
    );
    assert_eq!(state["motion_name"], *moving, "{state}");
    assert_eq!(state["motion"], "move to (1.500, 1.500, 0.500)");

    // The emergency stop's event.
    assert_eq!(server.post("/api/stop", "{}").status, 200);
    let stopped = next_motion_event(&mut events, "motion_stopped", Duration::from_secs(5));
    assert_eq!(stopped["said"]["code"], "emergency_stop", "{stopped}");
    assert_eq!(stopped["reason"], "emergency stop");
    server.wait_until_idle(Duration::from_secs(10));

    // 404 not_found and 409 not_ready.
    let nowhere = server.post("/api/positions/go", r#"{"name":"nowhere"}"#);
    assert_eq!((nowhere.status, code(&nowhere).as_str()), (404, "no_saved_position"));
    assert_eq!(nowhere.json()["said"]["name"], "nowhere");
    let no_hold = server.post("/api/jog/heartbeat", "{}");
    assert_eq!((no_hold.status, code(&no_hold).as_str()), (409, "hold_not_running"));

    // A coil unplugged: its status line, a refusal naming it, and a 503 drive for a command that fails.
    assert_eq!(
        server.post("/api/sim/fault", r#"{"coil":"A","fault":"detach"}"#).status,
        200
    );
    let detached = server.wait_for("coil A red", Duration::from_secs(5), |s| {
        s["coils"][0]["status"] == "error"
    });
    assert_eq!(
        detached["coils"][0]["said"]["fault"]["kind"], "not_detected",
        "{detached}"
    );
    assert_eq!(detached["coils"][0]["message"], "motor not detected");
    let refused = server.post("/api/jog", r#"{"axis":"x","delta":0.05}"#);
    assert_eq!(
        (refused.status, code(&refused).as_str()),
        (409, "coil_not_ready"),
        "{}",
        refused.text()
    );
    assert_eq!(server.post("/api/sim/reset", "{}").status, 200);
    let fail = r#"{"coil":"B","fault":"fail_next","message":"cable snagged"}"#;
    assert_eq!(server.post("/api/sim/fault", fail).status, 200);
    let drive = server.post("/api/coil/step", r#"{"coil":"B","turns":0.5}"#);
    assert_eq!(
        (drive.status, code(&drive).as_str()),
        (503, "coil_fault"),
        "{}",
        drive.text()
    );
    assert_eq!(drive.json()["said"]["fault"]["detail"], "cable snagged");
    assert_eq!(drive.json()["reason"], "coil B: communication failed: cable snagged");

    // 400 invalid for a rule the server knows by name.
    let radius = server.post(
        "/api/challenge/start",
        r#"{"target":[1.4,1.5,1],"radius_m":5,"mode":"coils"}"#,
    );
    assert_eq!(
        (radius.status, code(&radius).as_str()),
        (400, "radius_range"),
        "{}",
        radius.text()
    );
}

#[test]
fn the_drum_radius_is_checked_saved_and_used_for_the_next_motion() {
    let config = temp_config("drum");
    let server = Server::start_with(&config, 10.0);
    let before = std::fs::read_to_string(&config).unwrap();
    for bad in [
        r#"{"drum_radius_m":0.5}"#,
        r#"{"drum_radius_m":0}"#,
        r#"{"drum_radius_m":-0.01}"#,
    ] {
        let refused = server.post("/api/robot/drum", bad);
        assert_eq!(refused.status, 400, "{bad}: {}", refused.text());
        assert_eq!(refused.json()["field"], "drum_radius_m");
        assert_eq!(code(&refused), "drum_radius_range");
    }
    assert_eq!(
        std::fs::read_to_string(&config).unwrap(),
        before,
        "a refusal changes nothing"
    );

    // The seed's drum by default: half a turn is 3.5 cm.
    let winch = &server.get("/api/robot").json()["robot"]["winches"][0];
    let radius = winch["drum_radius_m"].as_f64().unwrap();
    assert!((std::f64::consts::PI * radius - 0.035).abs() < 1e-12, "{winch}");

    let answer = server.post("/api/robot/drum", r#"{"drum_radius_m":0.02}"#);
    assert_eq!(answer.status, 200, "{}", answer.text());
    for winch in answer.json()["robot"]["winches"].as_array().unwrap() {
        assert_eq!(winch["drum_radius_m"], 0.02, "{winch}");
    }
    let start = server.state()["coils"][1]["length"].as_f64().unwrap();
    assert_eq!(
        server.post("/api/coil/step", r#"{"coil":"B","turns":-0.5}"#).status,
        200
    );
    let state = server.wait_until_idle(Duration::from_secs(10));
    let paid = state["coils"][1]["length"].as_f64().unwrap() - start;
    assert!(
        (paid - std::f64::consts::PI * 0.02).abs() < 1e-4,
        "half a turn of a 2 cm drum: {paid}"
    );
    assert!(server.terminate().success());

    let server = Server::start(&config);
    assert_eq!(
        server.get("/api/robot").json()["robot"]["winches"][3]["drum_radius_m"],
        0.02
    );
}

#[test]
fn too_few_good_poses_and_a_configuration_that_cannot_be_saved_carry_their_codes() {
    let config = temp_config("said-unsaved");
    // A floor 60 cm below the coils: the workspace is a thin slab.
    std::fs::write(&config, "[robot.limits]\nfloor_z_m = 1.4\n").unwrap();
    let server = Server::start(&config);

    // The Calibration page's largest count, more poses than that slab holds: how many there are, as a code.
    let propose = server.post("/api/calibration/propose", r#"{"count":60}"#);
    assert_eq!(
        (propose.status, code(&propose).as_str()),
        (400, "few_good_poses"),
        "{}",
        propose.text()
    );
    let available = propose.json()["said"]["available"].as_u64().unwrap();
    assert!(available > 0 && available < 60, "{}", propose.text());
    assert_eq!(
        propose.json()["reason"],
        format!("only {available} well-conditioned reachable poses exist (σ_min ≥ 0.4): ask for fewer")
    );
    assert_eq!(propose.json()["field"], "count");

    // The configuration's folder turns into a file: no write can land there, even as root. The save is
    // refused as a code naming the file, and nothing changed.
    let folder = config.parent().unwrap().to_path_buf();
    std::fs::remove_dir_all(&folder).unwrap();
    std::fs::write(&folder, "not a folder").unwrap();
    let save = server.post("/api/positions/save", r#"{"name":"desk"}"#);
    std::fs::remove_file(&folder).unwrap();
    assert_eq!(
        (save.status, code(&save).as_str()),
        (500, "config_not_saved"),
        "{}",
        save.text()
    );
    assert_eq!(save.json()["error"], "config");
    assert_eq!(save.json()["said"]["path"], config.display().to_string());
    let reason = save.json()["reason"].as_str().unwrap().to_string();
    assert!(
        reason.starts_with(&format!("cannot save the configuration file {}: ", config.display())),
        "{reason}"
    );
    assert_eq!(server.get("/api/positions").json(), serde_json::json!([]));
}
