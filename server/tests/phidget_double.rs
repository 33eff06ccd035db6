//! The Phidget backend against the in-repo test double of libphidget22: boards plugged in and pulled out,
//! moves and runs, failsafe and injected failures. Most tests freeze the double's clock and step it, so
//! positions are exact; every wait is bounded.
#![cfg(feature = "phidget-double")]

mod common;

use cablebot::drive::phidget::{
    open_all, PhidgetAddress, PhidgetDrive, PhidgetOptions, FAILSAFE_EXPIRED, NOT_DETECTED,
};
use cablebot::drive::{CoilDrive, DriveErrorKind, DriveEvent, DriveStatus};
use cablebot_phidget_double::{self as double, Address, BoardKind};
use std::future::Future;
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};
use tokio::sync::broadcast;

/// Bound for anything that should happen "soon": never reached when the backend works.
const WAIT: Duration = Duration::from_secs(10);

static SERIAL: Mutex<()> = Mutex::new(());

/// One test at a time (the double's state is global to the process), on a clean double.
fn begin() -> MutexGuard<'static, ()> {
    let guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    double::reset();
    double::wait_idle(WAIT).expect("events of the previous test drain");
    guard
}

fn block_on<F: Future>(future: F) -> F::Output {
    tokio::runtime::Builder::new_current_thread()
        .enable_time()
        .build()
        .expect("a tokio runtime")
        .block_on(future)
}

/// Quick to give up on a missing board, no failsafe (the tests that want one say so), frequent refreshes.
fn options() -> PhidgetOptions {
    PhidgetOptions {
        open_timeout: Duration::from_millis(200),
        failsafe: None,
        poll_period: Duration::from_millis(20),
        ..PhidgetOptions::default()
    }
}

fn usb(serial: i32) -> (PhidgetAddress, Address) {
    (PhidgetAddress::usb(serial), Address::new(serial, 0))
}

fn vint(serial: i32, port: i32) -> (PhidgetAddress, Address) {
    (PhidgetAddress::vint(serial, port), Address::new(serial, port))
}

fn open_one(address: PhidgetAddress, options: PhidgetOptions) -> PhidgetDrive {
    let mut drives = open_all(&[address], options).expect("the worker starts");
    drives.pop().expect("one drive per address")
}

/// Steps the frozen clock by `total` in 50 ms chunks, delivering the events after each.
fn run_for(total: Duration) {
    let chunk = Duration::from_millis(50);
    let mut left = total;
    while !left.is_zero() {
        let step = left.min(chunk);
        double::advance(step);
        double::wait_idle(WAIT).expect("events delivered");
        left -= step;
    }
}

/// Polls the status until `ok` holds (the worker refreshes it every 20 ms).
fn wait_until(drive: &PhidgetDrive, what: &str, ok: impl Fn(&DriveStatus) -> bool) -> DriveStatus {
    let deadline = Instant::now() + WAIT;
    loop {
        let status = drive.status();
        if ok(&status) {
            return status;
        }
        assert!(Instant::now() < deadline, "timed out waiting for {what}: {status:?}");
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// The next event equal to `wanted`, skipping others.
async fn expect_event(events: &mut broadcast::Receiver<DriveEvent>, wanted: DriveEvent) {
    let found = tokio::time::timeout(WAIT, async {
        loop {
            match events.recv().await {
                Ok(event) if event == wanted => return,
                Ok(_) | Err(broadcast::error::RecvError::Lagged(_)) => {}
                Err(broadcast::error::RecvError::Closed) => panic!("event channel closed before {wanted:?}"),
            }
        }
    })
    .await;
    assert!(found.is_ok(), "no {wanted:?} event within {WAIT:?}");
}

fn not_detected(status: &DriveStatus) -> bool {
    !status.attached && !status.zeroed && !status.engaged && status.error.as_deref() == Some(NOT_DETECTED)
}

#[test]
fn a_coil_address_reads_from_the_config_file() {
    let full: PhidgetAddress =
        toml::from_str("serial = 500123\nhub_port = 2\nchannel = 0\nis_hub_port_device = false").expect("valid");
    assert_eq!(full, PhidgetAddress::vint(500123, 2));
    let short: PhidgetAddress = toml::from_str("serial = 42").expect("valid");
    assert_eq!(short, PhidgetAddress::usb(42));
    assert!(
        toml::from_str::<PhidgetAddress>("serail = 42").is_err(),
        "typos are refused"
    );
    assert_eq!(
        PhidgetAddress::vint(7, 1).to_string(),
        "serial 7, hub port 1, channel 0"
    );
}

#[test]
fn a_missing_board_is_not_detected_and_the_others_work() {
    let _g = begin();
    let (present, present_board) = usb(6001);
    let (missing, _) = usb(6002);
    double::plug(present_board, BoardKind::Phidget1063).expect("plug");
    let drives = open_all(&[missing, present], options()).expect("starts without every board");
    assert_eq!(drives[0].address(), missing);
    let status = drives[0].status();
    assert!(not_detected(&status), "{status:?}");
    let status = drives[1].status();
    assert!(
        status.attached && status.error.is_none() && !status.zeroed,
        "{status:?}"
    );
    block_on(async {
        for result in [
            drives[0].engage(true).await,
            drives[0].move_to(100.0).await,
            drives[0].stop().await,
        ] {
            assert_eq!(result.map_err(|e| e.kind()), Err(DriveErrorKind::NotDetected));
        }
        drives[1].engage(true).await.expect("the present board engages");
    });
    assert!(drives[1].status().engaged);
    assert!(not_detected(&drives[0].status()));
}

#[test]
fn a_board_plugged_in_later_attaches_not_zeroed() {
    let _g = begin();
    let (address, board) = vint(6101, 3);
    let drive = open_one(address, options());
    assert!(not_detected(&drive.status()));
    let mut events = drive.subscribe();
    double::plug(board, BoardKind::Stc1005).expect("plug");
    block_on(expect_event(&mut events, DriveEvent::Attached));
    let status = drive.status();
    assert!(status.attached && !status.zeroed && !status.engaged, "{status:?}");
    assert_eq!(status.error, None);
    block_on(drive.engage(true)).expect("engages once attached");
    assert!(drive.status().engaged);
}

#[test]
fn zero_then_move_to_reaches_the_target_and_stops() {
    let _g = begin();
    let (address, board) = usb(6201);
    double::plug(board, BoardKind::Phidget1063).expect("plug");
    let drive = open_one(address, options());
    double::set_time_scale(0.0);
    let mut events = drive.subscribe();
    block_on(async {
        drive.zero(1000.0).await.expect("zero");
        let status = drive.status();
        assert!(status.zeroed && status.position == 1000.0, "{status:?}");
        drive.engage(true).await.expect("engage");
        drive.set_motion_limits(8000.0, 20000.0).await.expect("limits");
        drive.move_to(9000.0).await.expect("move");
        assert!(drive.status().moving);
        run_for(Duration::from_secs(3));
        expect_event(&mut events, DriveEvent::Stopped).await;
    });
    let status = wait_until(&drive, "the end of the move", |s| !s.moving && s.position == 9000.0);
    assert!(status.engaged && status.zeroed && status.velocity == 0.0, "{status:?}");
    assert_eq!(double::true_position(board), Ok(8000.0), "the shaft turned 8000 counts");
}

#[test]
fn run_mode_turns_both_ways_and_stops() {
    let _g = begin();
    let (address, board) = vint(6301, 0);
    double::plug(board, BoardKind::Stc1005).expect("plug");
    let drive = open_one(address, options());
    double::set_time_scale(0.0);
    let mut events = drive.subscribe();
    block_on(async {
        drive.zero(0.0).await.expect("zero");
        drive.engage(true).await.expect("engage");
        drive.set_motion_limits(10000.0, 50000.0).await.expect("limits");

        drive.run(5000.0).await.expect("wind");
        run_for(Duration::from_secs(1));
        let status = wait_until(&drive, "winding", |s| s.position > 3000.0 && s.velocity == 5000.0);
        assert!(status.moving, "{status:?}");
        drive.stop().await.expect("stop");
        run_for(Duration::from_secs(1));
        expect_event(&mut events, DriveEvent::Stopped).await;
        let wound = wait_until(&drive, "a halt", |s| !s.moving && s.velocity == 0.0).position;
        assert!(wound > 3000.0, "{wound}");

        drive.run(-5000.0).await.expect("unwind");
        run_for(Duration::from_secs(1));
        wait_until(&drive, "unwinding", |s| {
            s.position < wound - 3000.0 && s.velocity == -5000.0
        });
        drive.stop().await.expect("stop");
        run_for(Duration::from_secs(1));
        expect_event(&mut events, DriveEvent::Stopped).await;
        wait_until(&drive, "a halt", |s| !s.moving && s.velocity == 0.0);

        // Back to step mode at the speed asked before running.
        drive.move_to(-2000.0).await.expect("move after running");
        run_for(Duration::from_secs(2));
        expect_event(&mut events, DriveEvent::Stopped).await;
    });
    wait_until(&drive, "the move's end", |s| !s.moving && s.position == -2000.0);
    assert_eq!(double::true_position(board), Ok(-2000.0));
}

#[test]
fn unplugging_mid_move_turns_red_and_replugging_is_not_zeroed() {
    let _g = begin();
    let (address, board) = vint(6401, 1);
    double::plug(board, BoardKind::Stc1005).expect("plug");
    let drive = open_one(address, options());
    double::set_time_scale(0.0);
    let mut events = drive.subscribe();
    block_on(async {
        drive.zero(500.0).await.expect("zero");
        drive.engage(true).await.expect("engage");
        drive.move_to(50000.0).await.expect("move");
        run_for(Duration::from_millis(500));
        double::unplug(board).expect("unplug");
        double::wait_idle(WAIT).expect("events delivered");
        expect_event(&mut events, DriveEvent::Detached).await;
        let status = drive.status();
        assert!(not_detected(&status) && !status.moving, "{status:?}");
        for result in [
            drive.engage(true).await,
            drive.move_to(0.0).await,
            drive.zero(0.0).await,
        ] {
            assert_eq!(result.map_err(|e| e.kind()), Err(DriveErrorKind::NotDetected));
        }
        let shaft = double::true_position(board).expect("the board is known");
        assert!(shaft > 0.0 && shaft < 49500.0, "stopped part-way: {shaft}");

        double::plug(board, BoardKind::Stc1005).expect("plug again");
        expect_event(&mut events, DriveEvent::Attached).await;
        let status = drive.status();
        assert!(status.attached && !status.zeroed && !status.engaged, "{status:?}");
        assert_eq!(status.error, None);
        assert_eq!(status.position, 0.0, "the STC count restarts at 0");
        drive.engage(true).await.expect("engages again");
        drive.zero(500.0).await.expect("zeroed again");
    });
    assert!(drive.status().zeroed);
}

#[test]
fn an_expired_failsafe_turns_red_until_engaged_again() {
    let _g = begin();
    let (address, board) = vint(6501, 2);
    double::plug(board, BoardKind::Stc1005).expect("plug");
    // A worker that never feeds the failsafe: as if the server hung.
    let starved = PhidgetOptions {
        failsafe: Some(Duration::from_millis(500)),
        failsafe_reset_period: Duration::from_secs(3600),
        ..options()
    };
    let drive = open_one(address, starved);
    double::set_time_scale(0.0);
    let mut events = drive.subscribe();
    block_on(async {
        drive.zero(0.0).await.expect("zero");
        drive.engage(true).await.expect("engage");
        drive.move_to(100000.0).await.expect("move");
        run_for(Duration::from_millis(400));
        assert_eq!(drive.status().error, None, "not expired yet");
        run_for(Duration::from_millis(300));
        expect_event(&mut events, DriveEvent::Error(FAILSAFE_EXPIRED.to_string())).await;
        let status = drive.status();
        assert!(status.attached && !status.engaged && !status.moving, "{status:?}");
        assert_eq!(status.error.as_deref(), Some(FAILSAFE_EXPIRED));
        assert_eq!(
            drive.move_to(0.0).await.map_err(|e| e.kind()),
            Err(DriveErrorKind::Failsafe)
        );
        let shaft = double::true_position(board).expect("known");
        run_for(Duration::from_millis(500));
        assert_eq!(double::true_position(board), Ok(shaft), "released");
        drive.engage(false).await.expect("releasing a released motor is fine");

        drive.engage(true).await.expect("engaging again reopens the channel");
        let status = drive.status();
        assert!(status.attached && status.engaged && !status.zeroed, "{status:?}");
        assert_eq!(status.error, None);
        drive.move_to(100.0).await.expect("commands work again");
    });
}

#[test]
fn the_worker_feeds_the_failsafe() {
    let _g = begin();
    let (address, board) = vint(6601, 0);
    double::plug(board, BoardKind::Stc1005).expect("plug");
    let fed = PhidgetOptions {
        failsafe: Some(Duration::from_millis(500)),
        failsafe_reset_period: Duration::from_millis(100),
        ..options()
    };
    let drive = open_one(address, fed);
    let mut events = drive.subscribe();
    block_on(drive.engage(true)).expect("engage");
    // Real time (scale 1): three failsafe periods, fed every 100 ms.
    std::thread::sleep(Duration::from_millis(1500));
    double::wait_idle(WAIT).expect("events delivered");
    let status = drive.status();
    assert!(status.engaged && status.error.is_none(), "{status:?}");
    // Every event delivered so far, not only the first: none is an error.
    let mut seen = Vec::new();
    loop {
        match events.try_recv() {
            Ok(event) => seen.push(event),
            Err(broadcast::error::TryRecvError::Lagged(_)) => continue,
            Err(_) => break,
        }
    }
    assert!(
        !seen.iter().any(|event| matches!(event, DriveEvent::Error(_))),
        "an error event: {seen:?}"
    );
}

#[test]
fn library_failures_map_to_drive_errors() {
    let _g = begin();
    let (address, board) = vint(6701, 0);
    double::plug(board, BoardKind::Stc1005).expect("plug");
    let drive = open_one(address, options());
    block_on(async {
        double::fail_next("PhidgetStepper_setTargetPosition", 5).expect("inject IO");
        let error = drive.move_to(100.0).await.expect_err("the injected failure");
        assert_eq!(error.kind(), DriveErrorKind::Communication);
        assert!(error.to_string().contains("IO Issue"), "{error}");
        drive.move_to(100.0).await.expect("only the next call fails");

        double::fail_next("PhidgetStepper_setEngaged", 21).expect("inject InvalidArg");
        let error = drive.engage(true).await.expect_err("the injected failure");
        assert_eq!(error.kind(), DriveErrorKind::Communication);
        assert!(error.to_string().contains("Invalid Argument"), "{error}");

        double::fail_next("PhidgetStepper_setEngaged", 52).expect("inject NotAttached");
        assert_eq!(
            drive.engage(true).await.map_err(|e| e.kind()),
            Err(DriveErrorKind::NotDetected)
        );
        double::fail_next("PhidgetStepper_setEngaged", 3).expect("inject Timeout");
        assert_eq!(
            drive.engage(true).await.map_err(|e| e.kind()),
            Err(DriveErrorKind::NotDetected)
        );
        double::fail_next("PhidgetStepper_setEngaged", 59).expect("inject Failsafe");
        assert_eq!(
            drive.engage(true).await.map_err(|e| e.kind()),
            Err(DriveErrorKind::Failsafe)
        );
        drive.engage(true).await.expect("works again");
    });
    assert!(drive.status().engaged);
}

#[test]
fn a_failed_open_is_retried_in_the_background() {
    let _g = begin();
    let (address, board) = usb(6801);
    // The timed-out open_wait closes the channel; the first background open fails too.
    double::fail_next("Phidget_open", 7).expect("inject Access");
    let retrying = PhidgetOptions {
        retry_period: Duration::from_millis(100),
        ..options()
    };
    let drive = open_one(address, retrying);
    assert!(not_detected(&drive.status()));
    let mut events = drive.subscribe();
    double::plug(board, BoardKind::Phidget1063).expect("plug");
    block_on(expect_event(&mut events, DriveEvent::Attached));
    let status = drive.status();
    assert!(
        status.attached && !status.zeroed && status.error.is_none(),
        "{status:?}"
    );
}

/// The whole server with `--backend phidget`, in its own process (its own copy of the double): boards are
/// plugged in by `CABLEBOT_DOUBLE_BOARDS` before the channels open.
#[test]
fn the_server_runs_on_phidget_boards_and_keeps_serving_without_one_of_them() {
    let config = common::temp_config("phidget-server");
    let mut text = String::from("[phidget]\nopen_timeout_ms = 200\n");
    for port in 0..4 {
        text.push_str(&format!("[[phidget.coils]]\nserial = 610000\nhub_port = {port}\n"));
    }
    std::fs::write(&config, text).expect("config written");
    let started = Instant::now();
    let server = common::Server::start_args(
        &config,
        &["--backend", "phidget"],
        &[(
            "CABLEBOT_DOUBLE_BOARDS",
            "610000/0/stc1005,610000/1/stc1005,610000/2/stc1005",
        )],
    );
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "started in {:?}",
        started.elapsed()
    );
    let state = server.state();
    let coils = state["coils"].as_array().expect("coils");
    assert_eq!(coils.len(), 4, "{state}");
    for coil in &coils[..3] {
        assert_eq!(coil["status"], "not_zeroed", "every attach resets the zero: {coil}");
    }
    assert_eq!(coils[3]["status"], "error", "{state}");
    assert_eq!(coils[3]["message"], NOT_DETECTED, "{state}");
    assert!(state["position"].is_null(), "{state}");

    // Refusals name the coil; zeroing a plugged coil works; the simulator's hooks are not there.
    let moved = server.post("/api/move", r#"{"target":[1.4,1.4,1.0]}"#);
    assert_eq!(
        (moved.status, moved.json()["field"].as_str()),
        (409, Some("A")),
        "{}",
        moved.text()
    );
    let step = server.post("/api/coil/step", r#"{"coil":"D","turns":0.5}"#);
    assert_eq!(step.status, 409, "{}", step.text());
    assert!(
        step.json()["reason"]
            .as_str()
            .unwrap_or_default()
            .contains(NOT_DETECTED),
        "{}",
        step.text()
    );
    assert_eq!(server.post("/api/coil/zero", r#"{"coil":"A"}"#).status, 200);
    let deadline = Instant::now() + WAIT;
    while server.state()["coils"][0]["status"] != "zeroed" {
        assert!(Instant::now() < deadline, "A never zeroed: {}", server.state());
        std::thread::sleep(Duration::from_millis(20));
    }
    let sim = server.post("/api/sim/fault", r#"{"coil":"A","fault":"detach"}"#);
    assert_eq!(sim.status, 404, "{}", sim.text());
    assert!(
        sim.json()["reason"]
            .as_str()
            .unwrap_or_default()
            .contains("--backend sim"),
        "{}",
        sim.text()
    );

    assert_eq!(server.get("/api/robot").status, 200, "still serving");
    assert_eq!(server.state()["coils"][3]["status"], "error");
    assert!(server.terminate().success(), "SIGTERM ends the server cleanly");
}

/// After a restart on real boards every coil has lost its zero; the last lengths of the file bring them back.
#[test]
fn a_server_restarted_on_phidget_boards_restores_the_last_lengths() {
    let config = common::temp_config("phidget-restore");
    let mut text = String::from("last_lengths = [2.4, 2.3, 2.35, 2.3]\n[phidget]\nopen_timeout_ms = 200\n");
    for port in 0..4 {
        text.push_str(&format!("[[phidget.coils]]\nserial = 620000\nhub_port = {port}\n"));
    }
    std::fs::write(&config, text).expect("config written");
    let boards = (0..4)
        .map(|port| format!("620000/{port}/stc1005"))
        .collect::<Vec<_>>()
        .join(",");
    let server = common::Server::start_args(
        &config,
        &["--backend", "phidget"],
        &[("CABLEBOT_DOUBLE_BOARDS", &boards)],
    );
    let state = server.state();
    assert_eq!(state["restorable"], serde_json::json!([2.4, 2.3, 2.35, 2.3]), "{state}");
    let restored = server.post("/api/coil/restore", "{}");
    assert_eq!(restored.status, 200, "{}", restored.text());
    assert_eq!(restored.json()["restored"], serde_json::json!(["A", "B", "C", "D"]));
    let deadline = Instant::now() + WAIT;
    let state = loop {
        let state = server.state();
        if state["coils"]
            .as_array()
            .is_some_and(|c| c.iter().all(|c| c["status"] == "zeroed"))
        {
            break state;
        }
        assert!(Instant::now() < deadline, "not zeroed: {state}");
        std::thread::sleep(Duration::from_millis(20));
    };
    for (coil, expected) in state["coils"]
        .as_array()
        .expect("coils")
        .iter()
        .zip([2.4, 2.3, 2.35, 2.3])
    {
        let length = coil["length"].as_f64().expect("a length");
        // The board counts whole 1/16 steps: within one count (≈ 0.04 mm on a 2 cm drum).
        assert!((length - expected).abs() < 1e-4, "{coil}");
    }
    assert!(state["position"].is_array() && state["restorable"].is_null(), "{state}");
}
