//! `program_abort`: how fast a program's button aborts its line, as a class sees it. A program moves the
//! platform inside `abort { … } when button red`; a second client presses `red` while it moves; the time is
//! taken from the press being sent to the event of the instant in which the program heard it — the instant in
//! which the abort braked the line — arriving on a third client's event stream. `--rounds` times, with
//! `--clients` more devices on the event stream. Run it with `make bench-programs`; figures go to
//! docs/PERFORMANCE.md.

use cablebot_benches::http;
use cablebot_benches::server::Server;
use cablebot_benches::stats::Sample;
use std::io::BufRead;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread;
use std::time::{Duration, Instant};

/// The issue's goal: the line is braked within one 20 ms instant of the press.
const GOAL_MS: f64 = 20.0;
const PROGRAM: &str = "abort {\n  move to (1.9, 1.5, 1.0)\n  move to (1.1, 1.5, 1.0)\n} when button red";

fn main() {
    let mut server = PathBuf::from("target/release/cablebot");
    let (mut rounds, mut clients) = (50usize, 0usize);
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args.next().unwrap_or_default();
        match flag.as_str() {
            "--server" => server = PathBuf::from(value),
            "--rounds" => rounds = value.parse().unwrap_or(rounds),
            "--clients" => clients = value.parse().unwrap_or(clients),
            other => {
                eprintln!("unknown flag {other}; usage: program_abort [--server PATH] [--rounds 50] [--clients 0]");
                std::process::exit(2);
            }
        }
    }
    if let Err(error) = run(&server, rounds, clients) {
        eprintln!("program_abort: {error}");
        std::process::exit(1);
    }
}

fn run(binary: &std::path::Path, rounds: usize, clients: usize) -> Result<(), String> {
    let server = Server::start(binary, "program-abort", &[])?;
    let addr = server.addr.clone();
    // The other devices of the class, reading the stream as fast as it comes.
    let done = Arc::new(AtomicBool::new(false));
    let readers: Vec<_> = (0..clients)
        .map(|_| {
            let (addr, done) = (addr.clone(), done.clone());
            thread::spawn(move || {
                if let Ok(mut stream) = http::event_stream(&addr) {
                    let mut line = String::new();
                    while !done.load(Ordering::Relaxed) && stream.read_line(&mut line).is_ok_and(|n| n > 0) {
                        line.clear();
                    }
                }
            })
        })
        .collect();
    // The class's own device, read without pause by a thread that notes when each press was heard.
    let events = http::event_stream(&addr).map_err(|e| format!("event stream: {e}"))?;
    let (heard, hearings) = std::sync::mpsc::channel();
    thread::spawn(move || listen(events, heard));
    let mut latencies = Vec::with_capacity(rounds);
    for round in 0..rounds {
        post(
            &addr,
            "/api/programs/run",
            &serde_json::json!({ "source": PROGRAM }).to_string(),
        )?;
        wait_state(&addr, |s| s["moving"] == true, "the program's line moving")?;
        // Somewhere along the line, not always at the same place.
        thread::sleep(Duration::from_millis(200 + 37 * (round as u64 % 8)));
        let pressed = Instant::now();
        post(&addr, "/api/programs/button", r#"{"button":"red"}"#)?;
        let at = hearings
            .recv_timeout(Duration::from_secs(5))
            .map_err(|_| "the press was never heard on the event stream".to_string())?;
        latencies.push(at.saturating_duration_since(pressed));
        wait_state(&addr, |s| s["program"]["running"] == false, "the program's end")?;
        wait_state(
            &addr,
            |s| s["moving"] == false && s["motion"].is_null(),
            "the robot at rest",
        )?;
        post(&addr, "/api/move", r#"{"target":[1.5,1.5,1.0]}"#)?;
        wait_state(
            &addr,
            |s| {
                let x = s["position"][0].as_f64().unwrap_or(0.0);
                s["moving"] == false && s["motion"].is_null() && (x - 1.5).abs() < 2e-3
            },
            "back at the start",
        )?;
    }
    done.store(true, Ordering::Relaxed);
    drop(server);
    for reader in readers {
        let _ = reader.join();
    }
    let sample = Sample::new(latencies);
    println!("## A program's button aborts its line ({rounds} presses, {clients} more clients on the event stream)");
    println!(
        "press sent → the instant that heard it, on the event stream: {} (goal ≤ {GOAL_MS} ms) {}",
        sample.summary(),
        if sample.quantile(0.99) <= GOAL_MS { "✓" } else { "✗" }
    );
    Ok(())
}

fn post(addr: &str, path: &str, body: &str) -> Result<(), String> {
    let answer = http::request(addr, "POST", path, body).map_err(|e| format!("{path}: {e}"))?;
    if answer.status != 200 {
        return Err(format!("{path}: {} {}", answer.status, answer.text()));
    }
    Ok(())
}

fn wait_state(addr: &str, ok: impl Fn(&serde_json::Value) -> bool, what: &str) -> Result<(), String> {
    let limit = Instant::now() + Duration::from_secs(30);
    while Instant::now() < limit {
        let answer = http::request(addr, "GET", "/api/state", "").map_err(|e| format!("state: {e}"))?;
        if let Ok(state) = serde_json::from_str::<serde_json::Value>(&answer.text()) {
            if ok(&state) {
                return Ok(());
            }
        }
        thread::sleep(Duration::from_millis(10));
    }
    Err(format!("timed out waiting for {what}"))
}

/// Reads the stream for good; sends the time of every `program_instant` in which `red` is present.
fn listen(mut events: impl BufRead, heard: std::sync::mpsc::Sender<Instant>) {
    let mut line = String::new();
    while events.read_line(&mut line).is_ok_and(|n| n > 0) {
        let at = Instant::now();
        let event = line
            .trim()
            .strip_prefix("data:")
            .and_then(|data| serde_json::from_str::<serde_json::Value>(data.trim()).ok());
        line.clear();
        let Some(event) = event else { continue };
        let red = event["present"]
            .as_array()
            .is_some_and(|p| p.iter().any(|s| s["button"] == "red"));
        if event["event"] == "program_instant" && red && heard.send(at).is_err() {
            return;
        }
    }
}
