#![allow(clippy::unwrap_used)]

//! Programs kept in the configuration: saved only when they compile and can be carried out, kept across a
//! restart, deleted; and the sequences of a configuration the previous version wrote, read as programs —
//! nothing lost, in the configuration's language, a name already taken resolved where it shows — that do
//! what the sequence did, the file rewritten with only `[[programs]]` at its next write.

mod common;

use cablebot_shared::program_steps::{read, read_loose, Step};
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
    let file = std::fs::read_to_string(&config).unwrap();
    assert!(file.contains("[[programs]]"), "{file}");

    let missing = server.post("/api/programs/delete", r#"{"name":"square"}"#);
    assert_eq!(missing.status, 404, "{}", missing.text());
    assert_eq!(missing.json()["said"]["code"], "no_program", "{}", missing.text());
    assert_eq!(server.post("/api/programs/delete", r#"{"name":"tour"}"#).status, 200);
    assert!(listed(&server).is_empty());
}

/// The configuration the previous version wrote (with `[[sequences]]` and `[[programs]]`): a saved position
/// "above the desk"; the sequences "square", "there and back" and "dip"; the programs "dip" (another program)
/// and "there and back" (that sequence, taken into the programs editor and saved under its name).
const PREVIOUS: &str = include_str!("data/sequences-0.1.toml");

/// The steps of every `[[sequences]]` table of a configuration's text, by name.
fn sequences_in(text: &str) -> Vec<(String, Vec<Step>)> {
    let file: toml::Value = toml::from_str(text).unwrap();
    file["sequences"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let steps = serde_json::to_value(&s["steps"]).unwrap();
            (
                s["name"].as_str().unwrap().to_string(),
                serde_json::from_value(steps).unwrap(),
            )
        })
        .collect()
}

#[test]
fn a_configuration_with_sequences_from_the_previous_version_is_read_as_programs_nothing_lost() {
    let config = temp_config("previous-version");
    std::fs::write(&config, PREVIOUS).unwrap();
    let server = Server::start(&config);
    let programs = listed(&server);
    let names: Vec<&str> = programs.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["dip", "there and back", "square", "dip (sequence)"],
        "{programs:?}"
    );
    let source = |name: &str| {
        programs
            .iter()
            .find(|p| p["name"] == name)
            .and_then(|p| p["source"].as_str())
            .unwrap()
            .to_string()
    };
    assert_eq!(
        source("square"),
        "move to (1.2, 1.2, 1)\nrepeat 2 {\n  move by (0.3, 0, 0)\n  wait 1 s\n}\ngo \"above the desk\"\n"
    );
    assert_eq!(
        source("dip"),
        "every bump {\n  wait 2 s\n}\n",
        "the program of that name is kept"
    );
    assert!(
        source("dip (sequence)").starts_with("# The sequence \"dip\": a program had that name already.\n"),
        "the renamed one says why: {}",
        source("dip (sequence)")
    );
    // Nothing lost: every sequence's steps are a program's, shown as steps.
    for (name, steps) in sequences_in(PREVIOUS) {
        let found = programs.iter().any(|p| {
            let text = p["source"].as_str().unwrap();
            read(text).is_some_and(|(shown, _)| shown.steps == steps)
                || read_loose(text).is_some_and(|shown| shown.steps == steps)
        });
        assert!(found, "the sequence {name:?} is a program: {programs:?}");
    }
    // The file is the previous version's until the next write, which has only programs.
    assert_eq!(std::fs::read_to_string(&config).unwrap(), PREVIOUS);
    assert_eq!(server.post("/api/positions/save", r#"{"name":"start"}"#).status, 200);
    let written = std::fs::read_to_string(&config).unwrap();
    assert!(!written.contains("sequences"), "{written}");
    assert_eq!(written.matches("[[programs]]").count(), 4, "{written}");

    // A migrated program runs by its name and goes where the sequence went.
    let started = server.post("/api/programs/run", r#"{"name":"square"}"#);
    assert_eq!(started.status, 200, "{}", started.text());
    let end = server.wait_for("the program's end", Duration::from_secs(60), |s| {
        s["program"]["running"] == false && s["motion"].is_null()
    });
    assert_eq!(end["program"]["ended"]["cause"], "finished", "{end}");
    assert_eq!(end["program"]["name"], "square", "{end}");
    let desk: toml::Value = toml::from_str(PREVIOUS).unwrap();
    let desk = desk["positions"][0]["position"].as_array().unwrap().clone();
    for axis in 0..3 {
        let (at, want) = (end["position"][axis].as_f64().unwrap(), desk[axis].as_float().unwrap());
        assert!(
            (at - want).abs() < 2e-3,
            "axis {axis}: at {}, the desk at {desk:?}",
            end["position"]
        );
    }
    server.kill();
    let server = Server::start(&config);
    let again: Vec<_> = listed(&server).iter().map(|p| p["name"].clone()).collect();
    assert_eq!(again, names, "read back the same");
}

#[test]
fn a_sequence_becomes_a_program_in_the_classes_language_and_goes_where_the_sequence_went() {
    let config = temp_config("sequence-as-program");
    std::fs::write(
        &config,
        "language = \"fr\"\n\n[[sequences]]\nname = \"aller-retour\"\n\n[[sequences.steps]]\nkind = \"go_to\"\ntarget = [1.2, 1.0, 1.0]\n\n[[sequences.steps]]\nkind = \"wait\"\nseconds = 0.2\n\n[[sequences.steps]]\nkind = \"repeat\"\ntimes = 2\n\n[[sequences.steps.steps]]\nkind = \"move_by\"\ndelta = [0.1, 0.0, 0.0]\n",
    )
    .unwrap();
    let server = Server::start(&config);
    let programs = listed(&server);
    assert_eq!(programs.len(), 1, "{programs:?}");
    let program = &programs[0];
    assert_eq!(program["name"], "aller-retour");
    let source = program["source"].as_str().unwrap();
    assert_eq!(
        source, "aller à (1.2, 1, 1)\nattendre 0.2 s\nrépéter 2 {\n  déplacer de (0.1, 0, 0)\n}\n",
        "French keywords"
    );
    let checked = server
        .post("/api/programs/check", &json!({ "source": source }).to_string())
        .json();
    assert_eq!(checked["ok"], true, "{checked}");
    let started = server.post("/api/programs/run", r#"{"name":"aller-retour"}"#);
    assert_eq!(started.status, 200, "{}", started.text());
    let end = server.wait_for("the program's end", Duration::from_secs(30), |s| {
        s["program"]["running"] == false
    });
    assert_eq!(end["program"]["ended"]["cause"], "finished", "{end}");
    let at = end["position"].clone();
    // Where the sequence went: (1.2, 1.0, 1.0), then twice 10 cm along x.
    for (axis, want) in [1.4, 1.0, 1.0].into_iter().enumerate() {
        assert!((at[axis].as_f64().unwrap() - want).abs() < 2e-3, "{at}");
    }
    // Saved again under its name from the editor: one program, as text now.
    assert_eq!(save(&server, "aller-retour", "attendre 1 s").status, 200);
    let programs = listed(&server);
    assert_eq!(programs.len(), 1);
    assert_eq!(programs[0]["source"], "attendre 1 s");
}
