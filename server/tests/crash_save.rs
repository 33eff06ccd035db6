//! The server killed (SIGKILL) 100 times while clients change the configuration as fast as it answers: after
//! every kill the file loads, and every change that was acknowledged to a client is in it.
//!
//! Each round, the kill comes 0 to 120 ms after the first change the server acknowledged. Four clients write
//! at once: two replace a program of their own (its wait holds a counter), one moves
//! coil D's height by a micrometre each time, one saves new positions. Each waits for an answer before its next
//! change, so after a kill the file must hold each client's last acknowledged change, or the one that was on
//! its way (written, but killed before it could answer). `CABLEBOT_KILL_ROUNDS` sets the number of rounds.
// A test that meets unexpected data should panic with it; helpers outside #[test] functions too.
#![allow(clippy::unwrap_used)]

mod common;

use cablebot::config::{Config, ConfigStore};
use common::{temp_config, Server};
use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// What one client knows: the value of its last acknowledged change, and of the one on its way.
#[derive(Debug, Default, Clone, Copy)]
struct Writer {
    acknowledged: Option<u64>,
    in_flight: Option<u64>,
}

impl Writer {
    /// Whether `found` (what the file holds for this client) is the last acknowledged value or the one that
    /// was on its way.
    fn accepts(&self, found: Option<u64>) -> bool {
        found == self.acknowledged || (found.is_some() && found == self.in_flight)
    }
}

/// A program of one step, as the step editor writes it: `wait {value} s`.
fn program_body(name: &str, value: u64) -> String {
    format!(r#"{{"name":"{name}","source":"wait {value} s\n"}}"#)
}

fn program_value(config: &Config, name: &str) -> Option<u64> {
    let program = config.programs.iter().find(|p| p.name == name)?;
    program.source.strip_prefix("wait ")?.strip_suffix(" s\n")?.parse().ok()
}

/// Coil D's height for the counter `value`: 2 m plus `value` micrometres (at most a few mm in this test).
fn coil_height(value: u64) -> f64 {
    2.0 + value as f64 * 1e-6
}

fn coils_body(value: u64) -> String {
    format!(r#"{{"coils":[[0,0,2],[3,0,2],[3,3,2],[0,3,{}]]}}"#, coil_height(value))
}

fn coils_value(config: &Config) -> Option<u64> {
    let z = config.robot.coils.get(3)?.z;
    Some(((z - 2.0) / 1e-6).round() as u64)
}

/// One client: sends the change for each next counter value until the server is gone or `stop` is set.
fn write_until_killed(
    server: &Server,
    counter: &AtomicU64,
    writer: &Mutex<Writer>,
    stop: &AtomicBool,
    path: &str,
    body: impl Fn(u64) -> String,
) {
    while !stop.load(Ordering::SeqCst) {
        let value = counter.fetch_add(1, Ordering::SeqCst);
        writer.lock().unwrap().in_flight = Some(value);
        let Some(status) = server.try_post(path, &body(value)) else {
            return; // The server is gone: the change stays "on its way".
        };
        assert_eq!(status, 200, "{path} {}", body(value));
        let mut known = writer.lock().unwrap();
        known.acknowledged = Some(value);
        known.in_flight = None;
    }
}

#[test]
fn every_acknowledged_change_survives_a_hundred_kills_during_saves() {
    let rounds: usize = std::env::var("CABLEBOT_KILL_ROUNDS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(100);
    let config = temp_config("crash-save");
    let counter = AtomicU64::new(1);
    let writers: [Mutex<Writer>; 3] = Default::default();
    // The first start writes the default file, which already holds the coil writer's value (no programs).
    writers[2].lock().unwrap().acknowledged = coils_value(&Config::default());
    let mut saved_positions: BTreeSet<String> = BTreeSet::new();
    let mut leftovers = 0;
    // Rounds whose kill landed in the middle of a write: a temporary file left behind, or a change in the
    // file that was never acknowledged.
    let mut mid_write = 0;
    let started = Instant::now();
    // A different moment of the kill each round (a fixed sequence, so runs agree).
    let mut dice: u64 = 0x2545_F491_4F6C_DD1D;
    for round in 0..rounds {
        let server = Server::start_with(&config, 10.0);
        let stop = AtomicBool::new(false);
        let positions = Mutex::new((Vec::<String>::new(), None::<String>));
        let at_start: Vec<Option<u64>> = writers.iter().map(|w| w.lock().unwrap().acknowledged).collect();
        let (server_ref, counter_ref, stop_ref, positions_ref) = (&server, &counter, &stop, &positions);
        std::thread::scope(|scope| {
            for (name, writer) in ["first", "second"].into_iter().zip(&writers) {
                scope.spawn(move || {
                    write_until_killed(
                        server_ref,
                        counter_ref,
                        writer,
                        stop_ref,
                        "/api/programs/save",
                        |value| program_body(name, value),
                    )
                });
            }
            let coils_writer = &writers[2];
            scope.spawn(move || {
                write_until_killed(
                    server_ref,
                    counter_ref,
                    coils_writer,
                    stop_ref,
                    "/api/robot/coils",
                    coils_body,
                )
            });
            scope.spawn(move || {
                for k in 0..5 {
                    if stop_ref.load(Ordering::SeqCst) {
                        return;
                    }
                    let name = format!("round {round} #{k}");
                    positions_ref.lock().unwrap().1 = Some(name.clone());
                    let body = format!(r#"{{"name":"{name}"}}"#);
                    let Some(status) = server_ref.try_post("/api/positions/save", &body) else {
                        return;
                    };
                    assert_eq!(status, 200, "{body}");
                    let mut known = positions_ref.lock().unwrap();
                    known.0.push(name);
                    known.1 = None;
                }
            });
            // The kill comes while the clients write: 0 to 120 ms after the round's first acknowledged change
            // (a write flushed to a busy disk can take a few hundred ms).
            let deadline = Instant::now() + Duration::from_secs(10);
            while writers
                .iter()
                .zip(&at_start)
                .all(|(w, s)| w.lock().unwrap().acknowledged == *s)
                && positions_ref.lock().unwrap().0.is_empty()
                && Instant::now() < deadline
            {
                std::thread::sleep(Duration::from_millis(1));
            }
            dice ^= dice << 13;
            dice ^= dice >> 7;
            dice ^= dice << 17;
            std::thread::sleep(Duration::from_millis(dice % 120));
            server_ref.kill();
            stop_ref.store(true, Ordering::SeqCst);
        });
        drop(server);
        let acknowledged = writers
            .iter()
            .zip(&at_start)
            .any(|(w, s)| w.lock().unwrap().acknowledged != *s)
            || !positions.lock().unwrap().0.is_empty();
        assert!(acknowledged, "round {round}: no change was acknowledged within 10 s");

        let folder = config.parent().unwrap();
        let others = || {
            std::fs::read_dir(folder)
                .unwrap()
                .filter(|entry| entry.as_ref().unwrap().file_name() != "cablebot.toml")
                .count()
        };
        let left = others();
        leftovers += left;
        let mut landed_mid_write = left > 0;
        let loaded = ConfigStore::open(&config)
            .unwrap_or_else(|error| panic!("round {round}: the file does not load after the kill: {error}"))
            .get();
        assert_eq!(
            others(),
            0,
            "round {round}: loading removes what interrupted writes left"
        );
        let found = [
            program_value(&loaded, "first"),
            program_value(&loaded, "second"),
            coils_value(&loaded),
        ];
        for ((what, writer), found) in ["program first", "program second", "coil D"]
            .iter()
            .zip(&writers)
            .zip(found)
        {
            let mut writer = writer.lock().unwrap();
            assert!(
                writer.accepts(found),
                "round {round}: {what} holds {found:?}, {writer:?}"
            );
            landed_mid_write |= found.is_some() && found == writer.in_flight;
            // The change that was on its way is in the file or not; from now on the file's value is the one.
            *writer = Writer {
                acknowledged: found,
                in_flight: None,
            };
        }
        let (acknowledged, in_flight) = positions.into_inner().unwrap();
        landed_mid_write |= in_flight
            .as_ref()
            .is_some_and(|name| loaded.positions.iter().any(|p| &p.name == name));
        mid_write += usize::from(landed_mid_write);
        saved_positions.extend(acknowledged);
        let in_file: BTreeSet<String> = loaded.positions.iter().map(|p| p.name.clone()).collect();
        let lost: Vec<&String> = saved_positions.difference(&in_file).collect();
        assert!(lost.is_empty(), "round {round}: acknowledged positions lost: {lost:?}");
        let extra: Vec<&String> = in_file
            .difference(&saved_positions)
            .filter(|name| Some(*name) != in_flight.as_ref())
            .collect();
        assert!(extra.is_empty(), "round {round}: positions never sent: {extra:?}");
        // The one that was on its way is in the file or not; from now on it counts as saved if it is.
        saved_positions = in_file;
    }
    let changes = counter.load(Ordering::SeqCst) - 1 + saved_positions.len() as u64;
    eprintln!(
        "{rounds} kills in {:.1} s; {changes} changes sent; {} positions kept; {leftovers} temporary files of interrupted writes removed; {mid_write} kills landed mid-write",
        started.elapsed().as_secs_f64(),
        saved_positions.len()
    );
    // Otherwise the test proved nothing about interrupted writes.
    assert!(mid_write > 0, "no kill of {rounds} landed in the middle of a write");
}
