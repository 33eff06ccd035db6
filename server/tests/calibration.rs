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
    // The default σ of a known position: 1 mm, tight enough for the verdict's cable-zero threshold.
    assert_eq!(f(&home["sigma_m"]), 0.001);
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

/// A small deterministic "tape noise" in [−0.8, 0.8] mm.
fn noise(k: usize) -> f64 {
    let x = ((k as f64 + 1.0) * 12.9898).sin() * 43_758.545_3;
    (x - x.floor() - 0.5) * 0.0016
}

/// Waits until the simulated winches have taken up every cable's slack (they do within 20 ms at rest) and the
/// take-up no longer holds the motion lock.
fn wait_taut(server: &Server) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(5);
    loop {
        let truth = server.get("/api/sim/truth").json();
        let slack = truth["slack_mm"].as_array().unwrap().iter().map(f).fold(0.0, f64::max);
        if slack < 0.05 && server.state()["motion"].is_null() {
            return;
        }
        assert!(std::time::Instant::now() < deadline, "a cable stays slack: {truth}");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[test]
fn self_calibration_on_the_simulator_finds_the_true_coils_and_undo_restores_the_old_ones() {
    let config = temp_config("calib-e2e");
    // A saved position 0.16 m below the configured coils: the true B and D hang lower, so it will not stay
    // reachable. The motion limits four times the defaults: the poses are what is tested, not the trip between.
    std::fs::write(
        &config,
        "[motion]\nmax_speed_m_s = 0.4\nmax_accel_m_s2 = 0.8\nmax_cable_speed_m_s = 0.4\nmax_cable_accel_m_s2 = 1.2\n\n\
         [[positions]]\nname = \"near the ceiling\"\nposition = [1.5, 1.5, 1.84]\nlengths = [2.14, 2.14, 2.14, 2.14]\n",
    )
    .unwrap();
    let server = Server::start_args(&config, &["--sim-time-scale", "25", "--sim-coil-error-m", "0.03"], &[]);
    let configured: Vec<[f64; 3]> = server.get("/api/robot").json()["robot"]["coils"]
        .as_array()
        .unwrap()
        .iter()
        .map(point)
        .collect();
    let truth = server.get("/api/sim/truth").json();
    let true_coils: Vec<[f64; 3]> = truth["coils"].as_array().unwrap().iter().map(point).collect();
    let worst_before = configured
        .iter()
        .zip(&true_coils)
        .map(|(a, b)| distance(*a, *b))
        .fold(0.0, f64::max);
    assert!(worst_before > 0.02, "the true coils differ by a few cm: {worst_before}");
    // The platform really hangs at home; the configured geometry sees it elsewhere, with a residual.
    assert!(distance(point(&truth["platform"]), [1.5, 1.5, 1.0]) < 1e-5, "{truth}");
    let state = server.state();
    assert!(distance(point(&state["position"]), [1.5, 1.5, 1.0]) > 0.005, "{state}");
    assert!(f(&state["residual_mm"]) > 0.1, "{state}");

    // The home pose with its known position at the default σ, then every other proposed pose.
    let home = server.post("/api/calibration/record", r#"{"known_position": [1.5, 1.5, 1.0]}"#);
    assert_eq!(home.status, 200, "{}", home.text());
    let proposed = server.post("/api/calibration/propose", r#"{"count": 12}"#).json();
    for pose in proposed["poses"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["is_home"] == false)
    {
        let p = point(&pose["position"]);
        let moved = server.post("/api/move", &format!(r#"{{"target":[{},{},{}]}}"#, p[0], p[1], p[2]));
        assert_eq!(moved.status, 200, "{pose}: {}", moved.text());
        server.wait_until_idle(std::time::Duration::from_secs(60));
        wait_taut(&server);
        let recorded = server.post("/api/calibration/record", "");
        assert_eq!(recorded.status, 200, "{}", recorded.text());
    }
    // Priors from the true geometry with sub-millimetre noise.
    let names = ["A", "B", "C", "D"];
    let mut tape = Vec::new();
    for i in 0..4 {
        for j in i + 1..4 {
            let d = distance(true_coils[i], true_coils[j]) + noise(tape.len());
            tape.push(format!(
                r#"{{"pair":"{}{}","distance_m":{d},"sigma_m":0.001}}"#,
                names[i], names[j]
            ));
        }
    }
    let heights: Vec<String> = (0..4)
        .map(|i| {
            let h = true_coils[i][2] + noise(10 + i);
            format!(r#"{{"coil":"{}","height_m":{h},"sigma_m":0.001}}"#, names[i])
        })
        .collect();
    let priors = server.post(
        "/api/calibration/priors",
        &format!(r#"{{"tape":[{}],"heights":[{}]}}"#, tape.join(","), heights.join(",")),
    );
    assert_eq!(priors.status, 200, "{}", priors.text());

    let fit = server.post("/api/calibration/fit", "");
    assert_eq!(fit.status, 200, "{}", fit.text());
    let report = fit.json();
    assert_eq!(report["poses"].as_array().unwrap().len(), 12, "{report}");
    assert_eq!(server.get("/api/calibration").json()["report"], report);
    // Exact simulated counts, priors with under 1 mm of noise: the verdict passes.
    assert_eq!(report["verdict"]["passed"], true, "{report}");
    let applied = server.post("/api/calibration/apply", "");
    assert_eq!(applied.status, 200, "{}", applied.text());
    let applied = applied.json();
    assert_eq!(applied["history"], 1, "{applied}");
    let unreachable = applied["unreachable"].as_array().unwrap();
    assert_eq!(unreachable.len(), 1, "{applied}");
    assert_eq!(unreachable[0]["name"], "near the ceiling");
    assert!(
        unreachable[0]["reason"].as_str().unwrap().contains("below coil"),
        "{applied}"
    );
    // Every configured coil is now within its reported 95 % figure (or 5 mm) of the true one.
    let fitted: Vec<[f64; 3]> = applied["robot"]["robot"]["coils"]
        .as_array()
        .unwrap()
        .iter()
        .map(point)
        .collect();
    for (i, (fitted, truth)) in fitted.iter().zip(&true_coils).enumerate() {
        let error = distance(*fitted, *truth);
        let figure = f(&report["coil_uncertainty"][i]["semi_axes_95_m"][0]).max(0.005);
        assert!(
            error <= figure,
            "coil {}: {error} m off, figure {figure} m: {report}",
            names[i]
        );
    }
    // The configured geometry now sees the platform where it really is.
    let state = server.wait_until_idle(std::time::Duration::from_secs(5));
    let platform = point(&server.get("/api/sim/truth").json()["platform"]);
    assert!(
        distance(point(&state["position"]), platform) < 0.005,
        "{state} vs {platform:?}"
    );
    assert!(f(&state["residual_mm"]) < 0.5, "{state}");
    let file = std::fs::read_to_string(&config).unwrap();
    assert!(file.contains("[[calibration_history]]"), "{file}");
    // The fit was used: applying it again is refused.
    refused(&server.post("/api/calibration/apply", ""), 409, "report");

    // Undo: the configured coils are back, the history empty.
    let undone = server.post("/api/calibration/undo", "");
    assert_eq!(undone.status, 200, "{}", undone.text());
    let undone = undone.json();
    assert_eq!(undone["history"], 0, "{undone}");
    assert_eq!(undone["unreachable"].as_array().unwrap().len(), 0, "{undone}");
    let back: Vec<[f64; 3]> = undone["robot"]["robot"]["coils"]
        .as_array()
        .unwrap()
        .iter()
        .map(point)
        .collect();
    assert_eq!(back, configured);
    refused(&server.post("/api/calibration/undo", ""), 409, "calibration_history");
}
