#![allow(clippy::unwrap_used)]

//! Programs kept in the configuration: saved only when they compile and can be carried out, kept across a
//! restart, deleted; and the stored sequences offered as programs, in the configuration's language, that do
//! what the sequence does.

mod common;

use common::{temp_config, Server};
use serde_json::json;
use std::time::Duration;

fn save(server: &Server, name: &str, source: &str) -> common::Response {
    server.post(
        "/api/programs/save",
        &json!({ "name": name, "source": source }).to_string(),
    )
}

fn listed(server: &Server) -> Vec<serde_json::Value> {
    server.get("/api/programs").json().as_array().unwrap().clone()
}

#[test]
fn a_program_is_saved_only_when_it_can_run_survives_a_restart_and_is_deleted() {
    let config = temp_config("stored-programs");
    let server = Server::start(&config);
    assert!(listed(&server).is_empty());

    let broken = save(&server, "tour", "move to (1, 1, 1)\nmove to (1, 1)");
    assert_eq!(broken.status, 400, "{}", broken.text());
    let broken = broken.json();
    assert_eq!(broken["field"], "source", "{broken}");
    assert_eq!(broken["said"]["diagnostics"][0]["span"]["start"]["line"], 2, "{broken}");
    let outside = save(&server, "tour", "move to (1, 1, 1)\nmove to (9, 1, 1)");
    assert_eq!(outside.status, 400, "{}", outside.text());
    assert_eq!(
        outside.json()["said"]["line"],
        2,
        "the line of the target outside: {}",
        outside.text()
    );
    let unnamed = save(&server, " tour", "wait 1 s");
    assert_eq!((unnamed.status, unnamed.json()["field"].clone()), (400, json!("name")));
    assert!(listed(&server).is_empty(), "nothing refused was kept");

    let source = "repeat 2 {\n  move by (0.1, 0, 0)\n  move by (-0.1, 0, 0)\n}";
    assert_eq!(save(&server, "tour", source).status, 200);
    assert_eq!(
        save(&server, "tour", &format!("# again\n{source}")).status,
        200,
        "replaced"
    );
    server.kill();

    let server = Server::start(&config);
    let programs = listed(&server);
    assert_eq!(programs.len(), 1, "{programs:?}");
    assert_eq!(programs[0]["name"], "tour");
    assert_eq!(programs[0]["source"], format!("# again\n{source}"));
    assert_eq!(programs[0]["from_sequence"], false);
    let file = std::fs::read_to_string(&config).unwrap();
    assert!(file.contains("[[programs]]"), "{file}");

    let missing = server.post("/api/programs/delete", r#"{"name":"square"}"#);
    assert_eq!(missing.status, 404, "{}", missing.text());
    assert_eq!(missing.json()["said"]["code"], "no_program", "{}", missing.text());
    assert_eq!(server.post("/api/programs/delete", r#"{"name":"tour"}"#).status, 200);
    assert!(listed(&server).is_empty());
}

#[test]
fn a_stored_sequence_loads_as_a_program_in_the_classes_language_and_goes_where_the_sequence_goes() {
    let config = temp_config("sequence-as-program");
    std::fs::write(
        &config,
        "language = \"fr\"\n\n[[sequences]]\nname = \"aller-retour\"\nsteps = [\n  { kind = \"go_to\", target = [1.2, 1.0, 1.0] },\n  { kind = \"wait\", seconds = 0.2 },\n  { kind = \"repeat\", times = 2, steps = [{ kind = \"move_by\", delta = [0.1, 0.0, 0.0] }] },\n]\n",
    )
    .unwrap();
    let server = Server::start(&config);
    let programs = listed(&server);
    assert_eq!(programs.len(), 1, "{programs:?}");
    let program = &programs[0];
    assert_eq!(
        (program["name"].as_str(), program["from_sequence"].as_bool()),
        (Some("aller-retour"), Some(true))
    );
    let source = program["source"].as_str().unwrap();
    assert!(
        source.contains("aller à (1.2, 1, 1)") && source.contains("répéter 2"),
        "French keywords: {source}"
    );

    let checked = server
        .post("/api/programs/check", &json!({ "source": source }).to_string())
        .json();
    assert_eq!(checked["ok"], true, "{checked}");
    let started = server.post("/api/programs/run", &json!({ "source": source }).to_string());
    assert_eq!(started.status, 200, "{}", started.text());
    let end = server.wait_for("the program's end", Duration::from_secs(30), |s| {
        s["program"]["running"] == false
    });
    assert_eq!(end["program"]["ended"]["cause"], "finished", "{end}");
    let by_program = end["position"].clone();

    // The sequence itself, from the same start, ends at the same place; it keeps its own API.
    assert_eq!(server.post("/api/move", r#"{"target":[1.0,1.0,1.0]}"#).status, 200);
    server.wait_until_idle(Duration::from_secs(20));
    assert_eq!(
        server.post("/api/sequences/run", r#"{"name":"aller-retour"}"#).status,
        200
    );
    let end = server.wait_for("the sequence's end", Duration::from_secs(30), |s| {
        s["sequence_run"]["running"] == false
    });
    for axis in 0..3 {
        let (a, b) = (
            by_program[axis].as_f64().unwrap(),
            end["position"][axis].as_f64().unwrap(),
        );
        assert!(
            (a - b).abs() < 2e-3,
            "axis {axis}: program {by_program}, sequence {}",
            end["position"]
        );
    }
    assert!((by_program[0].as_f64().unwrap() - 1.4).abs() < 2e-3, "{by_program}");
    // A saved program of the same name takes the sequence's place in the list.
    assert_eq!(save(&server, "aller-retour", "attendre 1 s").status, 200);
    let programs = listed(&server);
    assert_eq!(programs.len(), 1);
    assert_eq!(programs[0]["from_sequence"], false);
}
