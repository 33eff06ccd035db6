//! Starts the real `cablebot` binary on a free port and talks HTTP to it, as a browser would.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// A running server, stopped (SIGTERM) when dropped.
struct Server {
    child: Child,
    addr: String,
}

impl Server {
    fn start(config: &std::path::Path) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_cablebot"))
            .args(["--addr", "127.0.0.1:0", "--config"])
            .arg(config)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("the server binary starts");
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

    /// One HTTP/1.1 request; returns the status code, the raw headers and the body.
    fn get(&self, path: &str, extra_headers: &str) -> (u16, String, Vec<u8>) {
        let mut stream = TcpStream::connect(&self.addr).expect("connects");
        stream
            .set_read_timeout(Some(Duration::from_secs(10)))
            .expect("timeout set");
        write!(
            stream,
            "GET {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\n{extra_headers}\r\n",
            self.addr
        )
        .expect("request sent");
        let mut response = Vec::new();
        stream.read_to_end(&mut response).expect("response read");
        let split = response.windows(4).position(|w| w == b"\r\n\r\n").expect("headers end");
        let head = String::from_utf8_lossy(&response[..split]).to_string();
        let status = head
            .split(' ')
            .nth(1)
            .and_then(|code| code.parse().ok())
            .expect("status code");
        (status, head, response[split + 4..].to_vec())
    }

    fn terminate(mut self) -> ExitStatus {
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

fn temp_config(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cablebot-test-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join("cablebot.toml")
}

fn body_text(body: &[u8]) -> String {
    String::from_utf8_lossy(body).to_string()
}

#[test]
fn pages_are_rendered_on_the_server_with_the_navigation_bar() {
    let server = Server::start(&temp_config("pages"));
    for (path, title) in [("/", "Control"), ("/setup", "Setup"), ("/calibration", "Calibration")] {
        let (status, _, body) = server.get(path, "");
        let html = body_text(&body);
        assert_eq!(status, 200, "{path}");
        assert!(
            html.contains(&format!("<title>{title} · cablebot</title>")),
            "{path}: {html}"
        );
        assert!(html.contains(&format!("<h1>{title}</h1>")), "{path}");
        for link in [r#"href="/""#, r#"href="/setup""#, r#"href="/calibration""#] {
            assert!(html.contains(link), "{path} lacks the nav link {link}");
        }
        assert!(html.contains("/pkg/cablebot.wasm"), "{path} loads the hydration bundle");
    }
    assert!(server.terminate().success(), "SIGTERM ends the server cleanly");
}

#[test]
fn unknown_pages_answer_404_inside_the_app() {
    let server = Server::start(&temp_config("404"));
    let (status, _, body) = server.get("/no-such-page", "");
    assert_eq!(status, 404);
    assert!(body_text(&body).contains("Page not found"));
}

#[test]
fn responses_are_compressed_when_the_browser_accepts_it() {
    let server = Server::start(&temp_config("gzip"));
    let (status, head, body) = server.get("/", "Accept-Encoding: gzip\r\n");
    assert_eq!(status, 200);
    assert!(head.to_ascii_lowercase().contains("content-encoding: gzip"), "{head}");
    assert!(!body_text(&body).contains("<title>"), "the body is not plain HTML");
}

#[test]
fn a_broken_config_file_stops_the_server_with_a_message_naming_the_file() {
    let config = temp_config("broken");
    std::fs::write(&config, "this is = = not toml").expect("written");
    let output = Command::new(env!("CARGO_BIN_EXE_cablebot"))
        .args(["--addr", "127.0.0.1:0", "--config"])
        .arg(&config)
        .output()
        .expect("runs");
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains(&config.display().to_string()), "{stderr}");
    assert!(stderr.contains("not valid"), "{stderr}");
}

#[test]
fn help_explains_every_flag() {
    let output = Command::new(env!("CARGO_BIN_EXE_cablebot"))
        .arg("--help")
        .output()
        .expect("runs");
    assert!(output.status.success());
    let help = String::from_utf8_lossy(&output.stdout);
    for flag in [
        "--addr",
        "--config",
        "--site-root",
        "--site-pkg-dir",
        "--output-name",
        "LEPTOS_SITE_ROOT",
    ] {
        assert!(help.contains(flag), "--help lacks {flag}:\n{help}");
    }
}
