//! The Phidget backend linked against the REAL libphidget22 with no board attached: every coil must say
//! "motor not detected", commands must fail cleanly, nothing may panic. Build and run with
//! `LIBRARY_PATH=<dir> LD_LIBRARY_PATH=<dir> cargo test -p cablebot --features phidget --test phidget_real`
//! (`phidget-double/install-real-libphidget22.sh <dir>` installs the library from the PyPI wheel).
#![cfg(all(feature = "phidget", not(feature = "phidget-double")))]

use cablebot::drive::phidget::{open_all, PhidgetAddress, PhidgetOptions, NOT_DETECTED};
use cablebot::drive::{CoilDrive, DriveErrorKind};
use std::time::{Duration, Instant};

#[test]
fn four_coils_without_boards_report_motor_not_detected() {
    let version = phidget::library_version().expect("the library answers");
    assert!(!version.contains("test double"), "linked against the double: {version}");
    let addresses: Vec<PhidgetAddress> = (0..4).map(|port| PhidgetAddress::vint(700_000, port)).collect();
    let options = PhidgetOptions {
        open_timeout: Duration::from_millis(300),
        ..PhidgetOptions::default()
    };
    let start = Instant::now();
    let drives = open_all(&addresses, options).expect("starts without boards");
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "open took {:?}",
        start.elapsed()
    );
    assert_eq!(drives.len(), 4);
    let runtime = tokio::runtime::Builder::new_current_thread()
        .build()
        .expect("a tokio runtime");
    for drive in &drives {
        let status = drive.status();
        assert!(!status.attached && !status.zeroed && !status.engaged, "{status:?}");
        assert_eq!(status.error.as_deref(), Some(NOT_DETECTED), "{}", drive.address());
        let engaged = runtime.block_on(drive.engage(true));
        assert_eq!(engaged.map_err(|e| e.kind()), Err(DriveErrorKind::NotDetected));
        let moved = runtime.block_on(drive.move_to(100.0));
        assert_eq!(moved.map_err(|e| e.kind()), Err(DriveErrorKind::NotDetected));
    }
    println!("{version}: 4 coils, motor not detected, after {:?}", start.elapsed());
}
