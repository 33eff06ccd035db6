//! `loadgen`: a classroom against the release server with the simulated robot — `--clients` devices on the
//! event stream and `--rate` mixed commands per second (reads, moves, jogs, go to a saved position, emergency
//! stops) for `--seconds` — then the figures of docs/PERFORMANCE.md: state updates per second each client
//! received during motion, command latency, emergency-stop latency (quiet and under load), resident memory.
//!
//! Commands are sent on a fixed schedule, each on its own thread and connection, so a slow answer delays no
//! later command (no coordinated omission). Run it with `make bench-load`.

use cablebot_benches::http::{self, Answer};
use cablebot_benches::server::{load_average, Server};
use cablebot_benches::stats::Sample;
use std::io::BufRead;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::{Duration, Instant};

/// The goals of issue 8.
const GOAL_STATES_PER_S: f64 = 20.0;
const GOAL_COMMAND_P99_MS: f64 = 10.0;
const GOAL_STOP_MS: f64 = 20.0;
const GOAL_RSS_BYTES: u64 = 30 * 1024 * 1024;
/// Emergency stops timed on a quiet server before the load starts.
const QUIET_STOPS: usize = 20;
const SAVED_NAME: &str = "bench home";

struct Options {
    server: PathBuf,
    clients: usize,
    rate: f64,
    seconds: f64,
}

fn options() -> Result<Options, String> {
    let mut options = Options {
        server: PathBuf::from("target/release/cablebot"),
        clients: 40,
        rate: 10.0,
        seconds: 60.0,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{flag} needs a value"));
        match flag.as_str() {
            "--server" => options.server = PathBuf::from(value()?),
            "--clients" => options.clients = value()?.parse().map_err(|e| format!("--clients: {e}"))?,
            "--rate" => options.rate = value()?.parse().map_err(|e| format!("--rate: {e}"))?,
            "--seconds" => options.seconds = value()?.parse().map_err(|e| format!("--seconds: {e}"))?,
            "--help" | "-h" => {
                return Err("usage: loadgen [--server PATH] [--clients 40] [--rate 10] [--seconds 60]".into())
            }
            other => return Err(format!("unknown flag {other} (see --help)")),
        }
    }
    let in_range = |value: f64, high: f64| value > 0.0 && value <= high;
    if options.clients == 0 || !in_range(options.rate, 1000.0) || !in_range(options.seconds, 86_400.0) {
        return Err("--clients, --rate (at most 1000) and --seconds (at most a day) must be positive".into());
    }
    Ok(options)
}

/// Only what the benchmark reads of each state event: the running motion, if any. (`moving` says whether a
/// shaft turns at that instant; between two setpoints every shaft may rest for a moment.)
#[derive(serde::Deserialize)]
struct StateHead {
    motion: Option<String>,
}

/// What one event-stream client saw: when each state arrived and whether a motion ran in it.
#[derive(Default)]
struct ClientLog {
    states: Vec<(Instant, bool)>,
    motion_events: usize,
    error: Option<String>,
}

/// Reads `/api/events` until `until`, logging every state.
fn listen(addr: String, until: Instant, moving_now: Option<Arc<AtomicBool>>) -> ClientLog {
    let mut log = ClientLog::default();
    let mut reader = match http::event_stream(&addr) {
        Ok(reader) => reader,
        Err(error) => {
            log.error = Some(format!("cannot open the stream: {error}"));
            return log;
        }
    };
    let mut line = String::new();
    let mut next_is_state = false;
    while Instant::now() < until {
        line.clear();
        match reader.read_line(&mut line) {
            Ok(0) => {
                log.error = Some("the server closed the stream".into());
                break;
            }
            Ok(_) => {}
            Err(error) => {
                log.error = Some(format!("stream read failed: {error}"));
                break;
            }
        }
        if line.starts_with("event: state") {
            next_is_state = true;
        } else if line.starts_with("event: motion") {
            log.motion_events += 1;
            next_is_state = false;
        } else if let Some(data) = line.strip_prefix("data: ") {
            if next_is_state {
                if let Ok(state) = serde_json::from_str::<StateHead>(data.trim()) {
                    let in_motion = state.motion.is_some();
                    log.states.push((Instant::now(), in_motion));
                    if let Some(flag) = &moving_now {
                        flag.store(in_motion, Ordering::Relaxed);
                    }
                }
            }
            next_is_state = false;
        }
    }
    log
}

/// The fewest states received in any 1 s window that lies inside one stretch of motion, and the mean rate
/// over those stretches; `None` if no stretch of motion lasted a whole second.
fn motion_rate(states: &[(Instant, bool)]) -> Option<(usize, f64)> {
    let window = Duration::from_secs(1);
    let (mut worst, mut total_states, mut total_time) = (usize::MAX, 0usize, 0.0);
    let mut start = 0;
    while start < states.len() {
        if !states[start].1 {
            start += 1;
            continue;
        }
        let mut end = start;
        while end + 1 < states.len() && states[end + 1].1 {
            end += 1;
        }
        let stretch = &states[start..=end];
        let span = stretch[stretch.len() - 1].0 - stretch[0].0;
        if span >= window {
            total_states += stretch.len() - 1;
            total_time += span.as_secs_f64();
            // Two pointers: for each state, how many arrive within the next second (windows wholly inside).
            let mut last = 0;
            for first in 0..stretch.len() {
                if stretch[stretch.len() - 1].0 - stretch[first].0 < window {
                    break;
                }
                while last + 1 < stretch.len() && stretch[last + 1].0 - stretch[first].0 < window {
                    last += 1;
                }
                worst = worst.min(last - first + 1);
            }
        }
        start = end + 1;
    }
    (total_time > 0.0).then(|| (worst, total_states as f64 / total_time))
}

/// A small deterministic generator (xorshift), so every run sends the same commands.
struct Dice(u64);

impl Dice {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn between(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.unit()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Read,
    Move,
    Jog,
    GoTo,
    Stop,
}

/// The command at position `i` of the schedule: a cycle of 20 (2 s at 10/s) with three moves, two jogs, a
/// go-to, an emergency stop and reads in between.
fn command(i: usize, dice: &mut Dice) -> (Kind, &'static str, String, String) {
    match i % 20 {
        0 | 6 | 10 => {
            let target = [dice.between(1.1, 1.9), dice.between(1.1, 1.9), dice.between(0.7, 1.2)];
            let body = format!(r#"{{"target":[{:.3},{:.3},{:.3}]}}"#, target[0], target[1], target[2]);
            (Kind::Move, "POST", "/api/move".into(), body)
        }
        2 | 12 => {
            let axis = ["x", "y", "z"][(i / 20) % 3];
            let delta = if dice.unit() < 0.5 { -0.05 } else { 0.05 };
            (
                Kind::Jog,
                "POST",
                "/api/jog".into(),
                format!(r#"{{"axis":"{axis}","delta":{delta}}}"#),
            )
        }
        4 => (
            Kind::GoTo,
            "POST",
            "/api/positions/go".into(),
            format!(r#"{{"name":"{SAVED_NAME}"}}"#),
        ),
        15 => (Kind::Stop, "POST", "/api/stop".into(), String::new()),
        n => {
            let path = ["/api/state", "/api/robot", "/api/positions", "/api/programs"][n % 4];
            (Kind::Read, "GET", path.into(), String::new())
        }
    }
}

struct Done {
    kind: Kind,
    path: String,
    /// When it was sent, from the start of the load.
    at: Duration,
    latency: Duration,
    status: Option<u16>,
    /// For a stop: whether the robot was moving when it was sent (as the first client last saw it).
    during_motion: bool,
}

fn timed(addr: &str, method: &str, path: &str, body: &str) -> (Duration, Result<Answer, std::io::Error>) {
    let sent = Instant::now();
    let answer = http::request(addr, method, path, body);
    (sent.elapsed(), answer)
}

/// Waits until the state says nothing moves and no motion runs.
fn wait_idle(addr: &str, limit: Duration) -> Result<(), String> {
    let deadline = Instant::now() + limit;
    while Instant::now() < deadline {
        if let Ok(answer) = http::request(addr, "GET", "/api/state", "") {
            let state: serde_json::Value = serde_json::from_slice(&answer.body).unwrap_or_default();
            if state["moving"] == false && state["motion"].is_null() {
                return Ok(());
            }
        }
        thread::sleep(Duration::from_millis(20));
    }
    Err(format!("the robot still moves after {limit:?}"))
}

/// Emergency stops on a quiet server: a move starts, 300 ms later the stop is timed.
fn quiet_stops(addr: &str) -> Result<Sample, String> {
    let mut latencies = Vec::new();
    for i in 0..QUIET_STOPS {
        let target = if i % 2 == 0 { "[1.8,1.3,0.9]" } else { "[1.5,1.5,1.0]" };
        let answer = http::request(addr, "POST", "/api/move", &format!(r#"{{"target":{target}}}"#))
            .map_err(|e| format!("move: {e}"))?;
        if answer.status != 200 {
            return Err(format!(
                "the quiet move was refused: {} {}",
                answer.status,
                answer.text()
            ));
        }
        thread::sleep(Duration::from_millis(300));
        let (latency, answer) = timed(addr, "POST", "/api/stop", "");
        let answer = answer.map_err(|e| format!("stop: {e}"))?;
        if answer.status != 200 || !answer.text().contains("\"failures\":[]") {
            return Err(format!("the stop failed: {} {}", answer.status, answer.text()));
        }
        latencies.push(latency);
        wait_idle(addr, Duration::from_secs(5))?;
    }
    Ok(Sample::new(latencies))
}

fn goal(ok: bool) -> &'static str {
    if ok {
        "✓"
    } else {
        "✗"
    }
}

fn run(options: &Options) -> Result<(), String> {
    println!(
        "loadgen: {} clients on /api/events, {} commands/s for {} s",
        options.clients, options.rate, options.seconds
    );
    println!("server: {}", options.server.display());
    println!("load average before (1, 5, 15 min): {}", load_average());
    let server = Server::start(&options.server, "load", &[])?;
    let addr = server.addr.clone();
    let at_start = server.memory();

    let quiet = quiet_stops(&addr)?;
    let saved = http::request(
        &addr,
        "POST",
        "/api/positions/save",
        &format!(r#"{{"name":"{SAVED_NAME}"}}"#),
    )
    .map_err(|e| format!("save: {e}"))?;
    if saved.status != 200 {
        return Err(format!("cannot save the position: {}", saved.text()));
    }

    let start = Instant::now() + Duration::from_millis(500);
    let until = start + Duration::from_secs_f64(options.seconds);
    let moving_now = Arc::new(AtomicBool::new(false));
    let listeners: Vec<_> = (0..options.clients)
        .map(|i| {
            let (addr, flag) = (addr.clone(), (i == 0).then(|| moving_now.clone()));
            thread::spawn(move || listen(addr, until, flag))
        })
        .collect();

    // Resident memory, sampled every 250 ms while the load runs.
    let most_rss = Arc::new(AtomicU64::new(0));
    let sampler = {
        let (most_rss, pid) = (most_rss.clone(), server.pid());
        thread::spawn(move || {
            while Instant::now() < until {
                let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
                if let Some(kb) = status
                    .lines()
                    .find_map(|l| l.strip_prefix("VmRSS:"))
                    .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
                {
                    most_rss.fetch_max(kb * 1024, Ordering::Relaxed);
                }
                thread::sleep(Duration::from_millis(250));
            }
        })
    };

    let done = Arc::new(Mutex::new(Vec::new()));
    let count = (options.rate * options.seconds).round() as usize;
    let mut dice = Dice(0x9E37_79B9_7F4A_7C15);
    let mut senders = Vec::with_capacity(count);
    for i in 0..count {
        let due = start + Duration::from_secs_f64(i as f64 / options.rate);
        if let Some(wait) = due.checked_duration_since(Instant::now()) {
            thread::sleep(wait);
        }
        let (kind, method, path, body) = command(i, &mut dice);
        let (addr, done, during_motion) = (addr.clone(), done.clone(), moving_now.load(Ordering::Relaxed));
        senders.push(thread::spawn(move || {
            let at = start.elapsed();
            let (latency, answer) = timed(&addr, method, &path, &body);
            let status = answer.ok().map(|a| a.status);
            if let Ok(mut done) = done.lock() {
                done.push(Done {
                    kind,
                    path,
                    at,
                    latency,
                    status,
                    during_motion,
                });
            }
        }));
    }
    for sender in senders {
        let _ = sender.join();
    }
    let logs: Vec<ClientLog> = listeners.into_iter().filter_map(|l| l.join().ok()).collect();
    let _ = sampler.join();
    let at_end = server.memory();
    let load_after = load_average();
    let done = std::mem::take(&mut *done.lock().map_err(|_| "a command thread panicked")?);

    println!();
    println!("## Event stream ({} clients)", logs.len());
    let broken = logs.iter().filter(|l| l.error.is_some()).count();
    let rates: Vec<(usize, f64)> = logs.iter().filter_map(|l| motion_rate(&l.states)).collect();
    let worst_window = rates.iter().map(|r| r.0).min();
    let slowest_mean = rates.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let states: usize = logs.iter().map(|l| l.states.len()).sum();
    println!(
        "states received: {states} ({:.1}/s per client over the run); streams broken: {broken}",
        states as f64 / logs.len().max(1) as f64 / options.seconds
    );
    if let Some(error) = logs.iter().find_map(|l| l.error.as_ref()) {
        println!("first stream error: {error}");
    }
    match worst_window {
        Some(worst) => println!(
            "during motion: slowest client's mean {slowest_mean:.1} states/s; fewest in any 1 s of motion, any \
             client: {worst} (goal ≥ {GOAL_STATES_PER_S}) {}; clients with a whole second of motion: {}/{}",
            goal(worst as f64 >= GOAL_STATES_PER_S),
            rates.len(),
            logs.len()
        ),
        None => println!("during motion: no stretch of motion lasted a whole second ✗"),
    }

    println!();
    println!("## Commands ({} sent at {}/s)", done.len(), options.rate);
    let failed = done.iter().filter(|d| d.status.is_none()).count();
    let commands = Sample::new(done.iter().filter(|d| d.kind != Kind::Stop).map(|d| d.latency));
    println!(
        "all but stops: {} (goal p99 ≤ {GOAL_COMMAND_P99_MS} ms) {}; no answer: {failed}",
        commands.summary(),
        goal(commands.quantile(0.99) <= GOAL_COMMAND_P99_MS && failed == 0)
    );
    let mut slowest: Vec<&Done> = done.iter().collect();
    slowest.sort_by_key(|d| std::cmp::Reverse(d.latency));
    let slowest: Vec<String> = slowest
        .iter()
        .take(3)
        .map(|d| {
            format!(
                "{} at {:.1} s: {:.2} ms",
                d.path,
                d.at.as_secs_f64(),
                d.latency.as_secs_f64() * 1e3
            )
        })
        .collect();
    println!("  slowest: {}", slowest.join("; "));
    for kind in [Kind::Read, Kind::Move, Kind::Jog, Kind::GoTo] {
        let of_kind: Vec<&Done> = done.iter().filter(|d| d.kind == kind).collect();
        let mut statuses: Vec<u16> = of_kind.iter().filter_map(|d| d.status).collect();
        statuses.sort_unstable();
        statuses.dedup();
        let tally: Vec<String> = statuses
            .iter()
            .map(|s| format!("{s} × {}", of_kind.iter().filter(|d| d.status == Some(*s)).count()))
            .collect();
        println!(
            "  {kind:?}: {} [{}]",
            Sample::new(of_kind.iter().map(|d| d.latency)).summary(),
            tally.join(", ")
        );
    }

    println!();
    println!("## Emergency stop (request sent → answer read; the server answers once every drive took the stop)");
    let stops: Vec<&Done> = done.iter().filter(|d| d.kind == Kind::Stop).collect();
    let loaded = Sample::new(stops.iter().map(|d| d.latency));
    let in_motion = stops.iter().filter(|d| d.during_motion).count();
    let stops_ok = stops.iter().all(|d| d.status == Some(200));
    println!(
        "quiet (no clients, one move running): {} (goal ≤ {GOAL_STOP_MS} ms) {}",
        quiet.summary(),
        goal(quiet.max() <= GOAL_STOP_MS)
    );
    println!(
        "under load: {} (goal ≤ {GOAL_STOP_MS} ms) {}; {in_motion} of them during motion; all answered 200: {stops_ok}",
        loaded.summary(),
        goal(loaded.max() <= GOAL_STOP_MS && stops_ok)
    );

    println!();
    println!("## Server memory (/proc/{}/status)", server.pid());
    let most = most_rss.load(Ordering::Relaxed).max(at_end.rss);
    let mib = |bytes: u64| bytes as f64 / (1024.0 * 1024.0);
    println!(
        "VmRSS at start {:.1} MiB, most while loaded {:.1} MiB, at end {:.1} MiB; VmHWM (peak) {:.1} MiB (goal ≤ {} MiB) {}",
        mib(at_start.rss),
        mib(most),
        mib(at_end.rss),
        mib(at_end.peak),
        GOAL_RSS_BYTES / (1024 * 1024),
        goal(at_end.peak <= GOAL_RSS_BYTES)
    );
    println!();
    println!("load average after (1, 5, 15 min): {load_after}");
    Ok(())
}

fn main() -> std::process::ExitCode {
    match options().and_then(|options| run(&options)) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("loadgen: {error}");
            std::process::ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_motion_rate_counts_only_whole_seconds_of_motion() {
        let t0 = Instant::now();
        let at = |ms: u64, moving: bool| (t0 + Duration::from_millis(ms), moving);
        // 50 Hz for 2 s of motion, then idle at 2 Hz.
        let mut states: Vec<_> = (0..=100).map(|i| at(i * 20, true)).collect();
        states.extend((0..4).map(|i| at(2500 + i * 500, false)));
        let (worst, mean) = motion_rate(&states).unwrap();
        assert_eq!(worst, 50);
        assert!((mean - 50.0).abs() < 1e-9, "{mean}");
        // A gap of 200 ms inside the motion shows in the worst second.
        states.retain(|(t, _)| !(*t > t0 + Duration::from_millis(1000) && *t < t0 + Duration::from_millis(1200)));
        assert!(motion_rate(&states).unwrap().0 < 50);
        // Half a second of motion counts for nothing.
        assert!(motion_rate(&states[..25]).is_none());
    }
}
