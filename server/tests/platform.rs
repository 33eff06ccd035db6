//! The phone on the platform over real HTTP and WebSocket: samples in, signals out on the event stream;
//! refused samples counted and never a signal; one platform phone at a time, and with a teacher PIN only the
//! designated one; the obstacle stop (a bump, a silent phone) ending a running move; a bump reaching a
//! running program; the simulator's virtual phone.
#![allow(clippy::unwrap_used)]

mod common;

use common::{next_motion_event, temp_config, Response, Server};
use serde_json::{json, Value};
use std::io::BufReader;
use std::net::TcpStream;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tungstenite::client::IntoClientRequest;
use tungstenite::protocol::frame::coding::CloseCode;
use tungstenite::{Message, WebSocket};

const G: f64 = 9.81;
/// A phone's sample interval at 60 Hz (ms).
const DT_MS: f64 = 1000.0 / 60.0;

/// A server without the simulator's virtual phone, so the platform is free for a WebSocket one.
fn server_without_sim_phone(name: &str, config_text: &str) -> Server {
    let config = temp_config(name);
    std::fs::write(&config, config_text).unwrap();
    Server::start_args(&config, &["--sim-phone", "false"], &[])
}

fn sample(t_ms: f64, [x, y, z]: [f64; 3]) -> Value {
    json!({"t_ms": t_ms, "acceleration_including_gravity": {"x": x, "y": y, "z": z}})
}

fn rest(t_ms: f64) -> Value {
    sample(t_ms, [0.0, 0.0, G])
}

/// A knock along x on a phone lying flat: 6 m/s² for one sample.
fn knock(t_ms: f64) -> Value {
    sample(t_ms, [6.0, 0.0, G])
}

/// A platform phone on the WebSocket.
struct Phone {
    socket: WebSocket<TcpStream>,
}

impl Phone {
    /// Connects with `cookie` (a `name=value` pair, or none: a new device); returns the phone and the server's
    /// first message.
    fn connect(server: &Server, cookie: Option<&str>) -> (Phone, Value) {
        let stream = TcpStream::connect(&server.addr).unwrap();
        stream.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
        let mut request = format!("ws://{}/api/platform/ws", server.addr)
            .into_client_request()
            .unwrap();
        if let Some(cookie) = cookie {
            request.headers_mut().insert("Cookie", cookie.parse().unwrap());
        }
        let (socket, response) = tungstenite::client(request, stream).unwrap();
        assert_eq!(response.status(), 101);
        let mut phone = Phone { socket };
        let first = phone.read();
        (phone, first)
    }

    /// The next JSON message from the server.
    fn read(&mut self) -> Value {
        loop {
            match self.socket.read().unwrap() {
                Message::Text(text) => return serde_json::from_str(text.as_str()).unwrap(),
                Message::Ping(_) | Message::Pong(_) => continue,
                other => panic!("expected a JSON message, got {other:?}"),
            }
        }
    }

    /// Sends one message (a sample or a list of them) and returns the server's answer.
    fn send(&mut self, message: &Value) -> Value {
        self.socket.send(Message::text(message.to_string())).unwrap();
        self.read()
    }

    /// The close frame that follows a refusal: its code and reason.
    fn close_frame(&mut self) -> (CloseCode, String) {
        loop {
            match self.socket.read() {
                Ok(Message::Close(Some(frame))) => return (frame.code, frame.reason.to_string()),
                Ok(Message::Close(None)) => panic!("a close frame without a reason"),
                Ok(_) => continue,
                Err(error) => panic!("no close frame: {error}"),
            }
        }
    }
}

/// A phone streaming rest samples at 60 Hz on its own thread; `knock` makes the next sample a knock, `silent`
/// stops the samples (the socket stays open: a phone whose page went to sleep).
struct Streaming {
    knock: Arc<AtomicBool>,
    silent: Arc<AtomicBool>,
    done: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<Phone>>,
}

impl Streaming {
    fn start(mut phone: Phone) -> Streaming {
        let knock_flag = Arc::new(AtomicBool::new(false));
        let silent = Arc::new(AtomicBool::new(false));
        let done = Arc::new(AtomicBool::new(false));
        let (k, s, d) = (knock_flag.clone(), silent.clone(), done.clone());
        let thread = std::thread::spawn(move || {
            let started = Instant::now();
            while !d.load(Ordering::SeqCst) {
                if !s.load(Ordering::SeqCst) {
                    let t = started.elapsed().as_secs_f64() * 1000.0;
                    let message = if k.swap(false, Ordering::SeqCst) {
                        knock(t)
                    } else {
                        rest(t)
                    };
                    let ack = phone.send(&message);
                    assert_eq!(ack["kind"], "ack", "{ack}");
                }
                std::thread::sleep(Duration::from_millis(16));
            }
            phone
        });
        Streaming {
            knock: knock_flag,
            silent,
            done,
            thread: Some(thread),
        }
    }

    fn stop(mut self) -> Phone {
        self.done.store(true, Ordering::SeqCst);
        self.thread.take().unwrap().join().unwrap()
    }
}

/// The stop's `motion_stopped` event, which must give the reason `code`, and the stopped motion's own end,
/// which must give the same reason (not only "emergency stop").
fn stopped_because(events: &mut BufReader<TcpStream>, code: &str) -> Value {
    let stopped = next_motion_event(events, "motion_stopped", Duration::from_secs(10));
    assert_eq!(stopped["said"]["code"], code, "{stopped}");
    let ended = next_motion_event(events, "motion_stopped", Duration::from_secs(10));
    assert_eq!(ended["said"]["code"], code, "the motion's own end: {ended}");
    assert_eq!(ended["motion"], stopped["motion"], "{ended}");
    stopped
}

/// The next `platform_signal` event whose `signal` is `name`.
fn next_signal(events: &mut BufReader<TcpStream>, name: &str) -> Value {
    loop {
        let event = next_motion_event(events, "platform_signal", Duration::from_secs(20));
        if event["signal"] == name {
            return event;
        }
    }
}

fn x(state: &Value) -> f64 {
    state["position"][0].as_f64().unwrap()
}

fn platform(server: &Server) -> Value {
    let answer = server.get("/api/platform");
    assert_eq!(answer.status, 200, "{}", answer.text());
    answer.json()
}

fn obstacle(server: &Server, on: bool) -> Response {
    server.post("/api/platform/obstacle", &json!({ "on": on }).to_string())
}

#[test]
fn samples_in_bump_and_tilt_out_on_the_event_stream_and_in_the_hubs_state() {
    let server = server_without_sim_phone("platform-signals", "");
    assert!(platform(&server)["phone"].is_null());
    let mut events = server.events();
    let (mut phone, welcome) = Phone::connect(&server, None);
    assert_eq!(
        (welcome["kind"].as_str(), welcome["max_samples_per_s"].as_u64()),
        (Some("welcome"), Some(250)),
        "{welcome}"
    );
    let client = welcome["client"].as_str().unwrap().to_string();
    let connected = next_motion_event(&mut events, "platform_phone", Duration::from_secs(10));
    assert_eq!(
        (connected["connected"].as_bool(), connected["client"].as_str()),
        (Some(true), Some(client.as_str()))
    );

    // 40 samples at rest, one a message: the detector learns what level is.
    let mut t = 0.0;
    for _ in 0..40 {
        let ack = phone.send(&rest(t));
        assert_eq!(
            (ack["kind"].as_str(), ack["accepted"].as_u64()),
            (Some("ack"), Some(1)),
            "{ack}"
        );
        t += DT_MS;
    }
    // Then the platform tilts by 15° about x, in batches of 20.
    let tilted = |t: f64| sample(t, [0.0, G * 15f64.to_radians().sin(), G * 15f64.to_radians().cos()]);
    for _ in 0..4 {
        let batch: Vec<Value> = (0..20).map(|k| tilted(t + k as f64 * DT_MS)).collect();
        t += 20.0 * DT_MS;
        let ack = phone.send(&Value::Array(batch));
        assert_eq!(ack["accepted"], 20, "{ack}");
    }
    let tilt = next_signal(&mut events, "tilt_entered");
    let tilt_deg = tilt["tilt_deg"].as_f64().unwrap();
    assert!((10.0..15.5).contains(&tilt_deg), "{tilt}");
    assert!(tilt["at_ms"].as_f64().unwrap() > 0.0, "{tilt}");

    // A knock on the tilted platform.
    let mut knocked = tilted(t);
    knocked["acceleration_including_gravity"]["x"] = json!(6.0);
    assert_eq!(phone.send(&knocked)["accepted"], 1);
    let bump = next_signal(&mut events, "bump");
    let magnitude = bump["magnitude_m_s2"].as_f64().unwrap();
    assert!(magnitude > 3.0 && magnitude <= 6.0, "{bump}");
    assert_eq!(bump["t_ms"].as_f64(), Some(t), "{bump}");

    let state = platform(&server);
    assert_eq!(state["phone"]["client"], client.as_str(), "{state}");
    assert_eq!(state["phone"]["simulated"], false, "{state}");
    assert_eq!(state["counts"]["accepted"], 121, "{state}");
    assert_eq!(state["counts"]["flood"], 0, "{state}");
    let now_tilt = state["tilt_deg"].as_f64().unwrap();
    assert!((13.0..16.0).contains(&now_tilt), "{state}");
    assert_eq!(state["thresholds"]["bump_threshold_m_s2"], 3.0);
    let bumps = state["bumps"].as_array().unwrap();
    assert_eq!(bumps.len(), 1, "{state}");
    assert_eq!(bumps[0]["magnitude_m_s2"].as_f64(), Some(magnitude));
    assert_eq!(bumps[0]["stopped_motion"], false, "the switch is off");
    // The plot: every sample of the last 5 s, on the server's clock, oldest first.
    assert!(!state["samples"].as_array().unwrap().is_empty(), "{state}");
    // (The phone's clock ran ahead of the server's here: its samples came faster than 60 Hz.)
    let all = server.get("/api/platform?since_ms=-1e9").json();
    let samples = all["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 121, "{all}");
    let at: Vec<f64> = samples.iter().map(|s| s["at_ms"].as_f64().unwrap()).collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]));
    assert!(*at.last().unwrap() <= state["now_ms"].as_f64().unwrap());
    let since = at[100];
    let later = server.get(&format!("/api/platform?since_ms={since}")).json();
    assert_eq!(later["samples"].as_array().unwrap().len(), 20, "{later}");
    let bad = server.get("/api/platform?since_ms=soon");
    assert_eq!((bad.status, bad.json()["field"].as_str()), (400, Some("since_ms")));

    // The phone leaves: its stream is forgotten, its bumps are kept.
    drop(phone);
    let left = next_motion_event(&mut events, "platform_phone", Duration::from_secs(10));
    assert_eq!(left["connected"], false, "{left}");
    let state = platform(&server);
    assert!(state["phone"].is_null(), "{state}");
    assert_eq!(state["bumps"].as_array().unwrap().len(), 1);
}

#[test]
fn refused_samples_are_counted_by_reason_and_never_make_a_signal() {
    let server = server_without_sim_phone("platform-refused", "");
    let (mut phone, _) = Phone::connect(&server, None);
    let batch: Vec<Value> = (0..30).map(|k| rest(k as f64 * DT_MS)).collect();
    assert_eq!(phone.send(&Value::Array(batch))["accepted"], 30);
    let mut t = 30.0 * DT_MS;

    // A knock with a NaN (JSON's null), one beyond ±200 m/s², one with a timestamp from the past.
    let mut nan = knock(t);
    nan["acceleration_including_gravity"]["y"] = Value::Null;
    let ack = phone.send(&nan);
    assert_eq!(ack["accepted"], 0, "{ack}");
    assert_eq!(
        ack["refused"][0],
        json!({"code": "non_finite", "field": "acceleration_including_gravity.y"})
    );
    let ack = phone.send(&sample(t, [250.0, 0.0, G]));
    assert_eq!(
        ack["refused"][0],
        json!({"code": "out_of_range", "field": "acceleration_including_gravity.x", "value": 250.0, "limit": 200.0})
    );
    let ack = phone.send(&knock(t - 5.0 * DT_MS));
    assert_eq!(ack["refused"][0]["code"], "not_after_previous", "{ack}");
    // Not a sample at all.
    let ack = phone.send(&json!({"t_ms": t, "acceleration_including_gravity": {"x": 0, "y": 0, "z": G}, "accel": 1}));
    assert_eq!(ack["kind"], "malformed", "{ack}");
    assert!(ack["reason"].as_str().unwrap().contains("accel"), "{ack}");

    // A flood: 300 samples in a few milliseconds, then knocks while the second is full.
    let mut flooded = 0;
    for _ in 0..3 {
        let batch: Vec<Value> = (0..100)
            .map(|_| {
                t += 1.0;
                rest(t)
            })
            .collect();
        let ack = phone.send(&Value::Array(batch));
        flooded += 100 - ack["accepted"].as_u64().unwrap();
    }
    assert!(flooded >= 50, "{flooded}");
    let knocks: Vec<Value> = (0..20)
        .map(|_| {
            t += DT_MS;
            knock(t)
        })
        .collect();
    let ack = phone.send(&Value::Array(knocks));
    assert_eq!(ack["accepted"], 0, "{ack}");
    assert!(
        ack["refused"].as_array().unwrap().iter().all(|r| r["code"] == "flood"),
        "{ack}"
    );
    assert_eq!(ack["refused"].as_array().unwrap().len(), 10, "at most 10 listed: {ack}");

    // A second phone claiming the platform: told why in JSON, then closed with the reason.
    let (mut second, refused) = Phone::connect(&server, None);
    assert_eq!(
        (
            refused["kind"].as_str(),
            refused["error"].as_str(),
            refused["said"]["code"].as_str()
        ),
        (Some("refused"), Some("platform_taken"), Some("platform_taken")),
        "{refused}"
    );
    let (code, reason) = second.close_frame();
    assert_eq!(code, CloseCode::Policy);
    assert!(reason.contains("already the platform phone"), "{reason}");

    let state = platform(&server);
    let counts = &state["counts"];
    assert_eq!(
        (
            counts["non_finite"].as_u64(),
            counts["out_of_range"].as_u64(),
            counts["not_after_previous"].as_u64(),
            counts["flood"].as_u64(),
            counts["malformed"].as_u64(),
            counts["second_phone"].as_u64(),
        ),
        (Some(1), Some(1), Some(1), Some(flooded + 20), Some(1), Some(1)),
        "{state}"
    );
    assert_eq!(state["bumps"], json!([]), "no refused sample made a bump: {state}");

    // Once the second has passed, the same knock is accepted and is a bump: the refusals above were real.
    let accepted = loop {
        t += DT_MS;
        let ack = phone.send(&rest(t));
        if ack["accepted"] == 1 {
            break ack;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    assert_eq!(accepted["refused"], json!([]));
    t += DT_MS;
    assert_eq!(phone.send(&knock(t))["accepted"], 1);
    let bumps = platform(&server)["bumps"].as_array().unwrap().len();
    assert_eq!(bumps, 1);
}

#[test]
fn a_bump_on_the_simulated_phone_stops_a_running_move_with_its_reason() {
    let server = Server::start_args(&temp_config("platform-obstacle"), &["--sim-phone", "true"], &[]);
    // The simulator's virtual phone lies on the platform, and a real one is refused.
    assert_eq!(platform(&server)["phone"]["simulated"], true);
    let (mut real, refused) = Phone::connect(&server, None);
    assert_eq!(refused["said"]["code"], "simulated_phone_on_platform", "{refused}");
    assert_eq!(real.close_frame().0, CloseCode::Policy);

    let switched = obstacle(&server, true);
    assert_eq!(
        (switched.status, &switched.json()["obstacle_stop"]),
        (200, &json!(true)),
        "{}",
        switched.text()
    );
    let mut events = server.events();
    let moved = server.post("/api/move", r#"{"target": [1.9, 1.5, 1.0]}"#);
    assert_eq!(moved.status, 200, "{}", moved.text());
    server.wait_for("under way", Duration::from_secs(20), |s| x(s) > 1.6);
    let knocked = server.post("/api/sim/signal", r#"{"signal": "bump"}"#).json();
    assert_eq!(knocked["delivered"], false, "no program runs: {knocked}");
    let stopped = stopped_because(&mut events, "bump");
    let magnitude = stopped["said"]["magnitude_m_s2"].as_f64().unwrap();
    assert!(magnitude > 3.0, "{stopped}");
    assert_eq!(
        stopped["reason"].as_str().unwrap(),
        format!("bump: {magnitude:.1} m/s² measured on the platform")
    );
    assert!(stopped["motion"].as_str().unwrap().starts_with("move to"), "{stopped}");
    let rest = server.wait_until_idle(Duration::from_secs(10));
    assert!(x(&rest) < 1.85, "stopped short of the target: {rest}");
    let bumps = platform(&server)["bumps"].clone();
    let last = bumps.as_array().unwrap().last().unwrap();
    assert_eq!(last["stopped_motion"], true, "{bumps}");
    assert!(last["stop_ms"].as_f64().unwrap() > 0.0, "{bumps}");

    // Switched off, the same knock stops nothing.
    assert_eq!(obstacle(&server, false).status, 200);
    assert_eq!(server.post("/api/move", r#"{"target": [1.5, 1.5, 1.0]}"#).status, 200);
    server.wait_for("under way back", Duration::from_secs(20), |s| x(s) < 1.7);
    server.post("/api/sim/signal", r#"{"signal": "bump"}"#);
    let home = server.wait_until_idle(Duration::from_secs(30));
    assert!((x(&home) - 1.5).abs() < 2e-3, "went all the way: {home}");
}

#[test]
fn with_the_obstacle_stop_on_a_bump_or_a_silent_phone_stops_a_move() {
    let server = server_without_sim_phone("platform-silent", "");
    // No phone on the platform: the switch cannot be on.
    let refused = obstacle(&server, true);
    assert_eq!(
        (refused.status, refused.json()["said"]["code"].as_str()),
        (409, Some("no_platform_phone")),
        "{}",
        refused.text()
    );
    assert_eq!(platform(&server)["obstacle_stop"], false);

    let (phone, _) = Phone::connect(&server, None);
    let streaming = Streaming::start(phone);
    assert_eq!(obstacle(&server, true).status, 200);
    let mut events = server.events();

    // A knock from the phone during a move.
    assert_eq!(server.post("/api/move", r#"{"target": [1.9, 1.5, 1.0]}"#).status, 200);
    server.wait_for("under way", Duration::from_secs(20), |s| x(s) > 1.6);
    streaming.knock.store(true, Ordering::SeqCst);
    let stopped = stopped_because(&mut events, "bump");
    assert!(stopped["said"]["magnitude_m_s2"].as_f64().unwrap() > 3.0, "{stopped}");
    let rest = server.wait_until_idle(Duration::from_secs(10));
    assert!(x(&rest) < 1.85, "{rest}");

    // The phone goes silent during the next move (its socket stays open).
    assert_eq!(server.post("/api/move", r#"{"target": [1.5, 1.5, 1.0]}"#).status, 200);
    let started = server.wait_for("under way back", Duration::from_secs(20), |s| s["moving"] == true);
    streaming.silent.store(true, Ordering::SeqCst);
    let stopped = stopped_because(&mut events, "platform_phone_lost");
    assert!(stopped["said"]["silent_s"].as_f64().unwrap() > 0.5, "{stopped}");
    assert_eq!(stopped["said"]["max_s"], 0.5);
    let rest = server.wait_until_idle(Duration::from_secs(10));
    assert!(
        x(&rest) > 1.5 + 2e-3 && x(&rest) <= x(&started),
        "stopped on the way: {rest}"
    );

    // Silent and switched off, a move goes all the way.
    assert_eq!(obstacle(&server, false).status, 200);
    assert_eq!(server.post("/api/move", r#"{"target": [1.5, 1.5, 1.0]}"#).status, 200);
    let home = server.wait_until_idle(Duration::from_secs(30));
    assert!((x(&home) - 1.5).abs() < 2e-3, "{home}");
    drop(streaming.stop());
}

#[test]
fn a_bump_from_the_phone_reaches_a_running_program() {
    let server = server_without_sim_phone("platform-program", "");
    let (phone, _) = Phone::connect(&server, None);
    let streaming = Streaming::start(phone);
    let mut events = server.events();
    let source = "abort {\n  move to (1.9, 1.5, 1.0)\n} when bump then {\n  emit hit\n}\nwait 60 s";
    let started = server.post("/api/programs/run", &json!({ "source": source }).to_string());
    assert_eq!(started.status, 200, "{}", started.text());
    server.wait_for("on the way", Duration::from_secs(20), |s| x(s) > 1.6);
    streaming.knock.store(true, Ordering::SeqCst);
    let hit = loop {
        let instant = next_motion_event(&mut events, "program_instant", Duration::from_secs(10));
        let present = instant["present"].as_array().unwrap();
        if present.contains(&json!({"emitted": "hit"})) {
            break instant;
        }
    };
    assert!(
        hit["present"].as_array().unwrap().contains(&json!({"builtin": "bump"})),
        "{hit}"
    );
    let braked = server.wait_for("braked", Duration::from_secs(10), |s| {
        s["moving"] == false && x(s) > 1.6
    });
    assert!(x(&braked) < 1.85, "{braked}");
    assert_eq!(braked["program"]["running"], true, "{braked}");
    assert_eq!(server.post("/api/stop", "").status, 200);
    drop(streaming.stop());
}

/// The `name=value` of the client cookie a response sets.
fn client_cookie(response: &Response) -> String {
    response
        .head
        .lines()
        .find_map(|line| {
            let cookie = line
                .strip_prefix("set-cookie: ")
                .or_else(|| line.strip_prefix("Set-Cookie: "))?;
            cookie
                .starts_with("cablebot_client=")
                .then(|| cookie.split(';').next().unwrap().to_string())
        })
        .unwrap()
}

#[test]
fn with_a_teacher_pin_only_the_device_the_teacher_designated_is_the_platform_phone() {
    let server = server_without_sim_phone("platform-pin", "teacher_pin = \"2468\"\n");
    let first = server.get("/api/session");
    let phone_cookie = client_cookie(&first);
    let phone_id = first.json()["client"].as_str().unwrap().to_string();

    let (mut phone, refused) = Phone::connect(&server, Some(&phone_cookie));
    assert_eq!(refused["error"], "not_designated", "{refused}");
    assert_eq!(phone.close_frame().0, CloseCode::Policy);

    // Designating is the teacher's.
    let body = json!({ "client": phone_id }).to_string();
    assert_eq!(server.post("/api/platform/designate", &body).status, 403);
    let unlocked = server.post("/api/session/unlock", r#"{"pin": "2468"}"#);
    let teacher = unlocked
        .head
        .lines()
        .find(|line| line.to_ascii_lowercase().starts_with("set-cookie: cablebot_teacher="))
        .map(|line| line["set-cookie: ".len()..].split(';').next().unwrap().to_string())
        .unwrap();
    let cookie = format!("Cookie: {teacher}\r\n");
    let nobody = server.request("POST", "/api/platform/designate", &cookie, r#"{"client": "c-nobody"}"#);
    assert_eq!(
        (nobody.status, nobody.json()["said"]["code"].as_str()),
        (404, Some("no_device"))
    );
    let designated = server.request("POST", "/api/platform/designate", &cookie, &body);
    assert_eq!(designated.status, 200, "{}", designated.text());
    assert_eq!(designated.json()["designated"], phone_id.as_str());

    let (mut phone, welcome) = Phone::connect(&server, Some(&phone_cookie));
    assert_eq!(
        (welcome["kind"].as_str(), welcome["client"].as_str()),
        (Some("welcome"), Some(phone_id.as_str()))
    );
    assert_eq!(phone.send(&rest(0.0))["accepted"], 1);
    // Another device, even while the designated one is not connected, may not.
    let (mut other, refused) = Phone::connect(&server, None);
    assert_eq!(refused["error"], "not_designated", "{refused}");
    assert_eq!(other.close_frame().0, CloseCode::Policy);
    // A viewer may not switch the obstacle stop (it is for whoever drives).
    assert_eq!(obstacle(&server, true).status, 403);

    // The teacher designates no one: the phone is told and disconnected.
    let undesignated = server.request("POST", "/api/platform/designate", &cookie, r#"{"client": null}"#);
    assert_eq!(undesignated.status, 200);
    let told = phone.read();
    assert_eq!(
        (told["kind"].as_str(), told["error"].as_str()),
        (Some("refused"), Some("undesignated")),
        "{told}"
    );
    assert_eq!(phone.close_frame().0, CloseCode::Policy);
    assert!(platform(&server)["phone"].is_null());
}

/// Milliseconds from the knock's arrival at the server to every drive having taken the stop, as the server
/// measured it (`stop_ms` of the bump). A bench, not a test: `make bench-platform` prints p50/p99 over 100 bumps,
/// alone and with 40 other event-stream clients. Paced by the answers, not by the event stream, which 40
/// clients may slow down.
fn bump_to_stop_ms(server: &Server, streaming: &Streaming, target: f64) -> f64 {
    let bumps_before = platform(server)["bumps"].as_array().unwrap().len();
    let moved = server.post("/api/move", &json!({ "target": [target, 1.5, 1.0] }).to_string());
    assert_eq!(moved.status, 200, "{}", moved.text());
    // The move takes seconds; knocks closer than the refractory 0.5 s would be one bump (a bench's pacing).
    std::thread::sleep(Duration::from_millis(600));
    streaming.knock.store(true, Ordering::SeqCst);
    let deadline = Instant::now() + Duration::from_secs(10);
    let stop_ms = loop {
        let state = platform(server);
        let bumps = state["bumps"].as_array().unwrap();
        let newest = bumps.last().filter(|_| bumps.len() > bumps_before || bumps.len() == 20);
        if let Some(ms) = newest.and_then(|bump| bump["stop_ms"].as_f64()) {
            break ms;
        }
        assert!(Instant::now() < deadline, "no stopping bump: {state}");
        std::thread::sleep(Duration::from_millis(20));
    };
    server.wait_until_idle(Duration::from_secs(10));
    stop_ms
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

#[test]
#[ignore = "a bench: make bench-platform"]
fn bench_bump_to_stop_latency() {
    let server = server_without_sim_phone("platform-bench", "");
    let (phone, _) = Phone::connect(&server, None);
    let streaming = Streaming::start(phone);
    assert_eq!(obstacle(&server, true).status, 200);
    for clients in [0, 40] {
        // Other devices watching: their streams are read on threads, as browsers would.
        let _watchers: Vec<_> = (0..clients)
            .map(|_| {
                let mut stream = server.events();
                std::thread::spawn(move || {
                    let mut line = String::new();
                    while std::io::BufRead::read_line(&mut stream, &mut line).is_ok_and(|n| n > 0) {
                        line.clear();
                    }
                })
            })
            .collect();
        let mut latencies: Vec<f64> = (0..100)
            .map(|k| bump_to_stop_ms(&server, &streaming, if k % 2 == 0 { 1.8 } else { 1.2 }))
            .collect();
        latencies.sort_by(f64::total_cmp);
        println!(
            "bump sample arrival → every drive told to stop, {clients} other event-stream clients, 100 bumps: \
             p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
            percentile(&latencies, 0.5),
            percentile(&latencies, 0.99),
            latencies[99]
        );
    }
    drop(streaming.stop());
}

/// The `[x, y, z]` of a JSON position.
fn position(state: &Value) -> [f64; 3] {
    let p = state["position"].as_array().unwrap();
    [0, 1, 2].map(|i| p[i].as_f64().unwrap())
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

/// The rows of a CSV export: the header's names and the numbers of each line.
fn csv_rows(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines
        .map(|line| line.split(',').map(|value| value.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn the_align_run_finds_the_simulated_phones_yaw_and_then_samples_and_recordings_are_in_the_robots_axes() {
    let server = Server::start_args(&temp_config("platform-align"), &["--sim-phone", "true"], &[]);
    let before = platform(&server);
    assert_eq!(before["frame"], "phone", "{}", before["frame"]);
    assert!(before["alignment"].is_null());
    // The virtual phone has lain still since the start: the detector knows its gravity at rest.
    std::thread::sleep(Duration::from_millis(1200));
    let start = position(&server.state());
    let mut events = server.events();
    let aligned = server.post("/api/platform/align", "");
    assert_eq!(aligned.status, 200, "{}", aligned.text());
    let alignment = aligned.json();
    // The simulated phone lies at yaw 33°, tilted 1.5° and −1° (SimPhoneConfig's defaults), with noise
    // 0.02 m/s²: the pure core finds the heading within 1.5°; over HTTP the phone's clock and the simulated
    // drives' lag add a little, so 3°.
    let yaw = alignment["yaw_deg"].as_f64().unwrap();
    assert!((yaw - 33.0).abs() < 3.0, "{alignment}");
    let tilt = alignment["tilt_deg"].as_f64().unwrap();
    assert!((0.5..3.0).contains(&tilt), "{alignment}");
    let residual = alignment["rms_residual_m_s2"].as_f64().unwrap();
    assert!(residual < 0.1, "{alignment}");
    assert!(alignment["pairs_used"].as_u64().unwrap() > 100, "{alignment}");
    // A motion like any other: started and finished under its name, back where it started.
    let started = next_motion_event(&mut events, "motion_started", Duration::from_secs(5));
    assert_eq!(started["motion"], "align the platform phone", "{started}");
    let published = next_motion_event(&mut events, "platform_aligned", Duration::from_secs(5));
    assert_eq!(published["yaw_deg"], alignment["yaw_deg"], "{published}");
    let home = server.wait_until_idle(Duration::from_secs(10));
    assert!(distance(position(&home), start) < 2e-3, "{home}");

    // The hub's state: aligned, samples in the robot's axes (gravity straight up), the run's lines commanded.
    let after = platform(&server);
    assert_eq!(after["frame"], "robot");
    assert_eq!(after["alignment"]["yaw_deg"], alignment["yaw_deg"]);
    let samples = after["samples"].as_array().unwrap();
    assert!(samples.len() > 100, "{}", samples.len());
    let mean = |axis: &str| {
        samples
            .iter()
            .map(|s| s["acceleration_including_gravity"][axis].as_f64().unwrap())
            .sum::<f64>()
            / samples.len() as f64
    };
    assert!(
        mean("x").abs() < 0.1 && mean("y").abs() < 0.1,
        "{} {}",
        mean("x"),
        mean("y")
    );
    assert!((mean("z") - G).abs() < 0.1, "{}", mean("z"));
    let commanded = after["commanded"].as_array().unwrap();
    assert!(
        commanded.len() >= 3,
        "the run's last moves, in the last 5 s: {commanded:?}"
    );
    let step = &commanded.last().unwrap()["steps"][0];
    let a: Vec<f64> = step["accel_m_s2"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        a[1].abs() > 0.1 && a[0].abs() < 1e-3 && a[2].abs() < 1e-3,
        "the last move runs along y: {step}"
    );

    // A recording of a move along x: measured in the robot's axes, it follows the commanded steps.
    assert_eq!(server.post("/api/platform/record", r#"{"on": true}"#).status, 200);
    let moved = server.post("/api/jog", r#"{"axis": "x", "delta": 0.08}"#);
    assert_eq!(moved.status, 200, "{}", moved.text());
    server.wait_until_idle(Duration::from_secs(20));
    std::thread::sleep(Duration::from_millis(300));
    let stopped = server.post("/api/platform/record", r#"{"on": false}"#).json();
    assert_eq!(stopped["recording"]["on"], false, "{stopped}");
    assert_eq!(stopped["recording"]["frame"], "robot", "{stopped}");
    let csv = server.get("/api/platform/record.csv");
    assert_eq!(csv.status, 200);
    assert!(csv.head.to_ascii_lowercase().contains("text/csv"), "{}", csv.head);
    assert!(
        csv.head.contains("attachment; filename=\"platform-robot-axes.csv\""),
        "{}",
        csv.head
    );
    let (header, rows) = csv_rows(&csv.text());
    assert_eq!(
        header.join(","),
        "t_s,measured_x_m_s2,measured_y_m_s2,measured_z_m_s2,commanded_x_m_s2,commanded_y_m_s2,commanded_z_m_s2"
    );
    assert_eq!(rows.len() as u64, stopped["recording"]["rows"].as_u64().unwrap());
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]), "time runs on");
    let speeding: Vec<&Vec<f64>> = rows.iter().filter(|row| row[4] > 0.1).collect();
    let braking: Vec<&Vec<f64>> = rows.iter().filter(|row| row[4] < -0.1).collect();
    // 0.5 s of each at 60 Hz.
    assert!(
        speeding.len() > 20 && braking.len() > 20,
        "{} {}",
        speeding.len(),
        braking.len()
    );
    let mean_of =
        |rows: &[&Vec<f64>], column: usize| rows.iter().map(|row| row[column]).sum::<f64>() / rows.len() as f64;
    for rows in [&speeding, &braking] {
        let (measured, commanded) = (mean_of(rows, 1), mean_of(rows, 4));
        assert!(
            (measured - commanded).abs() < 0.06,
            "measured {measured} against {commanded}"
        );
        assert!(mean_of(rows, 2).abs() < 0.06, "nothing along y: {}", mean_of(rows, 2));
    }
}

#[test]
fn align_with_no_phone_is_refused_by_its_code_and_nothing_moves() {
    let server = server_without_sim_phone("platform-align-none", "");
    let start = server.state();
    let refused = server.post("/api/platform/align", "");
    assert_eq!(refused.status, 409, "{}", refused.text());
    let body = refused.json();
    assert_eq!(
        (
            body["error"].as_str(),
            body["field"].as_str(),
            body["said"]["code"].as_str()
        ),
        (Some("not_ready"), Some("platform"), Some("no_platform_phone")),
        "{body}"
    );
    std::thread::sleep(Duration::from_millis(200));
    let now = server.state();
    assert_eq!(now["motion"], Value::Null, "{now}");
    assert_eq!(now["position"], start["position"]);
    // Recording without a phone is refused the same way.
    let record = server.post("/api/platform/record", r#"{"on": true}"#);
    assert_eq!(
        (record.status, record.json()["said"]["code"].as_str()),
        (409, Some("no_platform_phone"))
    );
    let csv = server.get("/api/platform/record.csv");
    assert_eq!((csv.status, csv.text().lines().count()), (200, 1), "the header alone");

    // With a teacher PIN, a device that may not drive may not align either.
    let config = temp_config("platform-align-pin");
    std::fs::write(&config, "teacher_pin = \"2468\"\n").unwrap();
    let with_pin = Server::start_args(&config, &["--sim-phone", "true"], &[]);
    let viewer = with_pin.post("/api/platform/align", "");
    assert_eq!((viewer.status, viewer.json()["error"].as_str()), (403, Some("viewer")));
}

#[test]
fn while_the_align_run_moves_another_motion_is_busy_and_stop_ends_it() {
    let server = Server::start_args(&temp_config("platform-align-stop"), &["--sim-phone", "true"], &[]);
    // While a move runs, aligning is busy (and moves nothing of its own).
    assert_eq!(server.post("/api/move", r#"{"target": [1.6, 1.5, 1.0]}"#).status, 200);
    let busy = server.post("/api/platform/align", "");
    assert_eq!(
        (busy.status, busy.json()["error"].as_str()),
        (409, Some("busy")),
        "{}",
        busy.text()
    );
    server.wait_until_idle(Duration::from_secs(20));

    let start = position(&server.state());
    let mut events = server.events();
    let (status, answer) = std::thread::scope(|scope| {
        let run = scope.spawn(|| {
            let answer = server.post("/api/platform/align", "");
            (answer.status, answer.json())
        });
        server.wait_for("the align run moving", Duration::from_secs(10), |s| {
            distance(position(s), start) > 0.01
        });
        let other = server.post("/api/move", r#"{"target": [1.5, 1.6, 1.0]}"#);
        assert_eq!(other.status, 409, "{}", other.text());
        assert_eq!(other.json()["moving"], "align the platform phone");
        assert_eq!(server.post("/api/stop", "").status, 200);
        run.join().unwrap()
    });
    assert_eq!(status, 409, "{answer}");
    assert_eq!(
        (answer["error"].as_str(), answer["said"]["code"].as_str()),
        (Some("stopped"), Some("emergency_stop")),
        "{answer}"
    );
    let stopped = stopped_because(&mut events, "emergency_stop");
    assert_eq!(stopped["motion"], "align the platform phone", "{stopped}");
    let refused = next_motion_event(&mut events, "platform_align_refused", Duration::from_secs(5));
    assert_eq!(refused["said"]["code"], "emergency_stop", "{refused}");
    let rest = server.wait_until_idle(Duration::from_secs(10));
    // Stopped on its first move, 5 cm out: not back at the start, and not aligned.
    assert!(distance(position(&rest), start) > 0.005, "{rest}");
    assert!(platform(&server)["alignment"].is_null());
    assert_eq!(platform(&server)["frame"], "phone");
}
