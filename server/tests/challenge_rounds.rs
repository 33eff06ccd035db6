#![allow(clippy::unwrap_used)]

//! The seed's experiment with a real target shown by hand: the teacher presses "success" (judged by eye),
//! sends the platform back to the round's start for the next student, and the class summary compares the two
//! modes as the seed reports them.

mod common;

use common::{temp_config, Server};
use std::time::Duration;

fn point(value: &serde_json::Value) -> [f64; 3] {
    let p = value.as_array().expect("a point");
    [0, 1, 2].map(|i| p[i].as_f64().expect("a number"))
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn the_teacher_judges_success_sends_the_platform_back_to_the_start_and_the_summary_compares_the_modes() {
    let server = Server::start(&temp_config("challenge-rounds"));
    // Before any round there is no start to go back to.
    let early = server.post("/api/challenge/back_to_start", "");
    assert_eq!(
        (early.status, early.json()["said"]["code"].as_str()),
        (409, Some("no_challenge_round")),
        "{}",
        early.text()
    );
    let start = point(&server.state()["position"]);

    // Round 1: the student drives near a target the robot cannot see; the teacher judges it.
    let round = server.post(
        "/api/challenge/start",
        r#"{"target":[1.7,1.5,1.0],"radius_m":0.01,"mode":"cartesian","student":"Ada"}"#,
    );
    assert_eq!(round.status, 200, "{}", round.text());
    assert_eq!(server.post("/api/move", r#"{"target":[1.65,1.5,1.0]}"#).status, 200);
    server.wait_until_idle(Duration::from_secs(20));
    // While the round runs the platform stays where the student put it.
    let refused = server.post("/api/challenge/back_to_start", "");
    assert_eq!(
        (refused.status, refused.json()["said"]["code"].as_str()),
        (409, Some("challenge_running")),
        "{}",
        refused.text()
    );
    let judged = server.post("/api/challenge/success", "").json();
    assert_eq!(
        (judged["success"].as_bool(), judged["judged"].as_bool()),
        (Some(true), Some(true)),
        "{judged}"
    );
    // The distance recorded is the one the cable lengths give, 5 cm: outside the radius, yet judged a success.
    assert!((judged["distance_m"].as_f64().unwrap() - 0.05).abs() < 2e-3, "{judged}");
    assert!(distance(point(&judged["start"]), start) < 1e-3, "{judged}");
    assert!(server.state()["challenge"].is_null());
    assert_eq!(
        server.post("/api/challenge/success", "").json()["said"]["code"],
        "challenge_not_running"
    );

    // Back to the start: a motion under the lock (a second one is busy), ending where the round began.
    let back = server.post("/api/challenge/back_to_start", "");
    assert_eq!(back.status, 200, "{}", back.text());
    let busy = server.post("/api/move", r#"{"target":[1.5,1.4,1.0]}"#);
    assert_eq!(
        (busy.status, busy.json()["error"].as_str()),
        (409, Some("busy")),
        "{}",
        busy.text()
    );
    let rest = server.wait_until_idle(Duration::from_secs(20));
    assert!(distance(point(&rest["position"]), start) < 2e-3, "{rest}");

    // Round 2 detected by the robot; round 3, coils mode, ended without success.
    let round = server.post(
        "/api/challenge/start",
        r#"{"target":[1.5,1.6,1.0],"radius_m":0.02,"mode":"cartesian"}"#,
    );
    assert_eq!(round.status, 200, "{}", round.text());
    assert_eq!(server.post("/api/move", r#"{"target":[1.5,1.6,1.0]}"#).status, 200);
    server.wait_for("the detected success", Duration::from_secs(20), |s| {
        s["challenge"].is_null()
    });
    let round = server.post(
        "/api/challenge/start",
        r#"{"target":[1.5,1.5,0.9],"radius_m":0.02,"mode":"coils"}"#,
    );
    assert_eq!(round.status, 200, "{}", round.text());
    assert_eq!(server.post("/api/challenge/stop", "").status, 200);

    let results = server.get("/api/challenge/results").json();
    let judged_flags: Vec<_> = results
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["judged"].as_bool())
        .collect();
    assert_eq!(judged_flags, [Some(true), Some(false), Some(false)], "{results}");
    let summary = server.get("/api/challenge/summary").json();
    let (coils, cartesian) = (&summary[0], &summary[1]);
    let figures = |m: &serde_json::Value| {
        (
            m["mode"].as_str().map(str::to_string),
            m["rounds"].as_u64(),
            m["successes"].as_u64(),
            m["within_minute"].as_u64(),
        )
    };
    assert_eq!(
        figures(coils),
        (Some("coils".into()), Some(1), Some(0), Some(0)),
        "{summary}"
    );
    assert!(coils["median_s"].is_null(), "{summary}");
    assert_eq!(
        figures(cartesian),
        (Some("cartesian".into()), Some(2), Some(2), Some(2)),
        "{summary}"
    );
    let mean = (results[0]["time_s"].as_f64().unwrap() + results[1]["time_s"].as_f64().unwrap()) / 2.0;
    assert!(
        (cartesian["median_s"].as_f64().unwrap() - mean).abs() < 1e-9,
        "{summary}"
    );
    let csv = server.get("/api/challenge/results.csv").text();
    let first = csv.lines().nth(1).unwrap();
    assert!(
        first.starts_with("Ada,cartesian,") && first.contains(",true,true,"),
        "{csv}"
    );
}
