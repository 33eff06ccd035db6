//! No other website can drive the robot (docs/ARCHITECTURE.md, "who may send what, from where"): against the
//! real binary, every `POST` endpoint refuses a page of another origin, a browser's `Sec-Fetch-Site:
//! cross-site`, a body that is not JSON and a name the robot does not answer to, and changes nothing; the same
//! requests from the robot's own pages, and from scripts without `Origin`, still get through. Every answer
//! carries the security headers, and a page's script nonce matches its Content-Security-Policy.

mod common;

use common::{run_to_exit, temp_config, Response, Server};
use serde_json::Value;
use std::time::Duration;

/// Every `POST` route of the server, read from the routers' source, so a new endpoint is covered (or this
/// test asks for its body).
fn post_routes() -> Vec<String> {
    let sources = [
        include_str!("../src/api/mod.rs"),
        include_str!("../src/api/sim.rs"),
        include_str!("../src/platform/mod.rs"),
    ];
    let mut routes: Vec<String> = sources
        .iter()
        .flat_map(|source| source.lines())
        .filter_map(|line| {
            let rest = line.trim().strip_prefix(".route(\"")?;
            let (path, handler) = rest.split_once("\", ")?;
            handler.starts_with("post(").then(|| path.to_string())
        })
        .collect();
    routes.dedup();
    assert!(routes.len() > 30, "the routes were not found: {routes:?}");
    routes
}

/// A valid body for each `POST` endpoint (empty for those that take none): one that would change something.
fn body_of(path: &str) -> &'static str {
    match path {
        "/api/robot/coils" => r#"{"coils": [[0, 0, 2], [3, 0, 2], [3, 3, 2.1], [0, 3, 2]]}"#,
        "/api/robot/drum" => r#"{"drum_radius_m": 0.012}"#,
        "/api/move" => r#"{"target": [1.6, 1.5, 1.0]}"#,
        "/api/jog" => r#"{"axis": "x", "delta": 0.05}"#,
        "/api/jog/hold" => r#"{"axis": "x", "direction": 1}"#,
        "/api/coil/step" => r#"{"coil": "A", "turns": 0.5}"#,
        "/api/coil/run" => r#"{"coil": "A", "direction": "wind"}"#,
        "/api/coil/zero" => r#"{"coil": "A"}"#,
        "/api/coil/restore" => "{}",
        "/api/positions/save" => r#"{"name": "shelf"}"#,
        "/api/positions/delete" | "/api/positions/go" => r#"{"name": "desk"}"#,
        "/api/challenge/start" => r#"{"target": [1.9, 1.2, 0.8], "radius_m": 0.05, "mode": "coils"}"#,
        "/api/kinematics/ik" => r#"{"point": [1.5, 1.5, 1.0]}"#,
        "/api/kinematics/fk" => r#"{"lengths": [2.345, 2.345, 2.345, 2.345]}"#,
        "/api/trilaterate" | "/api/trilaterate/report" => {
            r#"{"distances": {"ab": 3, "ac": 4.243, "ad": 3, "bc": 3, "bd": 4.243, "cd": 3}, "heights": [2, 2, 2, 2]}"#
        }
        "/api/calibration/propose" => r#"{"count": 12}"#,
        "/api/calibration/record" => r#"{"known_position": [1.5, 1.5, 1.0]}"#,
        "/api/calibration/priors" => r#"{"tape": [], "heights": [{"coil": "A", "height_m": 2.0}]}"#,
        "/api/calibration/fit" => r#"{"drum_radius": "fixed"}"#,
        "/api/session/unlock" => r#"{"pin": "2468"}"#,
        "/api/session/name" => r#"{"name": "Alice"}"#,
        "/api/session/hand" => r#"{"client": "c-00000000"}"#,
        "/api/sim/fault" => r#"{"coil": "A", "fault": "detach"}"#,
        "/api/sim/signal" => r#"{"signal": "bump"}"#,
        "/api/programs/check" | "/api/programs/run" => r#"{"source": "move to (1.6, 1.5, 1.0)"}"#,
        "/api/programs/button" => r#"{"button": "red"}"#,
        "/api/programs/save" => r#"{"name": "tour", "source": "move to (1.6, 1.5, 1.0)"}"#,
        "/api/programs/delete" => r#"{"name": "tour"}"#,
        "/api/platform/obstacle" => r#"{"on": false}"#,
        "/api/platform/designate" => r#"{"client": null}"#,
        "/api/platform/record" => r#"{"on": false}"#,
        "/api/jog/heartbeat"
        | "/api/jog/release"
        | "/api/stop"
        | "/api/challenge/stop"
        | "/api/challenge/success"
        | "/api/challenge/back_to_start"
        | "/api/programs/abort"
        | "/api/programs/pause"
        | "/api/programs/resume"
        | "/api/calibration/apply"
        | "/api/calibration/undo"
        | "/api/calibration/clear"
        | "/api/session/lock"
        | "/api/session/take"
        | "/api/platform/align"
        | "/api/sim/reset" => "",
        other => panic!("add a valid body for {other} to body_of"),
    }
}

/// `POST path` with exactly these headers (beside Connection and Content-Length) and `body`.
fn post(server: &Server, path: &str, headers: &[(&str, &str)], body: &str) -> Response {
    let headers: String = headers
        .iter()
        .map(|(name, value)| format!("{name}: {value}\r\n"))
        .collect();
    server.raw(&format!(
        "POST {path} HTTP/1.1\r\n{headers}Connection: close\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    ))
}

/// Everything a refused request must leave as it was.
fn snapshot(server: &Server, config: &std::path::Path) -> Value {
    let mut state = server.state();
    state.as_object_mut().expect("an object").remove("sequence");
    serde_json::json!({
        "file": std::fs::read_to_string(config).expect("the configuration file"),
        "state": state,
        "positions": server.get("/api/positions").json(),
        "programs": server.get("/api/programs").json(),
        "calibration": server.get("/api/calibration").json(),
    })
}

/// One request the guard must refuse, and how: status, `error`, `field`.
struct Case<'a> {
    what: &'a str,
    headers: Vec<(&'a str, &'a str)>,
    body: &'a str,
    refusal: (u16, &'a str, &'a str),
}

/// The error codes of the guard: an answer with one was refused by it.
const GUARD_ERRORS: [&str; 3] = ["cross_site", "unsupported_media_type", "unknown_host"];

fn refused_by_guard(response: &Response) -> bool {
    serde_json::from_slice::<Value>(&response.body)
        .ok()
        .and_then(|answer| answer["error"].as_str().map(|error| GUARD_ERRORS.contains(&error)))
        .unwrap_or(false)
}

#[test]
fn every_post_endpoint_refuses_other_sites_foreign_names_and_bodies_that_are_not_json() {
    let config = temp_config("cross-site");
    let server = Server::start_with(&config, 10.0);
    for (path, body) in [
        ("/api/positions/save", r#"{"name": "desk"}"#),
        ("/api/programs/save", r#"{"name": "square", "source": "wait 1 s\n"}"#),
    ] {
        assert_eq!(server.post(path, body).status, 200, "{path}");
    }
    let host = server.addr.clone();
    let own = format!("http://{host}");
    let foreign_host = format!("attacker.example:{}", host.rsplit(':').next().unwrap_or("80"));
    let json = ("Content-Type", "application/json");
    let before = snapshot(&server, &config);
    let routes = post_routes();
    for path in &routes {
        let body = body_of(path);
        // A body-less endpoint is sent `{}` as the text/plain body: no endpoint takes one.
        let plain_body = if body.is_empty() { "{}" } else { body };
        let cases = [
            Case {
                what: "a foreign Origin",
                headers: vec![("Host", &host), json, ("Origin", "http://evil.example")],
                body,
                refusal: (403, "cross_site", "origin"),
            },
            Case {
                what: "Sec-Fetch-Site: cross-site",
                headers: vec![("Host", &host), json, ("Sec-Fetch-Site", "cross-site")],
                body,
                refusal: (403, "cross_site", "origin"),
            },
            Case {
                what: "a text/plain body",
                headers: vec![("Host", &host), ("Content-Type", "text/plain"), ("Origin", &own)],
                body: plain_body,
                refusal: (415, "unsupported_media_type", "content-type"),
            },
            Case {
                what: "a foreign Host",
                headers: vec![("Host", &foreign_host), json],
                body,
                refusal: (421, "unknown_host", "host"),
            },
        ];
        for Case {
            what,
            headers,
            body,
            refusal: (status, error, field),
        } in cases
        {
            let response = post(&server, path, &headers, body);
            let answer = response.json();
            assert_eq!(response.status, status, "{path} with {what}: {answer}");
            assert_eq!(answer["error"], error, "{path} with {what}: {answer}");
            assert_eq!(answer["field"], field, "{path} with {what}: {answer}");
            assert!(!answer["reason"].as_str().unwrap_or_default().is_empty(), "{answer}");
        }
    }
    assert_eq!(
        snapshot(&server, &config),
        before,
        "a refused request changed something"
    );

    // The same requests from the robot's own page, and from a script, are not the guard's to refuse.
    for path in &routes {
        let body = body_of(path);
        for headers in [
            vec![("Host", host.as_str()), json, ("Origin", own.as_str())],
            vec![("Host", &host), json],
        ] {
            let response = post(&server, path, &headers, body);
            assert!(
                !refused_by_guard(&response),
                "{path} with {headers:?}: {}",
                response.text()
            );
            assert_eq!(server.post("/api/stop", "").status, 200);
            server.wait_until_idle(Duration::from_secs(20));
        }
    }
}

#[test]
fn the_own_page_moves_the_robot_and_its_stop_form_posts_without_a_body() {
    let server = Server::start_with(&temp_config("own-origin"), 5.0);
    let own = format!("http://{}", server.addr);
    let start = server.state()["position"].clone();
    let headers = [
        ("Host", server.addr.as_str()),
        ("Origin", own.as_str()),
        ("Sec-Fetch-Site", "same-origin"),
        ("Content-Type", "application/json"),
    ];
    let response = post(&server, "/api/move", &headers, r#"{"target": [1.9, 1.2, 0.8]}"#);
    assert_eq!(response.status, 200, "{}", response.text());
    // Moved, not only started: a STOP taken before the first setpoint goes out leaves the robot where it was.
    server.wait_for("the move to move the robot", Duration::from_secs(10), |state| {
        state["moving"] == true && state["position"] != start
    });
    // The STOP button without scripts: a form's empty urlencoded post from the page.
    let form = [
        ("Host", server.addr.as_str()),
        ("Origin", own.as_str()),
        ("Sec-Fetch-Site", "same-origin"),
        ("Content-Type", "application/x-www-form-urlencoded"),
    ];
    let stopped = post(&server, "/api/stop", &form, "");
    assert!(stopped.status < 400, "{} {}", stopped.status, stopped.text());
    let state = server.wait_until_idle(Duration::from_secs(10));
    assert_ne!(state["position"], start, "the own page's move moved the robot");
    assert_ne!(state["position"][0], 1.9, "the stop ended the move before its end");
}

#[test]
fn a_name_the_robot_does_not_answer_to_is_refused_on_every_route_with_a_page_that_says_why() {
    let server = Server::start(&temp_config("hosts"));
    let port = server.addr.rsplit(':').next().unwrap_or("80").to_string();
    let get = |path: &str, host: &str| {
        server.raw(&format!(
            "GET {path} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n"
        ))
    };
    for path in [
        "/",
        "/setup",
        "/calibration",
        "/favicon.svg",
        "/pkg/cablebot.js",
        "/no-such-page",
    ] {
        let response = get(path, &format!("rebind.attacker.example:{port}"));
        assert_eq!(response.status, 421, "{path}");
        let page = response.text();
        assert!(
            page.contains("does not answer to the name “rebind.attacker.example"),
            "{path}: {page}"
        );
        assert!(
            page.contains("ne répond pas au nom"),
            "the page says it in French too: {page}"
        );
        assert!(page.contains("allowed_hosts"), "{page}");
    }
    for path in ["/api/state", "/api/events", "/api/session"] {
        let response = get(path, "attacker.example");
        assert_eq!(response.status, 421, "{path}");
        assert_eq!(response.json()["error"], "unknown_host", "{path}");
    }
    let escaped = get("/", "<b>.example").text();
    assert!(!escaped.contains("<b>"), "the name is escaped: {escaped}");
    for host in [
        server.addr.clone(),
        format!("localhost:{port}"),
        format!("[::1]:{port}"),
        "192.168.1.20".to_string(),
    ] {
        assert_eq!(get("/api/state", &host).status, 200, "{host}");
    }
    // This machine's own name, and its mDNS name.
    if let Ok(name) = std::fs::read_to_string("/proc/sys/kernel/hostname") {
        let name = name.trim().split('.').next().unwrap_or_default().to_string();
        assert_eq!(get("/api/state", &format!("{name}:{port}")).status, 200, "{name}");
        assert_eq!(
            get("/api/state", &format!("{name}.local:{port}")).status,
            200,
            "{name}.local"
        );
    }
    // HTTP/1.0 without Host: no browser sends it, so it is no rebinding; it is answered.
    let old = server.raw("GET /api/state HTTP/1.0\r\n\r\n");
    assert_eq!(old.status, 200, "{}", old.text());
}

#[test]
fn configured_names_and_origins_are_accepted_and_bad_ones_stop_the_server_naming_the_key() {
    let config = temp_config("allowed");
    std::fs::write(
        &config,
        "allowed_hosts = [\"robot.school.example\"]\nallowed_origins = [\"https://proxy.school.example\"]\n",
    )
    .expect("written");
    let server = Server::start(&config);
    let port = server.addr.rsplit(':').next().unwrap_or("80").to_string();
    for host in ["robot.school.example", "proxy.school.example", "Robot.School.Example."] {
        let response = server.raw(&format!(
            "GET /api/state HTTP/1.1\r\nHost: {host}:{port}\r\nConnection: close\r\n\r\n"
        ));
        assert_eq!(response.status, 200, "{host}");
    }
    let proxied = [
        ("Host", "proxy.school.example"),
        ("Origin", "https://proxy.school.example"),
        ("Content-Type", "application/json"),
    ];
    let response = post(&server, "/api/kinematics/ik", &proxied, r#"{"point": [1.5, 1.5, 1.0]}"#);
    assert_eq!(response.status, 200, "{}", response.text());
    let other = [
        ("Host", server.addr.as_str()),
        ("Origin", "https://other.school.example"),
        ("Content-Type", "application/json"),
    ];
    assert_eq!(post(&server, "/api/stop", &other, "").status, 403);
    drop(server);

    for (line, key) in [
        (
            "allowed_origins = [\"https://proxy.school.example/robot\"]",
            "allowed_origins[0]",
        ),
        ("allowed_hosts = [\"robot.school.example:8080\"]", "allowed_hosts[0]"),
    ] {
        let config = temp_config("bad-allowed");
        std::fs::write(&config, format!("{line}\n")).expect("written");
        let (status, stderr) = run_to_exit(&config, &[]);
        assert!(!status.success(), "{line}");
        assert!(stderr.contains(key), "{line}: {stderr}");
    }
}

#[test]
fn every_answer_carries_the_security_headers_and_a_page_its_scripts_nonce() {
    let server = Server::start(&temp_config("headers"));
    let header = |response: &Response, name: &str| -> String {
        response
            .head
            .lines()
            .find_map(|line| {
                let (key, value) = line.split_once(':')?;
                key.eq_ignore_ascii_case(name).then(|| value.trim().to_string())
            })
            .unwrap_or_else(|| panic!("no {name} in {}", response.head))
    };
    let mut nonces = Vec::new();
    for (path, accept) in [
        ("/", ""),
        ("/", "text/html"),
        ("/setup", "text/html,*/*"),
        ("/calibration", ""),
        ("/no-such-page", "text/html"),
    ] {
        // A browser asks for HTML, which Leptos streams otherwise.
        let response = server.request("GET", path, &format!("Accept: {accept}\r\n"), "");
        let policy = header(&response, "content-security-policy");
        assert!(policy.contains("frame-ancestors 'none'"), "{path}: {policy}");
        assert!(policy.contains("'wasm-unsafe-eval'"), "{path}: {policy}");
        assert!(policy.contains("connect-src 'self'"), "{path}: {policy}");
        let nonce = policy
            .split("'nonce-")
            .nth(1)
            .and_then(|rest| rest.split('\'').next())
            .unwrap_or_else(|| panic!("{path}: no nonce in {policy}"))
            .to_string();
        let html = response.text();
        assert!(
            html.contains(&format!("<script type=\"module\" nonce=\"{nonce}\">")),
            "{path}: the hydration script carries the header's nonce {nonce}"
        );
        // Every script that runs carries it (the snapshot is data; an empty element runs nothing).
        for tag_and_rest in html.split("<script").skip(1) {
            let (tag, rest) = tag_and_rest.split_once('>').expect("a tag's end");
            let content = rest.split("</script>").next().unwrap_or_default();
            if !content.is_empty() && !tag.contains("application/json") {
                assert!(
                    tag.contains(&format!("nonce=\"{nonce}\"")),
                    "{path}: <script{tag}> lacks the nonce"
                );
            }
        }
        assert_eq!(header(&response, "x-content-type-options"), "nosniff", "{path}");
        assert_eq!(header(&response, "referrer-policy"), "same-origin", "{path}");
        assert_eq!(header(&response, "x-frame-options"), "DENY", "{path}");
        nonces.push(nonce);
    }
    nonces.sort();
    nonces.dedup();
    assert_eq!(nonces.len(), 5, "a fresh nonce for every page: {nonces:?}");
    for response in [server.get("/api/state"), server.post("/api/move", "{\"target\": 3}")] {
        assert!(header(&response, "content-security-policy").contains("frame-ancestors 'none'"));
        assert_eq!(header(&response, "x-content-type-options"), "nosniff");
    }
}

/// Opens the platform phone's WebSocket with `origin` (none: a script); the handshake's status and body.
fn open_platform_socket(server: &Server, origin: Option<&str>) -> (u16, String) {
    use tungstenite::client::IntoClientRequest;
    let stream = std::net::TcpStream::connect(&server.addr).expect("connected");
    stream
        .set_read_timeout(Some(Duration::from_secs(20)))
        .expect("a timeout");
    let mut request = format!("ws://{}/api/platform/ws", server.addr)
        .into_client_request()
        .expect("a request");
    if let Some(origin) = origin {
        request
            .headers_mut()
            .insert("Origin", origin.parse().expect("a header"));
    }
    match tungstenite::client(request, stream) {
        Ok((mut socket, response)) => {
            let _ = socket.close(None);
            (response.status().as_u16(), String::new())
        }
        Err(tungstenite::HandshakeError::Failure(tungstenite::Error::Http(response))) => {
            let body = response
                .body()
                .as_deref()
                .map(String::from_utf8_lossy)
                .unwrap_or_default();
            (response.status().as_u16(), body.to_string())
        }
        Err(other) => panic!("the handshake failed otherwise: {other}"),
    }
}

#[test]
fn the_platform_phones_socket_is_refused_to_another_site_and_opens_for_the_robots_own_page() {
    let config = temp_config("cross-site-socket");
    std::fs::write(&config, "").expect("a configuration");
    let server = Server::start_args(&config, &["--sim-phone", "false"], &[]);

    let (status, body) = open_platform_socket(&server, Some("http://evil.example"));
    assert_eq!(status, 403, "{body}");
    let answer: Value = serde_json::from_str(&body).expect("a JSON refusal");
    assert_eq!(answer["error"], "cross_site", "{answer}");
    assert_eq!(answer["field"], "origin", "{answer}");
    assert!(
        server.get("/api/platform").json()["phone"].is_null(),
        "no phone was taken on"
    );

    let own = format!("http://{}", server.addr);
    assert_eq!(open_platform_socket(&server, Some(&own)).0, 101, "the robot's own page");
    assert_eq!(open_platform_socket(&server, None).0, 101, "a script without Origin");
}
