//! Timing of IK and FK, the same code natively and as WASM in Node (ignored by default: it measures,
//! it does not check). Commands and figures: docs/PERFORMANCE.md (## Geometry).
// Test code: helpers outside #[test] functions may unwrap too (clippy.toml only covers tests).
#![allow(clippy::unwrap_used)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use std::hint::black_box;

use cablebot_shared::layouts::square;
use cablebot_shared::*;

#[cfg(not(target_arch = "wasm32"))]
fn now_ms() -> f64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
}

#[cfg(target_arch = "wasm32")]
fn now_ms() -> f64 {
    js_sys::Date::now()
}

#[cfg(not(target_arch = "wasm32"))]
fn report(line: &str) {
    println!("{line}");
}

#[cfg(target_arch = "wasm32")]
fn report(line: &str) {
    wasm_bindgen_test::console_log!("{}", line);
}

/// Nanoseconds per call of `f`, over at least 300 ms.
fn time(name: &str, mut f: impl FnMut() -> f64) {
    let mut sink = 0.0;
    let mut n = 1000u64;
    loop {
        let t0 = now_ms();
        for _ in 0..n {
            sink += f();
        }
        let dt = now_ms() - t0;
        if dt > 300.0 {
            report(&format!(
                "timing {name}: {:.1} ns/call ({n} calls, checksum {sink:.3})",
                dt * 1e6 / n as f64
            ));
            return;
        }
        n *= 4;
    }
}

#[test]
#[ignore = "measurement; run with --include-ignored in release mode"]
fn ik_and_fk_timing() {
    let coils = square();
    let solver = ForwardSolver::new(&coils).unwrap();
    let p = vec3(1.2, 1.7, 0.9);
    time("ik 4 lengths", || {
        cable_lengths(black_box(&coils), black_box(&p)).map_or(0.0, |l| l[0])
    });
    let l = cable_lengths(&coils, &p).unwrap();
    time("fk exact", || solver.solve(black_box(&l)).map_or(0.0, |s| s.position.x));
    let mut noisy = l;
    for (v, e) in noisy.iter_mut().zip([0.0004, -0.0003, 0.0005, -0.0002]) {
        *v += e;
    }
    time("fk 0.5 mm noise", || {
        solver.solve(black_box(&noisy)).map_or(0.0, |s| s.position.x)
    });
    let cfg = StaticsConfig::default();
    time("statics 4 cables", || {
        statics(black_box(&coils), black_box(&p), &cfg).map_or(0.0, |r| r.tensions_n[0])
    });
}
