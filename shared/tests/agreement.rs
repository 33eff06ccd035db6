//! The agreement suite: runs natively and as WASM (wasm-bindgen-test in Node), and compares a fingerprint
//! of IK, motor orders, FK, slack-aware FK, statics, trilateration and planning against the same golden
//! figures, so server and browser are known to compute the same answers.
// Test code: helpers outside #[test] functions may unwrap too (clippy.toml only covers tests).
#![allow(clippy::unwrap_used)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use cablebot_shared::layouts::{square, tilted};
use cablebot_shared::planner::{LinePlan, MotionLimits};
use cablebot_shared::*;

/// A deterministic sequence in [0, 1) (xorshift64*), so both targets see the same inputs.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The winch the fingerprint is computed with, written out so that a change of the defaults does not change
/// what both targets must agree on.
fn winch() -> WinchModel {
    WinchModel {
        drum_radius_m: 0.02,
        steps_per_turn: 3200.0,
        home_length_m: 1.0,
        direction: Direction::Normal,
        build_up_m: 0.0,
        wound_at_home_m: 5.0,
        min_length_m: 0.05,
        max_length_m: 3.5,
    }
}

/// Folds every figure into a few numbers without letting errors cancel: whole counts into a polynomial hash
/// (one count off anywhere changes it), real numbers into a sum with a different weight for each.
#[derive(Default)]
struct Fold {
    hash: u64,
    sum: f64,
    k: u64,
}

impl Fold {
    const PRIME: u64 = (1 << 31) - 1;

    fn count(&mut self, v: i64) {
        self.hash = (self.hash * 31 + v.rem_euclid(Self::PRIME as i64) as u64) % Self::PRIME;
    }

    fn real(&mut self, v: f64) {
        // Weights in [1, 2), a different one for every figure (the golden ratio's multiples modulo 1).
        self.k += 1;
        let weight = 1.0 + (self.k as f64 * 0.618_033_988_749_895).fract();
        self.sum += weight * v;
    }
}

fn fingerprint() -> Vec<f64> {
    let mut out = Vec::new();
    let mut rng = Lcg(0x9e37_79b9_7f4a_7c15);
    for coils in [square(), tilted()] {
        let config = SuspendedConfig {
            winches: vec![winch(); 4],
            ..SuspendedConfig::with_coils(coils.to_vec())
        };
        let design = SuspendedDesign::new(config).unwrap();
        let (mut lengths, mut orders, mut fk, mut tensions) =
            (Fold::default(), Fold::default(), Fold::default(), Fold::default());
        for _ in 0..200 {
            let p = vec3(0.2 + 2.6 * rng.next(), 0.2 + 2.6 * rng.next(), 0.2 + 1.4 * rng.next());
            let l = design.inverse(&p).unwrap();
            l.iter().for_each(|&v| lengths.real(v));
            design.motor_orders(&l).unwrap().iter().for_each(|&v| orders.count(v));
            let mut noisy = l;
            for v in noisy.iter_mut() {
                *v += 0.001 * (rng.next() - 0.5);
            }
            let s = design.forward(&noisy).unwrap();
            s.position.iter().for_each(|&v| fk.real(v));
            fk.real(s.residual_mm);
            fk.real(s.sigma_min);
            if let Ok(r) = design.statics(&p) {
                r.tensions_n.iter().for_each(|&v| tensions.real(v));
            }
        }
        out.extend([lengths.sum, orders.hash as f64, fk.sum, tensions.sum]);
        let mut l = design.inverse(&vec3(2.0, 1.0, 1.0)).unwrap();
        l[3] += 0.01;
        let slack = design.forward_slack_aware(&l).unwrap();
        out.extend(slack.position.iter().copied());
        let t = trilaterate_with_heights(&TetraDistances::from_coils(&coils).to_pairs(), &coils.map(|c| c.z)).unwrap();
        let mut layout = Fold::default();
        t.coils.iter().flat_map(|c| c.iter()).for_each(|&v| layout.real(v));
        out.push(layout.sum);
        let plan = LinePlan::new(
            &design,
            &vec3(0.8, 0.7, 1.0),
            &vec3(2.3, 2.1, 1.3),
            &MotionLimits::default(),
        )
        .unwrap();
        let (mut n, mut steps) = (0u64, Fold::default());
        for sp in plan {
            let sp = sp.unwrap();
            n += 1;
            sp.motor_steps.iter().for_each(|&v| steps.count(v));
        }
        out.extend([n as f64, steps.hash as f64]);
    }
    out
}

/// Fingerprint figures computed natively (x86-64), to be reproduced by every target. Per layout: lengths,
/// motor orders (hash), FK, tensions, the slack-aware point, the trilateration, the plan's setpoints and
/// their motor counts (hash).
const GOLDEN: &[f64] = &[
    3074.0696559372786,
    2043284325.0,
    1453.287749585786,
    1245.0635081400264,
    2.0,
    1.0,
    1.0000000000000004,
    32.70509831248425,
    1063.0,
    1730860819.0,
    3082.5899331636638,
    105983977.0,
    1480.5619352999083,
    1238.4457751001225,
    2.0,
    0.9999999999999993,
    0.9999999999999996,
    32.84673909898413,
    1063.0,
    1429881420.0,
];

#[test]
fn native_and_wasm_agree_on_the_fingerprint() {
    let got = fingerprint();
    if GOLDEN.is_empty() {
        panic!("golden figures missing: {got:?}");
    }
    assert_eq!(got.len(), GOLDEN.len());
    for (i, (g, w)) in got.iter().zip(GOLDEN).enumerate() {
        assert!(
            (g - w).abs() <= 1e-9 * w.abs().max(1.0),
            "figure {i}: got {g:?}, golden {w:?}"
        );
    }
}

#[test]
fn hand_checked_pythagoras() {
    // p = (1.5, 1.5, 1.0): l = √(1.5² + 1.5² + 1²) = √5.5 for every cable.
    let l = cable_lengths(&square(), &vec3(1.5, 1.5, 1.0)).unwrap();
    for v in l.iter() {
        assert!((v - 5.5_f64.sqrt()).abs() < 1e-15);
    }
    // The seed's drum pays out 3.5 cm a half turn, 7 cm a turn: ρ = (√5.5 − 1)/0.07·3200 ≈ 61495.2 → 61495 counts.
    assert_eq!(
        motor_orders(&[WinchModel::default(); 4], &l).unwrap().as_slice(),
        &[61495; 4]
    );
}

#[test]
fn refusals_read_the_same() {
    let d = SuspendedDesign::new(SuspendedConfig::default()).unwrap();
    let e = d.check(&vec3(3.0, 3.0, 0.2)).unwrap_err();
    assert_eq!(e.to_string(), "cable A would need 4.61 m, the winch holds 3.50 m");
    let e = d.check(&vec3(f64::NAN, 1.0, 1.0)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the target is not valid: target.x is not a finite number"
    );
    let e = d.check(&vec3(1.5, 3.1, 1.7)).unwrap_err();
    assert!(matches!(e, Refusal::Slack { .. }), "{e}");
}

#[test]
fn configuration_round_trips_through_json() {
    let cfg = SuspendedConfig::default();
    let json = serde_json::to_string(&cfg).unwrap();
    let back: SuspendedConfig = serde_json::from_str(&json).unwrap();
    assert_eq!(back, cfg);
    let r = SuspendedDesign::new(cfg)
        .unwrap()
        .statics(&vec3(1.5, 1.5, 1.0))
        .unwrap();
    let back: StaticsReport = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
    assert!((back.tensions_n[2] - r.tensions_n[2]).abs() < 1e-15);
    assert_eq!(back.least_max_tension_n.is_some(), r.least_max_tension_n.is_some());
    // Out of reach of any equilibrium: still serialisable (no infinities in the report).
    let r = statics(&square(), &vec3(1.5, 1.5, 2.0), &StaticsConfig::default()).unwrap();
    assert!(!r.feasible && r.least_max_tension_n.is_none());
    let back: StaticsReport = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
    assert!(!back.feasible);
    let e = GeometryError::Refused(Refusal::CableTooLong {
        cable: 'C',
        needed_m: 4.12,
        max_m: 3.5,
    });
    let back: GeometryError = serde_json::from_str(&serde_json::to_string(&e).unwrap()).unwrap();
    assert_eq!(back, e);
    assert_eq!(e.to_string(), "cable C would need 4.12 m, the winch holds 3.50 m");
}
