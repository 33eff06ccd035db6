//! Starts the real `cablebot` binary on a free port and talks HTTP to it, as a browser or a script would.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// A running server, killed when dropped.
pub struct Server {
    child: Child,
    pub addr: String,
}

pub struct Response {
    pub status: u16,
    pub head: String,
    pub body: Vec<u8>,
}

impl Response {
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).to_string()
    }

    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.text()))
    }
}

impl Server {
    /// Starts the server with `config`; simulated time runs `time_scale` times faster than wall time.
    pub fn start_with(config: &Path, time_scale: f64) -> Server {
        Self::start_args(config, &["--sim-time-scale", &time_scale.to_string()], &[])
    }

    /// Starts the server with `config`, extra flags and extra environment variables.
    pub fn start_args(config: &Path, args: &[&str], envs: &[(&str, &str)]) -> Server {
        let mut child = server_command(config, args, envs)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start the server {}: {e}", server_binary().display()));
        let stdout = child.stdout.take().expect("stdout is piped");
        let mut line = String::new();
        BufReader::new(stdout)
            .read_line(&mut line)
            .expect("the server prints its address");
        let addr = line
            .trim()
            .strip_prefix("cablebot listening on http://")
            .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
            .to_string();
        Server { child, addr }
    }

    /// A server started by the test itself (to read its output), talked to at `addr` and killed when dropped.
    pub fn adopt(child: Child, addr: String) -> Server {
        Server { child, addr }
    }

    pub fn start(config: &Path) -> Server {
        Self::start_with(config, 1.0)
    }

    fn connect(&self) -> TcpStream {
        let stream = TcpStream::connect(&self.addr).expect("connects");
        stream
            .set_read_timeout(Some(Duration::from_secs(20)))
            .expect("timeout set");
        stream
    }

    /// One HTTP/1.1 request with `Connection: close`, a JSON body.
    pub fn request(&self, method: &str, path: &str, extra_headers: &str, body: &str) -> Response {
        self.request_raw(
            method,
            path,
            &format!("Content-Type: application/json\r\n{extra_headers}"),
            body.as_bytes(),
        )
    }

    /// One HTTP/1.1 request with `Connection: close` and only the headers given (each ending in `\r\n`).
    pub fn request_raw(&self, method: &str, path: &str, headers: &str, body: &[u8]) -> Response {
        let mut request = format!(
            "{method} {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\nContent-Length: {}\r\n{headers}\r\n",
            self.addr,
            body.len()
        )
        .into_bytes();
        request.extend_from_slice(body);
        self.raw_bytes(&request)
    }

    /// One request exactly as written (request line, headers, blank line, body), for tests of the headers
    /// themselves (`Host`, `Origin`, `Content-Type`); it should say `Connection: close`.
    pub fn raw(&self, request: &str) -> Response {
        self.raw_bytes(request.as_bytes())
    }

    fn raw_bytes(&self, request: &[u8]) -> Response {
        let mut stream = self.connect();
        stream.write_all(request).expect("request sent");
        let mut raw = Vec::new();
        stream.read_to_end(&mut raw).expect("response read");
        let split = raw.windows(4).position(|w| w == b"\r\n\r\n").expect("headers end");
        let head = String::from_utf8_lossy(&raw[..split]).to_string();
        let status = head
            .split(' ')
            .nth(1)
            .and_then(|code| code.parse().ok())
            .expect("status code");
        Response {
            status,
            head,
            body: raw[split + 4..].to_vec(),
        }
    }

    pub fn get(&self, path: &str) -> Response {
        self.request("GET", path, "", "")
    }

    pub fn post(&self, path: &str, body: &str) -> Response {
        self.request("POST", path, "", body)
    }

    /// POSTs and returns the status, or `None` if the server is gone before it answered (killed).
    pub fn try_post(&self, path: &str, body: &str) -> Option<u16> {
        let mut stream = TcpStream::connect(&self.addr).ok()?;
        stream.set_read_timeout(Some(Duration::from_secs(20))).ok()?;
        write!(
            stream,
            "POST {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\nContent-Type: application/json\r\n\
             Content-Length: {}\r\n\r\n{body}",
            self.addr,
            body.len()
        )
        .ok()?;
        let mut raw = Vec::new();
        stream.read_to_end(&mut raw).ok()?;
        let head = String::from_utf8_lossy(&raw);
        head.starts_with("HTTP/1.1 ")
            .then(|| head.split(' ').nth(1)?.parse().ok())
            .flatten()
    }

    /// SIGKILL now, without waiting (a crash: nothing runs after it). `Drop` reaps the process.
    pub fn kill(&self) {
        let status = Command::new("kill")
            .args(["-KILL", &self.child.id().to_string()])
            .status()
            .expect("kill runs");
        assert!(status.success());
    }

    pub fn state(&self) -> serde_json::Value {
        self.get("/api/state").json()
    }

    /// Waits until the robot stands still with no motion running, or panics after `limit`. Only states
    /// published after this call count, so a motion just accepted is not mistaken for finished.
    pub fn wait_until_idle(&self, limit: Duration) -> serde_json::Value {
        let deadline = Instant::now() + limit;
        let called_at = self.state()["sequence"].as_u64().unwrap_or_default();
        loop {
            let state = self.state();
            let fresh = state["sequence"].as_u64().unwrap_or_default() > called_at;
            if fresh && state["moving"] == false && state["motion"].is_null() {
                return state;
            }
            assert!(Instant::now() < deadline, "still moving after {limit:?}: {state}");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Polls the state until `ok` holds for it, or panics naming `what` after `limit`.
    pub fn wait_for(&self, what: &str, limit: Duration, ok: impl Fn(&serde_json::Value) -> bool) -> serde_json::Value {
        let deadline = Instant::now() + limit;
        loop {
            let state = self.state();
            if ok(&state) {
                return state;
            }
            assert!(Instant::now() < deadline, "timed out waiting for {what}: {state}");
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Opens the event stream; returns a reader of its lines.
    pub fn events(&self) -> BufReader<TcpStream> {
        let mut stream = self.connect();
        write!(
            stream,
            "GET /api/events HTTP/1.1\r\nHost: {}\r\nAccept: text/event-stream\r\n\r\n",
            self.addr
        )
        .expect("request sent");
        let mut reader = BufReader::new(stream);
        let mut line = String::new();
        while reader.read_line(&mut line).expect("headers") > 0 && line != "\r\n" {
            line.clear();
        }
        reader
    }

    pub fn terminate(mut self) -> ExitStatus {
        let status = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status()
            .expect("kill runs");
        assert!(status.success());
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            if let Some(status) = self.child.try_wait().expect("wait works") {
                return status;
            }
            assert!(
                Instant::now() < deadline,
                "the server did not stop within 10 s of SIGTERM"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The server binary under test: `CABLEBOT_SERVER` when set (the release build, from `make test`), else the
/// one cargo built for these tests.
pub fn server_binary() -> PathBuf {
    match std::env::var_os("CABLEBOT_SERVER") {
        Some(path) if !path.is_empty() => PathBuf::from(path),
        _ => PathBuf::from(env!("CARGO_BIN_EXE_cablebot")),
    }
}

/// The server's command line on a free local port with `config`, plus `args` and `envs`.
pub fn server_command(config: &Path, args: &[&str], envs: &[(&str, &str)]) -> Command {
    let mut command = Command::new(server_binary());
    command
        .args(["--addr", "127.0.0.1:0", "--config"])
        .arg(config)
        .args(args)
        .envs(envs.iter().copied());
    command
}

/// Runs the server until it exits by itself (a start that must fail); returns its status and stderr.
pub fn run_to_exit(config: &Path, args: &[&str]) -> (ExitStatus, String) {
    let mut child = server_command(config, args, &[])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start the server {}: {e}", server_binary().display()));
    let pipe = child.stderr.take();
    // Read on a thread, so a server that does not exit cannot hang the test.
    let reader = std::thread::spawn(move || {
        let mut stderr = String::new();
        if let Some(mut pipe) = pipe {
            let _ = pipe.read_to_string(&mut stderr);
        }
        stderr
    });
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        if let Some(status) = child.try_wait().expect("wait works") {
            return (status, reader.join().unwrap_or_default());
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("the server did not exit: {}", reader.join().unwrap_or_default());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A configuration path in a fresh temporary folder (the file itself does not exist yet).
pub fn temp_config(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cablebot-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join("cablebot.toml")
}

/// Reads an event stream until a `motion` event named `kind` arrives (at most `limit`); returns it.
pub fn next_motion_event(events: &mut BufReader<TcpStream>, kind: &str, limit: Duration) -> serde_json::Value {
    let deadline = Instant::now() + limit;
    let mut line = String::new();
    loop {
        assert!(Instant::now() < deadline, "no {kind} event within {limit:?}");
        line.clear();
        events.read_line(&mut line).expect("event stream");
        if let Some(data) = line.strip_prefix("data: ") {
            if let Ok(event) = serde_json::from_str::<serde_json::Value>(data.trim()) {
                if event["event"] == kind {
                    return event;
                }
            }
        }
    }
}
