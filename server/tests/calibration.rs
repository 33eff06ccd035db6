//! Trilateration report and self-calibration over real HTTP against the server with the simulated robot.
// A test that meets unexpected data should panic with it; helpers outside #[test] functions too.
#![allow(clippy::unwrap_used)]

mod common;

use common::{temp_config, Server};
use serde_json::Value;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn the_trilateration_report_gives_sensitivities_the_coplanarity_warning_and_the_convention() {
    let server = Server::start(&temp_config("trilat-report"));
    let answer = server.post(
        "/api/trilaterate/report",
        r#"{"distances":{"ab":3,"ac":4.242641,"ad":3,"bc":3,"bd":4.242641,"cd":3},"heights":[2,2,2,2],
            "tape_error_m":0.005}"#,
    );
    assert_eq!(answer.status, 200, "{}", answer.text());
    let report = answer.json();
    let coils = report["solution"]["coils"].as_array().unwrap();
    assert_eq!(coils.len(), 4);
    assert!(
        (f(&coils[2][0]) - 3.0).abs() < 1e-3 && (f(&coils[2][1]) - 3.0).abs() < 1e-3,
        "{report}"
    );
    assert!(report["convention"].as_str().unwrap().contains("counter-clockwise"));
    assert_eq!(f(&report["tape_error_m"]), 0.005);
    let sensitivity = report["sensitivity"].as_array().unwrap();
    assert_eq!(sensitivity.len(), 4);
    assert_eq!(sensitivity[0]["coil"], "A");
    for coil in &sensitivity[1..] {
        let worst = f(&coil["worst_displacement_m"]);
        assert!(worst > 0.0 && worst < 0.05, "{coil}");
        assert!(coil["summary"].as_str().unwrap().contains("±5 mm"), "{coil}");
    }
    // All four coils at 2 m: the six distances alone cannot tell the heights apart.
    assert_eq!(report["coplanarity"]["distances_cannot_tell_heights"], true, "{report}");
    // Without tape_error_m the default ±5 mm is used.
    let default = server.post(
        "/api/trilaterate/report",
        r#"{"distances":{"ab":3,"ac":4.242641,"ad":3,"bc":3,"bd":4.242641,"cd":3},"heights":[2,2,2,2]}"#,
    );
    assert_eq!(default.status, 200, "{}", default.text());
    assert_eq!(f(&default.json()["tape_error_m"]), 0.005);
}

#[test]
fn a_bad_trilateration_report_request_names_the_field() {
    let server = Server::start(&temp_config("trilat-report-bad"));
    let d = r#""distances":{"ab":3,"ac":4.242641,"ad":3,"bc":3,"bd":4.242641,"cd":3}"#;
    let cases = [
        (format!(r#"{{{d},"heights":[2,2,2]}}"#), 400, "heights"),
        (format!(r#"{{{d},"heights":[2,2,"x",2]}}"#), 400, "heights[2]"),
        (
            format!(r#"{{{d},"heights":[2,2,2,2],"tape_error_m":-1}}"#),
            400,
            "tape_error_m",
        ),
        (format!(r#"{{{d},"heights":[2,2,2,2],"tape":1}}"#), 400, "tape"),
        (
            r#"{"distances":{"ab":"x","ac":4,"ad":3,"bc":3,"bd":4,"cd":3},"heights":[2,2,2,2]}"#.to_string(),
            400,
            "distances.ab",
        ),
        (
            r#"{"distances":{"ab":3,"ac":4.24,"ad":3,"bc":3,"bd":4.24,"cd":9},"heights":[2,2,2,2]}"#.to_string(),
            422,
            "ACD",
        ),
    ];
    for (body, status, field) in cases {
        let answer = server.post("/api/trilaterate/report", &body);
        assert_eq!(answer.status, status, "{body}: {}", answer.text());
        let json = answer.json();
        let named = json["field"].as_str().unwrap_or_default();
        assert!(
            named.contains(field),
            "{body}: field {named:?} should name {field:?}: {json}"
        );
        assert!(!json["reason"].as_str().unwrap_or_default().is_empty(), "{json}");
    }
}

fn point(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap_or_else(|| panic!("not a point: {v}"));
    [f(&a[0]), f(&a[1]), f(&a[2])]
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn refused(answer: &common::Response, status: u16, field: &str) -> String {
    assert_eq!(answer.status, status, "{}", answer.text());
    let json = answer.json();
    assert_eq!(json["field"], field, "{json}");
    json["reason"].as_str().unwrap_or_default().to_string()
}

#[test]
fn the_calibration_session_proposes_records_and_refuses_what_cannot_determine_the_robot() {
    let server = Server::start_with(&temp_config("calib-session"), 20.0);
    let empty = server.get("/api/calibration").json();
    assert_eq!(empty["poses"].as_array().unwrap().len(), 0, "{empty}");
    assert!(empty["report"].is_null());
    assert_eq!(empty["history"], 0);

    // Proposed poses: home first, every one reachable and well conditioned.
    let proposed = server.post("/api/calibration/propose", r#"{"count": 12}"#);
    assert_eq!(proposed.status, 200, "{}", proposed.text());
    let poses = proposed.json()["poses"].as_array().unwrap().clone();
    assert_eq!(poses.len(), 12);
    assert_eq!(poses[0]["is_home"], true);
    for pose in &poses {
        assert!(f(&pose["sigma_min"]) >= 0.4, "{pose}");
        let p = point(&pose["position"]);
        let ik = server.post(
            "/api/kinematics/ik",
            &format!(r#"{{"point":[{},{},{}]}}"#, p[0], p[1], p[2]),
        );
        assert_eq!(ik.json()["reachable"], true, "{pose}: {}", ik.text());
    }
    refused(
        &server.post("/api/calibration/propose", r#"{"count": 0}"#),
        400,
        "count",
    );
    refused(
        &server.post("/api/calibration/propose", r#"{"count": 5000}"#),
        400,
        "count",
    );
    refused(
        &server.post("/api/calibration/propose", r#"{"count": "x"}"#),
        400,
        "count",
    );

    // No pose yet: the fit says what to add.
    let reason = refused(&server.post("/api/calibration/fit", ""), 422, "poses");
    assert!(reason.contains("add"), "{reason}");

    // Recording: σ belongs to a known position; a detached coil is named; a running motion is named.
    refused(
        &server.post("/api/calibration/record", r#"{"sigma_m": 0.01}"#),
        400,
        "sigma_m",
    );
    refused(
        &server.post("/api/calibration/record", r#"{"known": [1, 2, 3]}"#),
        400,
        "known",
    );
    let home = server.post("/api/calibration/record", r#"{"known_position": [1.5, 1.5, 1.0]}"#);
    assert_eq!(home.status, 200, "{}", home.text());
    let home = home.json();
    assert_eq!(home["number"], 1);
    assert_eq!(home["counts"].as_array().unwrap().len(), 4);
    assert_eq!(f(&home["sigma_m"]), 0.002);
    assert!(distance(point(&home["position"]), [1.5, 1.5, 1.0]) < 1e-6, "{home}");
    let fault = server.post("/api/sim/fault", r#"{"coil": "C", "fault": "detach"}"#);
    assert_eq!(fault.status, 200, "{}", fault.text());
    let reason = refused(&server.post("/api/calibration/record", ""), 409, "C");
    assert!(reason.contains("not detected"), "{reason}");
    server.post("/api/sim/fault", r#"{"coil": "C", "fault": "attach"}"#);
    let reason = refused(&server.post("/api/calibration/record", ""), 409, "C");
    assert!(reason.contains("not zeroed"), "{reason}");
    assert_eq!(server.post("/api/sim/reset", "").status, 200);
    let moving = server.post("/api/move", r#"{"target": [1.0, 1.0, 0.5]}"#);
    assert_eq!(moving.status, 200, "{}", moving.text());
    let busy = server.post("/api/calibration/record", "");
    assert_eq!(busy.status, 409, "{}", busy.text());
    assert_eq!(busy.json()["error"], "busy");
    server.wait_until_idle(std::time::Duration::from_secs(30));
    assert_eq!(server.post("/api/calibration/record", "").status, 200);

    // Two poses: too few, and the reason says how many to add.
    let reason = refused(&server.post("/api/calibration/fit", ""), 422, "poses");
    assert!(reason.contains("more"), "{reason}");

    // Priors: checked and named, then kept with their σ.
    refused(
        &server.post(
            "/api/calibration/priors",
            r#"{"tape": [{"pair": "AE", "distance_m": 3}]}"#,
        ),
        400,
        "tape[0].pair",
    );
    refused(
        &server.post(
            "/api/calibration/priors",
            r#"{"tape": [{"pair": "AB", "distance_m": -3}]}"#,
        ),
        400,
        "tape[0].distance_m",
    );
    refused(
        &server.post(
            "/api/calibration/priors",
            r#"{"heights": [{"coil": "A", "height_m": 2, "sigma_m": 0}]}"#,
        ),
        400,
        "heights[0].sigma_m",
    );
    let priors = server.post(
        "/api/calibration/priors",
        r#"{"tape": [{"pair": "ba", "distance_m": 3}], "heights": [{"coil": "c", "height_m": 2, "sigma_m": 0.002}]}"#,
    );
    assert_eq!(priors.status, 200, "{}", priors.text());
    let session = server.get("/api/calibration").json();
    assert_eq!(session["poses"].as_array().unwrap().len(), 2, "{session}");
    assert_eq!(session["priors"]["tape"][0]["pair"], "AB", "{session}");
    assert_eq!(f(&session["priors"]["tape"][0]["sigma_m"]), 0.001, "{session}");
    assert_eq!(session["priors"]["heights"][0]["coil"], "C", "{session}");

    // Nothing fitted: nothing to apply, nothing to undo.
    refused(&server.post("/api/calibration/apply", ""), 409, "report");
    refused(&server.post("/api/calibration/undo", ""), 409, "calibration_history");

    assert_eq!(server.post("/api/calibration/clear", "").json()["cleared"], true);
    let cleared = server.get("/api/calibration").json();
    assert_eq!(cleared["poses"].as_array().unwrap().len(), 0, "{cleared}");
    assert_eq!(cleared["priors"]["tape"].as_array().unwrap().len(), 0, "{cleared}");
}
