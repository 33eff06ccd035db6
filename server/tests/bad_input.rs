//! Bad input, generated (proptest), against the whole HTTP layer in process (the site's router with the access
//! layer, over the simulated robot; `tower::ServiceExt::oneshot`, no socket) and against the TOML loader:
//! no panic, every answer a 4xx with `{error, field, reason}` naming the field, and nothing changes (the
//! configuration file, the robot's state, the saved positions and programs, the calibration session). Valid
//! commands from another site, to another name or in another media type are refused by the request guard.
//!
//! Each test prints how many cases it ran (`cargo test -p cablebot --test bad_input -- --nocapture`);
//! `PROPTEST_CASES` scales them.
// A test that meets unexpected data should panic with it; helpers outside #[test] functions too.
#![allow(clippy::unwrap_used)]

use axum::body::Body;
use axum::extract::ConnectInfo;
use axum::http::{Method, Request};
use cablebot::config::{Config, ConfigStore};
use cablebot::motion::MotionService;
use cablebot::{backend, site};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use serde_json::{json, Value};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use tower::ServiceExt;

/// A server in process: its runtime, router, motion service and configuration file.
struct App {
    runtime: tokio::runtime::Runtime,
    router: axum::Router,
    service: MotionService,
    config: PathBuf,
}

fn temp_folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cablebot-bad-input-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

impl App {
    /// As `main` builds it, with the simulated robot, a saved position "desk" and a program "square".
    fn start(name: &str) -> App {
        let config = temp_folder(name).join("cablebot.toml");
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()
            .unwrap();
        let (router, service) = runtime.block_on(async {
            let store = ConfigStore::open(&config).unwrap();
            let loaded = store.get();
            let design = loaded.validate().unwrap();
            let (coils, simulation) = backend::simulated(&loaded, &design, 1.0, 0.0).unwrap();
            let service = MotionService::start(coils, design, loaded.motion, store);
            let options = leptos::prelude::LeptosOptions::builder()
                .output_name("cablebot")
                .site_root(config.parent().unwrap().join("no-site").display().to_string())
                .build();
            let platform = cablebot::platform::start(service.clone()).unwrap();
            (
                site::router(options, service.clone(), Some(Arc::new(simulation)), platform),
                service,
            )
        });
        let app = App {
            runtime,
            router,
            service,
            config,
        };
        for (path, body) in [
            ("/api/positions/save", r#"{"name":"desk"}"#),
            ("/api/programs/save", r#"{"name":"square","source":"wait 1 s\n"}"#),
        ] {
            let (status, answer) = app.send(Method::POST, path, body.as_bytes().to_vec());
            assert_eq!(status, 200, "{path}: {answer}");
        }
        app
    }

    fn send(&self, method: Method, path: &str, body: Vec<u8>) -> (u16, Value) {
        self.send_with(method, path, &[("content-type", "application/json")], body)
    }

    /// A request with exactly these headers (a body's length is set by the router's body).
    fn send_with(&self, method: Method, path: &str, headers: &[(&str, &str)], body: Vec<u8>) -> (u16, Value) {
        let mut request = Request::builder().method(method).uri(path);
        for (name, value) in headers {
            request = request.header(*name, *value);
        }
        let mut request = request
            .header("content-length", body.len())
            .body(Body::from(body))
            .unwrap();
        request
            .extensions_mut()
            .insert(ConnectInfo(SocketAddr::from(([127, 0, 0, 1], 40_000))));
        self.runtime.block_on(async {
            let response = self.router.clone().oneshot(request).await.unwrap();
            let status = response.status().as_u16();
            let bytes = axum::body::to_bytes(response.into_body(), 1 << 20).await.unwrap();
            (status, serde_json::from_slice(&bytes).unwrap_or(Value::Null))
        })
    }

    /// Everything a refused request must leave as it was.
    fn snapshot(&self) -> Value {
        let mut state = serde_json::to_value(self.service.handle().state()).unwrap();
        state.as_object_mut().unwrap().remove("sequence");
        json!({
            "file": std::fs::read_to_string(&self.config).unwrap(),
            "state": state,
            "positions": self.service.moves().positions(),
            "programs": self.service.programs().list(),
            "calibration": self.service.calibration().summary(),
        })
    }

    /// Sends a bad request and checks the answer: a 4xx naming a field that `names` accepts, with a reason,
    /// and no change.
    fn refuses(&self, path: &str, body: Vec<u8>, names: impl Fn(&str) -> bool) -> Result<(), TestCaseError> {
        let before = self.snapshot();
        let shown = String::from_utf8_lossy(&body).into_owned();
        let (status, answer) = self.send(Method::POST, path, body);
        prop_assert!((400..500).contains(&status), "{path} {shown}: {status} {answer}");
        let field = answer["field"].as_str().unwrap_or_default();
        prop_assert!(names(field), "{path} {shown}: field {field:?} in {answer}");
        prop_assert!(!answer["error"].as_str().unwrap_or_default().is_empty(), "{answer}");
        prop_assert!(!answer["reason"].as_str().unwrap_or_default().is_empty(), "{answer}");
        let after = self.snapshot();
        prop_assert_eq!(&after, &before, "{} {}: something changed", path, shown);
        Ok(())
    }

    /// Sends a valid request that the guard must refuse: `status` with `error` naming `field`, and no change.
    fn guard_refuses(
        &self,
        path: &str,
        headers: &[(&str, &str)],
        body: &Value,
        (status, error, field): (u16, &str, &str),
    ) -> Result<(), TestCaseError> {
        let before = self.snapshot();
        let (answered, answer) = self.send_with(Method::POST, path, headers, body.to_string().into_bytes());
        prop_assert_eq!(answered, status, "{} {:?}: {}", path, headers, answer);
        prop_assert_eq!(
            answer["error"].as_str(),
            Some(error),
            "{} {:?}: {}",
            path,
            headers,
            answer
        );
        prop_assert_eq!(
            answer["field"].as_str(),
            Some(field),
            "{} {:?}: {}",
            path,
            headers,
            answer
        );
        prop_assert!(!answer["reason"].as_str().unwrap_or_default().is_empty(), "{answer}");
        let after = self.snapshot();
        prop_assert_eq!(&after, &before, "{} {:?}: something changed", path, headers);
        Ok(())
    }
}

/// The server as the tests reach it: the `Host` of every request, and so the origin of its own pages.
const OWN_HOST: &str = "127.0.0.1:8080";

/// Every endpoint with a JSON body: a valid body, and which top-level keys it must have.
fn endpoints() -> Vec<(&'static str, Value, &'static [&'static str])> {
    let distances = json!({"ab": 3, "ac": 4.243, "ad": 3, "bc": 3, "bd": 4.243, "cd": 3});
    vec![
        (
            "/api/move",
            json!({"target": [1.5, 1.5, 0.9], "relative": false}),
            &["target"],
        ),
        ("/api/jog", json!({"axis": "x", "delta": 0.05}), &["axis"]),
        (
            "/api/jog/hold",
            json!({"axis": "x", "direction": 1}),
            &["axis", "direction"],
        ),
        ("/api/coil/step", json!({"coil": "A", "turns": 0.5}), &["coil"]),
        (
            "/api/coil/run",
            json!({"coil": "A", "direction": "wind"}),
            &["coil", "direction"],
        ),
        ("/api/coil/zero", json!({"coil": "A"}), &["coil"]),
        ("/api/coil/restore", json!({}), &[]),
        ("/api/positions/save", json!({"name": "shelf"}), &["name"]),
        ("/api/positions/delete", json!({"name": "desk"}), &["name"]),
        ("/api/positions/go", json!({"name": "desk"}), &["name"]),
        (
            "/api/programs/save",
            json!({"name": "zigzag", "source":
                "move to (1.2, 1.2, 1)\nrepeat 2 {\n  move by (0.1, 0, 0)\n}\nwait 1 s\ngo \"desk\"\n"}),
            &["name", "source"],
        ),
        ("/api/programs/delete", json!({"name": "square"}), &["name"]),
        // Either a `name` or a `source`: neither alone is required.
        ("/api/programs/run", json!({"name": "square"}), &[]),
        (
            "/api/challenge/start",
            json!({"target": [1.9, 1.2, 0.8], "radius_m": 0.05, "mode": "coils", "student": "Alice"}),
            &["target", "radius_m", "mode"],
        ),
        ("/api/kinematics/ik", json!({"point": [1.5, 1.5, 1.0]}), &["point"]),
        (
            "/api/kinematics/fk",
            json!({"lengths": [2.345, 2.345, 2.345, 2.345]}),
            &["lengths"],
        ),
        (
            "/api/trilaterate",
            json!({"distances": distances, "heights": [2, 2, 2, 2]}),
            &["distances"],
        ),
        (
            "/api/trilaterate/report",
            json!({"distances": distances, "heights": [2, 2, 2, 2], "tape_error_m": 0.005}),
            &["distances", "heights"],
        ),
        (
            "/api/robot/coils",
            json!({"coils": [[0, 0, 2], [3, 0, 2], [3, 3, 2], [0, 3, 2]]}),
            &["coils"],
        ),
        (
            "/api/calibration/propose",
            json!({"count": 12, "min_sigma": 0.4}),
            &["count"],
        ),
        (
            "/api/calibration/record",
            json!({"known_position": [1.5, 1.5, 1.0], "sigma_m": 0.002}),
            &[],
        ),
        (
            "/api/calibration/priors",
            json!({"tape": [{"pair": "AB", "distance_m": 3.0, "sigma_m": 0.001}],
                   "heights": [{"coil": "A", "height_m": 2.0}]}),
            &[],
        ),
        (
            "/api/calibration/fit",
            json!({"drum_radius": "fixed", "length_sigma_m": 0.001}),
            &[],
        ),
        ("/api/session/unlock", json!({"pin": "2468"}), &["pin"]),
        ("/api/session/name", json!({"name": "Alice"}), &["name"]),
        ("/api/session/hand", json!({"client": "c-00000000"}), &["client"]),
        (
            "/api/sim/fault",
            json!({"coil": "A", "fault": "slow", "delay_ms": 50}),
            &["coil", "fault"],
        ),
    ]
}

/// One step of a path into a JSON value.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// The API's name for a path: `steps[1].steps[0].delta`, `distances.ab`, `target[2]`.
fn path_name(path: &[Step]) -> String {
    let mut name = String::new();
    for step in path {
        match step {
            Step::Key(key) if name.is_empty() => name.push_str(key),
            Step::Key(key) => name.push_str(&format!(".{key}")),
            Step::Index(i) => name.push_str(&format!("[{i}]")),
        }
    }
    name
}

/// Every path to a value in `value` (objects and arrays included, the root excluded).
fn paths(value: &Value, prefix: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        Value::Object(map) => {
            for (key, child) in map {
                prefix.push(Step::Key(key.clone()));
                out.push(prefix.clone());
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                prefix.push(Step::Index(i));
                out.push(prefix.clone());
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn at_mut<'a>(value: &'a mut Value, path: &[Step]) -> &'a mut Value {
    path.iter().fold(value, |value, step| match step {
        Step::Key(key) => &mut value[key.as_str()],
        Step::Index(i) => &mut value[*i],
    })
}

/// A value of another JSON type than `like` (never null: an optional field takes null).
fn other_type(like: &Value, pick: usize, text: &str, number: f64) -> Value {
    let candidates = [
        json!(text),
        json!(number),
        json!(pick.is_multiple_of(2)),
        json!({ "zz": number }),
        json!([text]),
    ];
    let differs = |v: &&Value| {
        !matches!(
            (like, v),
            (Value::String(_), Value::String(_))
                | (Value::Number(_), Value::Number(_))
                | (Value::Bool(_), Value::Bool(_))
                | (Value::Object(_), Value::Object(_))
                | (Value::Array(_), Value::Array(_))
        )
    };
    let others: Vec<&Value> = candidates.iter().filter(differs).collect();
    others[pick % others.len()].clone()
}

/// Whether `inner` is a path inside `outer` (`steps[1].times` inside `steps[1]`).
fn within(inner: &str, outer: &str) -> bool {
    inner.starts_with(outer) && matches!(inner.as_bytes().get(outer.len()), Some(b'.') | Some(b'['))
}

/// Whether the field an answer names is the mutated path, encloses it (`steps[1]` for `steps[1].times`, but
/// not the whole body), or lies inside it (`steps[3][0]` when a step became an array).
fn names_path(expected: &str) -> impl Fn(&str) -> bool + '_ {
    move |field: &str| {
        field == expected
            || within(field, expected)
            || (field != "body" && !field.is_empty() && within(expected, field))
    }
}

fn counted(counter: &AtomicUsize, what: &str) {
    // Printed by the last case (proptest runs them in order on this thread).
    let ran = counter.fetch_add(1, Ordering::SeqCst) + 1;
    if ran == cases() as usize {
        eprintln!("{what}: {ran} cases passed");
    }
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(1500)
}

static STRUCTURE: AtomicUsize = AtomicUsize::new(0);
static SEMANTICS: AtomicUsize = AtomicUsize::new(0);
static TOML_FILES: AtomicUsize = AtomicUsize::new(0);

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    /// A value of the wrong type anywhere, an unknown key at any level, a required key missing, a body that
    /// is not JSON or not an object.
    #[test]
    fn every_body_of_the_wrong_shape_is_refused_naming_the_field(
        endpoint in 0..endpoints().len(),
        kind in 0..5usize,
        pick in 0..1000usize,
        text in "[a-z ]{0,12}",
        number in -1e6..1e6f64,
        cut in 0.0..1.0f64,
    ) {
        static APP: std::sync::OnceLock<App> = std::sync::OnceLock::new();
        let app = APP.get_or_init(|| App::start("structure"));
        let (path, valid, required) = endpoints().swap_remove(endpoint);
        let mut all = Vec::new();
        paths(&valid, &mut Vec::new(), &mut all);
        let objects: Vec<Vec<Step>> = std::iter::once(Vec::new())
            .chain(all.iter().filter(|p| at_mut(&mut valid.clone(), p).is_object()).cloned())
            .collect();
        match kind {
            0 if !all.is_empty() => {
                let target = &all[pick % all.len()];
                let mut body = valid.clone();
                let slot = at_mut(&mut body, target);
                *slot = other_type(slot, pick / 7, &text, number);
                let expected = path_name(target);
                app.refuses(path, body.to_string().into_bytes(), names_path(&expected))?;
            }
            1 => {
                let at = &objects[pick % objects.len()];
                let mut body = valid.clone();
                let key = format!("zz_{}", text.replace(' ', "_"));
                at_mut(&mut body, at)[key.as_str()] = json!(number);
                let expected = path_name(&[at.clone(), vec![Step::Key(key.clone())]].concat());
                // serde names the object that has the unknown key, or the key itself.
                app.refuses(path, body.to_string().into_bytes(), |field| {
                    field == expected || names_path(&expected)(field)
                })?;
            }
            2 if !required.is_empty() => {
                let key = required[pick % required.len()];
                let mut body = valid.clone();
                body.as_object_mut().unwrap().remove(key);
                app.refuses(path, body.to_string().into_bytes(), |field| field == key)?;
            }
            3 => {
                // Cut short (never to nothing or white space: an empty body means "no fields"), or trailing junk.
                let text = valid.to_string();
                let body = if pick % 2 == 0 {
                    let end = 1 + ((text.len() - 2) as f64 * cut) as usize;
                    text[..end].to_string()
                } else {
                    format!("{text} {}", if text.is_empty() { "x" } else { "}" })
                };
                // Cut short, serde names the field it was reading when the body ended, or the body; junk after
                // the value is the body's fault.
                let cut_short = pick % 2 == 0;
                app.refuses(path, body.into_bytes(), |field| {
                    if cut_short { !field.is_empty() } else { field == "body" }
                })?;
            }
            _ => {
                let body = [json!(number), json!(text), json!(pick.is_multiple_of(2)), Value::Null][pick % 4].clone();
                app.refuses(path, body.to_string().into_bytes(), |field| field == "body")?;
            }
        }
        counted(&STRUCTURE, "bodies of the wrong shape (each a 4xx naming the field, nothing changed)");
    }
}

static GUARD: AtomicUsize = AtomicUsize::new(0);

/// An origin that is not the tests' own (`http://127.0.0.1:8080`): another scheme, port or host, or `null`.
fn foreign_origin() -> impl Strategy<Value = String> {
    prop_oneof![
        (
            "[a-z][a-z0-9-]{0,12}\\.(example|test|com)",
            prop::option::of(1..65535u16),
            any::<bool>()
        )
            .prop_map(|(host, port, tls)| {
                let scheme = if tls { "https" } else { "http" };
                port.map_or(format!("{scheme}://{host}"), |port| format!("{scheme}://{host}:{port}"))
            }),
        (1..65535u16)
            .prop_filter("another port", |port| *port != 8080)
            .prop_map(|port| format!("http://127.0.0.1:{port}")),
        Just("https://127.0.0.1:8080".to_string()),
        Just("null".to_string()),
    ]
}

/// A media type other than JSON: the three a form can send without a preflight, and any other.
fn not_json() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("text/plain".to_string()),
        Just("text/plain; charset=utf-8".to_string()),
        Just("application/x-www-form-urlencoded".to_string()),
        Just("multipart/form-data; boundary=x".to_string()),
        "[a-z]{1,10}/[a-z.+-]{1,12}".prop_filter("not JSON", |t| t != "application/json"),
    ]
}

/// A name that is no address, not `localhost` and not this machine's: a rebinding page's name.
fn foreign_host() -> impl Strategy<Value = String> {
    (
        "[a-z][a-z0-9-]{0,12}(\\.[a-z0-9-]{1,8}){0,2}\\.(example|test|attacker)",
        prop::option::of(1..65535u16),
    )
        .prop_map(|(name, port)| port.map_or(name.clone(), |port| format!("{name}:{port}")))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    /// A valid command from another site's page (its `Origin`, or `Sec-Fetch-Site: cross-site`), with a body
    /// that is not JSON, or to a name the robot does not answer to: refused by the guard, nothing changed.
    #[test]
    fn every_request_from_another_site_another_name_or_not_in_json_is_refused(
        endpoint in 0..endpoints().len(),
        kind in 0..4usize,
        origin in foreign_origin(),
        media_type in prop::option::of(not_json()),
        host in foreign_host(),
    ) {
        static APP: std::sync::OnceLock<App> = std::sync::OnceLock::new();
        let app = APP.get_or_init(|| App::start("guard"));
        let (path, body, _) = endpoints().swap_remove(endpoint);
        let json = ("content-type", "application/json");
        let own = format!("http://{OWN_HOST}");
        match kind {
            0 => app.guard_refuses(path, &[("host", OWN_HOST), json, ("origin", &origin)], &body, (403, "cross_site", "origin"))?,
            1 => app.guard_refuses(
                path,
                &[("host", OWN_HOST), json, ("origin", &own), ("sec-fetch-site", "cross-site")],
                &body,
                (403, "cross_site", "origin"),
            )?,
            2 => {
                let mut headers = vec![("host", OWN_HOST), ("origin", own.as_str())];
                if let Some(media_type) = &media_type {
                    headers.push(("content-type", media_type));
                }
                app.guard_refuses(path, &headers, &body, (415, "unsupported_media_type", "content-type"))?;
            }
            _ => app.guard_refuses(path, &[("host", &host), json], &body, (421, "unknown_host", "host"))?,
        }
        counted(&GUARD, "requests of other sites, names or media types (each refused by the guard, nothing changed)");
    }
}

/// Names that are no coil of a four-coil robot, even trimmed and in capitals (the priors accept " b").
fn not_a_coil() -> impl Strategy<Value = String> {
    "[A-Za-z0-9 ]{0,4}".prop_filter("not a coil", |s| {
        !["A", "B", "C", "D"].contains(&s.trim().to_ascii_uppercase().as_str())
    })
}

/// Far beyond any classroom: 5 m to 10³⁰⁰ m, either sign.
fn far() -> impl Strategy<Value = f64> {
    prop_oneof![5.0..1e300f64, -1e300..-5.0f64]
}

/// A well-typed body with a value no endpoint may accept, and the field its refusal must name.
fn semantically_bad() -> impl Strategy<Value = (&'static str, Value, String)> {
    let case = |path: &'static str, body: Value, field: &str| (path, body, field.to_string());
    prop_oneof![
        (0..3usize, far()).prop_map(move |(axis, v)| {
            let mut target = [1.5, 1.5, 1.0];
            target[axis] = v;
            case("/api/move", json!({"target": target}), "target")
        }),
        (0..3usize, far()).prop_map(move |(axis, v)| {
            let mut delta = [0.0; 3];
            delta[axis] = v;
            case("/api/move", json!({"target": delta, "relative": true}), "target")
        }),
        far().prop_map(move |d| case("/api/jog", json!({"axis": "z", "delta": d}), "delta")),
        Just(case("/api/jog", json!({"axis": "x", "delta": 0.0}), "delta")),
        "[a-w]{1,3}".prop_map(move |axis| case("/api/jog", json!({"axis": axis, "delta": 0.05}), "axis")),
        any::<i64>()
            .prop_filter("not ±1", |d| d.abs() != 1)
            .prop_map(move |d| case("/api/jog/hold", json!({"axis": "x", "direction": d}), "direction")),
        prop_oneof![Just(0.0), 1000.001..1e300f64, -1e300..-1000.001f64].prop_map(move |t| case(
            "/api/coil/step",
            json!({"coil": "B", "turns": t}),
            "turns"
        )),
        not_a_coil().prop_map(move |c| case("/api/coil/step", json!({"coil": c, "turns": 0.5}), "coil")),
        not_a_coil().prop_map(move |c| case("/api/coil/run", json!({"coil": c, "direction": "wind"}), "coil")),
        "[a-z]{1,8}"
            .prop_filter("no direction", |d| d != "wind" && d != "unwind")
            .prop_map(move |d| case("/api/coil/run", json!({"coil": "A", "direction": d}), "direction")),
        not_a_coil().prop_map(move |c| case("/api/coil/zero", json!({"coil": c}), "coil")),
        prop_oneof!["[ ]{0,5}", "[a-z]{61,90}"].prop_map(move |n| case(
            "/api/positions/save",
            json!({"name": n}),
            "name"
        )),
        "[a-z ]{1,20}"
            .prop_filter("not saved", |n| n != "desk")
            .prop_map(move |n| case("/api/positions/go", json!({"name": n}), "name")),
        "[a-z ]{1,20}"
            .prop_filter("not saved", |n| n != "desk")
            .prop_map(move |n| case("/api/positions/delete", json!({"name": n}), "name")),
        // What the step editor writes, with a number it would not take: the text's own check names it.
        prop_oneof![-1e300..-1e-6f64, 86_400.001..1e300f64].prop_map(move |s| case(
            "/api/programs/save",
            json!({"name": "w", "source": format!("wait {s} s\n")}),
            "source"
        )),
        prop_oneof![1_000_001..u32::MAX].prop_map(move |t| case(
            "/api/programs/save",
            json!({"name": "r", "source": format!("repeat {t} {{\n  wait 1 s\n}}\n")}),
            "source"
        )),
        (0..3usize, far()).prop_map(move |(axis, v)| {
            let mut target = [1.5, 1.5, 1.0];
            target[axis] = v;
            let [x, y, z] = target;
            case(
                "/api/programs/save",
                json!({"name": "g", "source": format!("wait 1 s\nmove to ({x}, {y}, {z})\n")}),
                "source",
            )
        }),
        "[a-z]{1,10}"
            .prop_filter("not saved", |n| n != "desk")
            .prop_map(move |n| case(
                "/api/programs/save",
                json!({"name": "p", "source": format!("go \"{n}\"\n")}),
                "source"
            )),
        "[a-z ]{1,20}"
            .prop_filter("not saved", |n| n != "square")
            .prop_map(move |n| case("/api/programs/run", json!({"name": n}), "name")),
        prop_oneof![-1e300..0.000999f64, 1.0001..1e300f64].prop_map(move |r| case(
            "/api/challenge/start",
            json!({"target": [1.9, 1.2, 0.8], "radius_m": r, "mode": "coils"}),
            "radius_m"
        )),
        (0..3usize, far()).prop_map(move |(axis, v)| {
            let mut target = [1.5, 1.5, 1.0];
            target[axis] = v;
            case(
                "/api/challenge/start",
                json!({"target": target, "radius_m": 0.05, "mode": "cartesian"}),
                "target",
            )
        }),
        prop::collection::vec(-1e300..1e300f64, 0..8)
            .prop_filter("not four", |l| l.len() != 4)
            .prop_map(move |l| case("/api/kinematics/fk", json!({"lengths": l}), "lengths")),
        (0..4usize, -1e300..=0.0f64).prop_map(move |(i, v)| {
            let mut lengths = [2.345; 4];
            lengths[i] = v;
            case("/api/kinematics/fk", json!({"lengths": lengths}), "lengths")
        }),
        (0..6usize, -1e300..=0.0f64).prop_map(move |(i, v)| {
            let mut d = json!({"ab": 3, "ac": 4.243, "ad": 3, "bc": 3, "bd": 4.243, "cd": 3});
            let key = ["ab", "ac", "ad", "bc", "bd", "cd"][i];
            d[key] = json!(v);
            case("/api/trilaterate", json!({"distances": d}), "distances")
        }),
        prop_oneof![-1e300..=0.0f64, 0.5001..1e300f64].prop_map(move |e| case(
            "/api/trilaterate/report",
            json!({"distances": {"ab": 3, "ac": 4.243, "ad": 3, "bc": 3, "bd": 4.243, "cd": 3},
                   "heights": [2, 2, 2, 2], "tape_error_m": e}),
            "tape_error_m"
        )),
        prop::collection::vec(0.0..3.0f64, 0..8)
            .prop_filter("not four", |h| h.len() != 4)
            .prop_map(move |h| case(
                "/api/trilaterate/report",
                json!({"distances": {"ab": 3, "ac": 4.243, "ad": 3, "bc": 3, "bd": 4.243, "cd": 3}, "heights": h}),
                "heights"
            )),
        prop::collection::vec(prop::array::uniform3(-5.0..5.0f64), 0..9)
            .prop_filter("not four", |c| c.len() != 4)
            .prop_map(move |c| case("/api/robot/coils", json!({"coils": c}), "coils")),
        (1..4usize, 0.0..0.009f64).prop_map(move |(i, offset)| {
            let mut coils = [[0.0, 0.0, 2.0], [3.0, 0.0, 2.0], [3.0, 3.0, 2.0], [0.0, 3.0, 2.0]];
            coils[i] = coils[i - 1];
            coils[i][2] += offset;
            case("/api/robot/coils", json!({"coils": coils}), &format!("coils[{i}]"))
        }),
        // On or below the floor, or beyond the geometry's ±1e6 m.
        (0..4usize, prop_oneof![-1e300..=0.0f64, 1.0001e6..1e300f64]).prop_map(move |(i, v)| {
            let mut coils = [[0.0, 0.0, 2.0], [3.0, 0.0, 2.0], [3.0, 3.0, 2.0], [0.0, 3.0, 2.0]];
            coils[i][2] = v;
            case("/api/robot/coils", json!({"coils": coils}), "coils")
        }),
        prop_oneof![Just(0usize), 61..100_000usize].prop_map(move |n| case(
            "/api/calibration/propose",
            json!({"count": n}),
            "count"
        )),
        prop_oneof![-1e300..=0.0f64, 1.0..1e300f64].prop_map(move |s| case(
            "/api/calibration/record",
            json!({"known_position": [1.5, 1.5, 1.0], "sigma_m": s}),
            "sigma_m"
        )),
        (0.0001..0.1f64).prop_map(move |s| case("/api/calibration/record", json!({"sigma_m": s}), "sigma_m")),
        (0..3usize, prop_oneof![1.0001e6..1e300f64, -1e300..-1.0001e6f64]).prop_map(move |(i, v)| {
            let mut known = [1.5, 1.5, 1.0];
            known[i] = v;
            case(
                "/api/calibration/record",
                json!({"known_position": known}),
                &format!("known_position[{i}]"),
            )
        }),
        prop_oneof![1.0001e6..1e300f64, -1e300..-1.0001e6f64].prop_map(move |h| case(
            "/api/calibration/priors",
            json!({"tape": [], "heights": [{"coil": "B", "height_m": h}]}),
            "heights[0].height_m"
        )),
        "[A-Z]{0,3}"
            .prop_filter("no pair", |p| p.len() != 2
                || p.chars().any(|c| !"ABCD".contains(c))
                || p.as_bytes()[0] == p.as_bytes()[1])
            .prop_map(move |p| case(
                "/api/calibration/priors",
                json!({"tape": [{"pair": p, "distance_m": 3.0}], "heights": []}),
                "tape[0].pair"
            )),
        prop_oneof![-1e300..=0.0f64, 1.0001e6..1e300f64].prop_map(move |d| case(
            "/api/calibration/priors",
            json!({"tape": [{"pair": "AC", "distance_m": d}], "heights": []}),
            "tape[0].distance_m"
        )),
        not_a_coil().prop_map(move |c| case(
            "/api/calibration/priors",
            json!({"tape": [], "heights": [{"coil": c, "height_m": 2.0}]}),
            "heights[0].coil"
        )),
        prop_oneof![Just("fixed"), Just("shared"), Just("per_winch")].prop_map(move |d| case(
            "/api/calibration/fit",
            json!({"drum_radius": d}),
            "poses"
        )),
        prop_oneof!["[ ]{0,3}", "[a-z]{41,60}"].prop_map(move |n| case(
            "/api/session/name",
            json!({"name": n}),
            "name"
        )),
        (10_001..u64::MAX).prop_map(move |d| case(
            "/api/sim/fault",
            json!({"coil": "C", "fault": "slow", "delay_ms": d}),
            "delay_ms"
        )),
        not_a_coil().prop_map(move |c| case("/api/sim/fault", json!({"coil": c, "fault": "detach"}), "coil")),
        prop_oneof![Just("detach"), Just("attach"), Just("slow")].prop_map(move |f| case(
            "/api/sim/fault",
            json!({"coil": "A", "fault": f, "message": "boom"}),
            "message"
        )),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    /// Well-typed bodies with values out of range, unknown names, unreachable targets, impossible layouts.
    #[test]
    fn every_value_out_of_range_is_refused_naming_the_field((path, body, field) in semantically_bad()) {
        static APP: std::sync::OnceLock<App> = std::sync::OnceLock::new();
        let app = APP.get_or_init(|| App::start("semantics"));
        app.refuses(path, body.to_string().into_bytes(), |named| named.contains(field.as_str()))?;
        counted(&SEMANTICS, "values out of range (each a 4xx naming the field, nothing changed)");
    }
}

/// The default configuration as the server writes it, with a saved position, last lengths and the other
/// names and origins of a reverse proxy; and a sequence as the previous version kept them, which the loader
/// makes a program.
fn valid_toml() -> String {
    let config = Config {
        last_lengths: Some(vec![2.345; 4]),
        positions: vec![cablebot::config::SavedPosition {
            name: "desk".into(),
            position: [1.5, 1.5, 1.0],
            lengths: vec![2.345; 4],
        }],
        allowed_hosts: vec!["robot.school.example".into()],
        allowed_origins: vec!["https://proxy.school.example".into()],
        ..Config::default()
    };
    toml::to_string(&config).unwrap()
        + "\n[[sequences]]\nname = \"square\"\nsteps = [{ kind = \"wait\", seconds = 1.0 }, { kind = \"go_to\", target = [1.2, 1.2, 1.0] }]\n"
}

/// Replacement values for a `key = value` line: other types, out-of-range numbers, TOML's special floats.
fn bad_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("-1.0".to_string()),
        Just("0".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("\"text\"".to_string()),
        Just("true".to_string()),
        Just("[]".to_string()),
        Just("[1.0, \"x\"]".to_string()),
        Just("{ a = 1 }".to_string()),
        (-1e12..1e12f64).prop_map(|v| format!("{v:e}")),
        any::<i64>().prop_map(|v| v.to_string()),
    ]
}

/// Whether a loader's message names `key`: as written (`max_speed_m_s`), or in words without its unit, as the
/// geometry's messages say it (`winch A drum radius` for `drum_radius_m`, `wound length at home` for
/// `wound_at_home_m`).
fn names_key(message: &str, key: &str) -> bool {
    let mut words = key;
    for unit in ["_m_s2", "_m_s", "_m2", "_mm", "_ms", "_hz", "_kg", "_m", "_n", "_s"] {
        if let Some(stem) = words.strip_suffix(unit) {
            words = stem;
            break;
        }
    }
    let message_words = message.replace('-', " ");
    // One-letter parts (the `z` of `floor_z_m`) are left out: "floor height" names it.
    message.contains(key)
        || words
            .split('_')
            .filter(|word| word.len() > 1)
            .all(|word| message_words.contains(word))
}

/// The kind of a TOML value as the loader sees it: integers and floats are both numbers.
fn toml_kind(value: &str) -> Option<&'static str> {
    let parsed: toml::Table = toml::from_str(&format!("v = {value}")).ok()?;
    Some(match parsed.get("v")? {
        toml::Value::Integer(_) | toml::Value::Float(_) => "number",
        toml::Value::String(_) => "string",
        toml::Value::Boolean(_) => "boolean",
        toml::Value::Array(_) => "array",
        toml::Value::Table(_) => "table",
        toml::Value::Datetime(_) => "datetime",
    })
}

/// Whether replacing `original` by `replacement` must be refused: another kind of value, or a number that is
/// not finite.
fn must_be_refused(original: &str, replacement: &str) -> bool {
    let (Some(was), Some(now)) = (toml_kind(original), toml_kind(replacement)) else {
        return false;
    };
    let not_finite = matches!(
        toml::from_str::<toml::Table>(&format!("v = {replacement}")).ok().and_then(|t| t.get("v").cloned()),
        Some(toml::Value::Float(f)) if !f.is_finite()
    );
    was != now || not_finite
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    /// The configuration file with one bad value, an unknown key, a line removed, or cut short: the loader
    /// never panics; an unknown key, a number that is not finite and a value of the wrong type are refused; a
    /// refusal names the key (and leaves the file alone); what it accepts starts a robot.
    #[test]
    fn the_configuration_loader_names_what_is_wrong_and_never_panics(
        line_pick in 0..10_000usize,
        kind in 0..4usize,
        value in bad_value(),
        cut in 0.0..1.0f64,
    ) {
        let text = valid_toml();
        let lines: Vec<&str> = text.lines().collect();
        let assignments: Vec<usize> = (0..lines.len())
            .filter(|&i| lines[i].contains(" = ") && !lines[i].starts_with('['))
            .collect();
        let chosen = assignments[line_pick % assignments.len()];
        let key = lines[chosen].split(" = ").next().unwrap().trim().to_string();
        // `names`: the key a refusal must name; `must_refuse`: whether the file has to be refused.
        let (changed, names, must_refuse) = match kind {
            0 => {
                let mut out = lines.clone();
                let line = format!("{key} = {value}");
                out[chosen] = &line;
                let original = lines[chosen].split_once(" = ").unwrap().1;
                (out.join("\n"), Some(key.clone()), must_be_refused(original, &value))
            }
            1 => {
                let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
                out.insert(chosen + 1, "colour_of_the_sky = \"blue\"".to_string());
                (out.join("\n"), Some("colour_of_the_sky".to_string()), true)
            }
            2 => {
                let mut out = lines.clone();
                out.remove(chosen);
                (out.join("\n"), None, false)
            }
            _ => (text[..((text.len() as f64) * cut) as usize].to_string(), None, false),
        };
        let folder = temp_folder("toml");
        let path = folder.join("cablebot.toml");
        std::fs::write(&path, &changed).unwrap();
        let outcome = std::panic::catch_unwind(|| ConfigStore::open(&path).map(|store| store.get()));
        prop_assert!(outcome.is_ok(), "the loader panicked on:\n{}", changed);
        match outcome.unwrap() {
            Ok(config) => {
                prop_assert!(!must_refuse, "accepted although {:?} is an unknown key, not finite or of the wrong type:\n{}", names, changed);
                // Accepted: it is valid and the server can build its robot from it.
                let design = config.validate();
                prop_assert!(design.is_ok(), "loaded but invalid: {:?}\n{}", design.err(), changed);
                let started = std::panic::catch_unwind(|| {
                    backend::simulated(&config, &design.unwrap(), 1.0, 0.0).map(|_| ())
                });
                prop_assert!(
                    matches!(started, Ok(Ok(()))),
                    "the robot did not start ({:?}) from:\n{}",
                    started.as_ref().map(|r| r.as_ref().err().map(ToString::to_string)).ok(),
                    changed
                );
            }
            Err(error) => {
                let message = error.to_string();
                if let Some(key) = &names {
                    prop_assert!(names_key(&message, key), "{} not named in: {}\n{}", key, message, changed);
                }
                prop_assert_eq!(std::fs::read_to_string(&path).unwrap(), changed, "a refused file is left alone");
            }
        }
        counted(&TOML_FILES, "configuration files (no panic; refusals name the key, accepted ones start a robot)");
    }
}
