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

fn fingerprint() -> Vec<f64> {
    let mut out = Vec::new();
    let mut rng = Lcg(0x9e37_79b9_7f4a_7c15);
    for coils in [square(), tilted()] {
        let design = SuspendedDesign::new(SuspendedConfig::with_coils(coils.to_vec())).unwrap();
        let (mut sum_l, mut sum_steps, mut sum_fk, mut sum_t) = (0.0, 0i64, 0.0, 0.0);
        for _ in 0..200 {
            let p = vec3(0.2 + 2.6 * rng.next(), 0.2 + 2.6 * rng.next(), 0.2 + 1.4 * rng.next());
            let l = design.inverse(&p).unwrap();
            sum_l += l.iter().sum::<f64>();
            sum_steps += design.motor_orders(&l).unwrap().iter().sum::<i64>();
            let mut noisy = l;
            for v in noisy.iter_mut() {
                *v += 0.001 * (rng.next() - 0.5);
            }
            let s = design.forward(&noisy).unwrap();
            sum_fk += s.position.sum() + s.residual_mm + s.sigma_min;
            if let Ok(r) = design.statics(&p) {
                sum_t += r.tensions_n.iter().sum::<f64>();
            }
        }
        out.extend([sum_l, sum_steps as f64, sum_fk, sum_t]);
        let mut l = design.inverse(&vec3(2.0, 1.0, 1.0)).unwrap();
        l[3] += 0.01;
        let slack = design.forward_slack_aware(&l).unwrap();
        out.extend(slack.position.iter().copied());
        let t = trilaterate_with_heights(&TetraDistances::from_coils(&coils).to_pairs(), &coils.map(|c| c.z)).unwrap();
        out.push(t.coils.iter().map(|c| c.sum()).sum());
        let plan = LinePlan::new(
            &design,
            &vec3(0.8, 0.7, 1.0),
            &vec3(2.3, 2.1, 1.3),
            &MotionLimits::default(),
        )
        .unwrap();
        let (mut n, mut steps) = (0u64, 0i64);
        for sp in plan {
            let sp = sp.unwrap();
            n += 1;
            steps += sp.motor_steps.iter().sum::<i64>();
        }
        out.extend([n as f64, steps as f64]);
    }
    out
}

/// Fingerprint figures computed natively (x86-64), to be reproduced by every target.
const GOLDEN: &[f64] = &[
    2052.122285288403,
    57239876.0,
    969.1054707903426,
    826.8709736081659,
    2.0,
    1.0,
    1.0000000000000004,
    20.0,
    1063.0,
    259249796.0,
    2056.6942324290303,
    57448884.0,
    987.9414827342699,
    824.1910816230771,
    2.0,
    0.9999999999999996,
    1.0,
    20.099999999999998,
    1063.0,
    261560265.0,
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
