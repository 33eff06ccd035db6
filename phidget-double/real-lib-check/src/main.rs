//! Checks the no-board path of the real libphidget22: version, `open_wait` → Timeout, setter → NotAttached.
//! Exits non-zero when the library does not behave as the double assumes.

use phidget::devices::stepper::Stepper;
use phidget::{Phidget, ReturnCode};
use std::process::ExitCode;
use std::time::{Duration, Instant};

fn main() -> ExitCode {
    let version = match phidget::library_version() {
        Ok(v) => v,
        Err(e) => {
            eprintln!("library_version failed: {e}");
            return ExitCode::FAILURE;
        }
    };
    println!("library: {version}");
    if version.contains("test double") {
        eprintln!("linked against the cablebot double, not the real library");
        return ExitCode::FAILURE;
    }
    let mut s = Stepper::new();
    let start = Instant::now();
    let open = s.open_wait(Duration::from_millis(1000));
    println!("open_wait(1 s): {open:?} after {:?}: {}", start.elapsed(), describe(open));
    let set = s.set_engaged(true);
    println!("set_engaged without a board: {set:?}: {}", describe(set));
    println!("is_open after the timeout: {:?}", s.is_open());
    if open == Err(ReturnCode::Timeout) && set == Err(ReturnCode::NotAttached) {
        println!("OK: the real library behaves as the double does without a board");
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn describe(r: Result<(), ReturnCode>) -> String {
    match r {
        Ok(()) => "ok".into(),
        Err(e) => e.to_string(),
    }
}
