//! The robot's sentences in the language a script asks for (`Accept-Language`, docs/API.md "Errors"): the
//! pages' own translations, added as `lang` and `sentence`; nothing changes without the header.

mod common;

use common::{temp_config, Server};

const UNDER_THE_FLOOR: &str = r#"{"target": [1.5, 1.5, -0.12]}"#;

#[test]
fn a_refusal_is_worded_in_the_language_asked_for_and_only_then() {
    let server = Server::start(&temp_config("language"));
    let french = server.request(
        "POST",
        "/api/move",
        "Accept-Language: fr-CA,fr;q=0.9\r\n",
        UNDER_THE_FLOOR,
    );
    assert_eq!(french.status, 422, "{}", french.text());
    let body = french.json();
    assert_eq!(body["lang"], "fr", "{body}");
    assert_eq!(
        body["sentence"],
        "la cible est à -0.120 m de haut, sous le sol à 0.000 m"
    );
    // Scripts that match the English `reason` keep it.
    assert_eq!(
        body["reason"],
        "the target is -0.120 m high, below the floor at 0.000 m"
    );
    assert!(
        french.head.to_ascii_lowercase().contains("vary: accept-language"),
        "{}",
        french.head
    );

    let english = server.request(
        "POST",
        "/api/move",
        "Accept-Language: de, en;q=0.5\r\n",
        UNDER_THE_FLOOR,
    );
    assert_eq!(
        english.json()["sentence"],
        "the target is -0.120 m high, below the floor at 0.000 m"
    );

    let plain = server.post("/api/move", UNDER_THE_FLOOR).json();
    assert!(
        plain.get("sentence").is_none() && plain.get("lang").is_none(),
        "{plain}"
    );
    // A success is never touched.
    let state = server
        .request("GET", "/api/state", "Accept-Language: fr\r\n", "")
        .json();
    assert!(state.get("sentence").is_none(), "{state}");
}

#[test]
fn the_guards_refusals_are_worded_too_and_api_said_words_a_pushed_code() {
    let server = Server::start(&temp_config("language-said"));
    let viewer_config = temp_config("language-pin");
    std::fs::write(&viewer_config, "teacher_pin = \"2468\"\n").expect("config written");
    let guarded = Server::start(&viewer_config);
    let refused = guarded.request(
        "POST",
        "/api/move",
        "Accept-Language: fr\r\n",
        r#"{"target": [1.2, 1.5, 0.8]}"#,
    );
    assert_eq!(refused.status, 403, "{}", refused.text());
    assert_eq!(refused.json()["said"]["code"], "viewer");
    assert!(refused.json()["sentence"].as_str().is_some_and(|s| !s.is_empty()));

    let worded = server.request(
        "POST",
        "/api/said",
        "Accept-Language: fr\r\n",
        r#"{"said": {"code": "emergency_stop"}}"#,
    );
    assert_eq!(worded.status, 200, "{}", worded.text());
    assert_eq!(
        worded.json(),
        serde_json::json!({"lang": "fr", "sentence": "arrêt d'urgence"})
    );
    let english = server
        .post("/api/said", r#"{"said": {"code": "emergency_stop"}}"#)
        .json();
    assert_eq!(english["sentence"], "emergency stop");
    // A code the robot does not have is refused naming the field, worded as asked.
    let unknown = server.request(
        "POST",
        "/api/said",
        "Accept-Language: fr\r\n",
        r#"{"said": {"code": "nope"}}"#,
    );
    assert_eq!(unknown.status, 400, "{}", unknown.text());
    assert!(
        unknown.json()["field"].as_str().is_some_and(|f| f.starts_with("said")),
        "{}",
        unknown.text()
    );
    // Even a viewer may ask: it reads and changes nothing.
    let viewer = guarded.post("/api/said", r#"{"said": {"code": "viewer"}}"#);
    assert_eq!(viewer.status, 200, "{}", viewer.text());
}
