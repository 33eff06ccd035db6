//! Property tests on the two reference layouts (SQUARE, coplanar at 2 m; TILTED, 1.90/2.05/2.20/1.95 m).
//! Native only: proptest does not build for wasm32 (the agreement suite runs there).
#![cfg(not(target_arch = "wasm32"))]
// Test code: helpers outside #[test] functions may unwrap too (clippy.toml only covers tests).
#![allow(clippy::unwrap_used)]

use cablebot_shared::fk::sigma_min_at;
use cablebot_shared::layouts::{square, tilted};
use cablebot_shared::pairs::pair_index;
use cablebot_shared::planner::{LinePlan, MotionLimits};
use cablebot_shared::*;
use proptest::prelude::*;

fn design(coils: [Vec3; 4]) -> SuspendedDesign {
    SuspendedDesign::new(SuspendedConfig::with_coils(coils.to_vec())).unwrap()
}

fn layout() -> impl Strategy<Value = [Vec3; 4]> {
    prop_oneof![Just(square()), Just(tilted())]
}

/// Points in and around the footprint, from the floor to the coil plane.
fn any_point() -> impl Strategy<Value = Vec3> {
    (-0.2..3.2f64, -0.2..3.2f64, 0.0..2.1f64).prop_map(|(x, y, z)| vec3(x, y, z))
}

/// Points the workspace check accepts.
fn reachable(coils: [Vec3; 4]) -> impl Strategy<Value = Vec3> {
    let d = design(coils);
    any_point().prop_filter("reachable", move |p| d.check(p).is_ok())
}

fn layout_and_point() -> impl Strategy<Value = ([Vec3; 4], Vec3)> {
    layout().prop_flat_map(|c| (Just(c), reachable(c)))
}

/// An f64 from every class: NaN, ±∞, huge, tiny, zero, ordinary.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(1e300),
        Just(f64::MIN_POSITIVE),
        Just(0.0),
        Just(-0.0),
        prop::num::f64::ANY,
        -10.0..10.0f64,
    ]
}

fn wild_point() -> impl Strategy<Value = Vec3> {
    (wild(), wild(), wild()).prop_map(|(x, y, z)| vec3(x, y, z))
}

fn distance_from_line(p: &Vec3, a: &Vec3, b: &Vec3) -> f64 {
    let d = b - a;
    let n = d.norm();
    if n == 0.0 {
        return (p - a).norm();
    }
    (p - a).cross(&d).norm() / n
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn ik_then_fk_round_trips((coils, p) in layout_and_point()) {
        let l = cable_lengths(&coils, &p).unwrap();
        let s = forward_kinematics(&coils, &l).unwrap();
        prop_assert!((s.position - p).norm() <= 1e-9, "{:?} → {:?}", p, s.position);
        prop_assert!(s.residual_mm < 1e-6);
    }

    #[test]
    fn fk_with_half_a_millimetre_of_noise_stays_within_the_conditioning_bound(
        (coils, p) in layout_and_point(),
        noise in prop::array::uniform4(-0.0005..0.0005f64),
    ) {
        let mut l = cable_lengths(&coils, &p).unwrap();
        for (li, e) in l.iter_mut().zip(noise) {
            *li += e;
        }
        let s = forward_kinematics(&coils, &l).unwrap();
        let noise_norm = noise.iter().map(|e| e * e).sum::<f64>().sqrt();
        // First-order: |δp| ≤ |δl|/σ_min; 5 % for second-order terms.
        let bound = 1.05 * noise_norm / sigma_min_at(&coils, &p) + 1e-12;
        prop_assert!((s.position - p).norm() <= bound,
            "error {} > bound {} at {:?}", (s.position - p).norm(), bound, p);
        prop_assert!(s.position_error_bound_m(0.0005) * 1.05 >= (s.position - p).norm());
        prop_assert!(s.iterations <= 10, "{} iterations, noise {:?} p {:?} coils {:?}", s.iterations, noise, p, coils[0]);
    }

    #[test]
    fn slack_aware_position_recovers_a_point_held_by_three_cables(
        (coils, p) in layout_and_point(),
        extra in 0.001..0.05f64,
        which in 0usize..4,
    ) {
        let mut l = cable_lengths(&coils, &p).unwrap();
        l[which] += extra;
        let s = lowest_point_in_balls(&coils, &l).unwrap();
        // Never higher than the true point (p is inside every ball) ...
        prop_assert!(s.position.z <= p.z + 1e-9);
        // ... the named slack cable has spare length, and every taut one is exactly at its length.
        for i in 0..4 {
            let spare = l[i] - (s.position - coils[i]).norm();
            prop_assert!(spare >= -1e-9);
            if !s.slack[i] {
                prop_assert!(spare.abs() < 1e-6);
            }
        }
        prop_assert!(s.slack.iter().any(|&b| b));
    }

    #[test]
    fn statics_is_in_equilibrium_and_within_bounds_when_feasible(
        coils in layout(),
        p in any_point(),
    ) {
        let cfg = StaticsConfig::default();
        prop_assume!(coils.iter().all(|a| a.z - p.z > 0.02));
        let r = statics(&coils, &p, &cfg).unwrap();
        if r.can_be_taut {
            prop_assert!(r.equilibrium_residual_n < 1e-9, "{}", r.equilibrium_residual_n);
        }
        if r.feasible {
            for t in r.tensions_n.iter() {
                prop_assert!(*t >= cfg.min_tension_n - 1e-9 && *t <= cfg.max_tension_n + 1e-9, "{:?}", r.tensions_n);
            }
            let iv = r.interval.unwrap();
            prop_assert!(!iv.is_empty());
            for lam in [iv.lambda_min, iv.lambda_max] {
                for t in iv.at(lam).iter() {
                    prop_assert!(*t >= cfg.min_tension_n - 1e-9 && *t <= cfg.max_tension_n + 1e-9);
                }
            }
        }
        // Coplanar coils: all taut ⇔ the vertical projection lies inside the footprint (away from edges).
        if coils == square() {
            let margin = p.x.min(p.y).min(3.0 - p.x).min(3.0 - p.y);
            if margin > 0.01 { prop_assert!(r.best_min_tension_n.unwrap() > 0.0); }
            if margin < -0.01 { prop_assert!(r.best_min_tension_n.unwrap() < 0.0); }
        }
    }

    #[test]
    fn statics_of_five_to_eight_cables(
        n in 5usize..=8,
        radius in 1.0..2.0f64,
        jitter in prop::collection::vec((-0.2..0.2f64, 1.8..2.2f64), 8),
        p in (1.0..2.0f64, 1.0..2.0f64, 0.3..1.5f64),
    ) {
        let coils: Vec<Vec3> = (0..n).map(|k| {
            let a = (k as f64 + jitter[k].0) * std::f64::consts::TAU / n as f64;
            vec3(1.5 + radius * a.cos(), 1.5 + radius * a.sin(), jitter[k].1)
        }).collect();
        let p = vec3(p.0, p.1, p.2);
        let cfg = StaticsConfig::default();
        let r = statics(&coils, &p, &cfg).unwrap();
        if r.can_be_taut {
            prop_assert!(r.equilibrium_residual_n < 1e-9, "{}", r.equilibrium_residual_n);
        }
        if r.feasible {
            for t in r.tensions_n.iter() {
                prop_assert!(*t >= cfg.min_tension_n - 1e-9 && *t <= cfg.max_tension_n + 1e-9);
            }
        }
        // And FK round-trips for N cables too.
        let l = cable_lengths(&coils, &p).unwrap();
        let s = forward_kinematics(&coils, &l).unwrap();
        prop_assert!((s.position - p).norm() < 1e-9);
    }

    #[test]
    fn trilateration_round_trips(
        offsets in prop::collection::vec((-0.4..0.4f64, -0.4..0.4f64, 1.8..2.3f64), 4),
        noise in prop::array::uniform6(-0.001..0.001f64),
    ) {
        let base = square();
        let c: [Vec3; 4] = std::array::from_fn(|i| {
            vec3(base[i].x + offsets[i].0, base[i].y + offsets[i].1, offsets[i].2)
        });
        let pairs = TetraDistances::from_coils(&c).to_pairs();
        let heights: Vec<f64> = c.iter().map(|p| p.z).collect();
        // With heights: the canonical frame of the true coils comes back exactly.
        let t = trilaterate_with_heights(&pairs, &heights).unwrap();
        let ex = vec3(c[1].x - c[0].x, c[1].y - c[0].y, 0.0).normalize();
        let ey = vec3(-ex.y, ex.x, 0.0);
        for (got, truth) in t.coils.iter().zip(c.iter()) {
            let d = truth - c[0];
            let want = vec3(d.dot(&ex), d.dot(&ey), truth.z);
            prop_assert!((got - want).norm() < 1e-8, "{:?} vs {:?}", got, want);
        }
        // Plain 3-D: the six distances are reproduced, in the stated frame.
        let t = trilaterate(&TetraDistances::from_coils(&c), &TrilaterationOptions::default()).unwrap();
        prop_assert!(t.rms_residual_m < 1e-9);
        prop_assert!(t.coils[1].y == 0.0 && t.coils[2].y > 0.0 && t.coils[3].z >= 0.0);
        // With 1 mm of tape noise and heights: coils within a few mm, residuals below the noise.
        let noisy: Vec<f64> = pairs.iter().zip(noise).map(|(d, e)| d + e).collect();
        let t = trilaterate_with_heights(&noisy, &heights).unwrap();
        for r in &t.residuals {
            prop_assert!(r.residual_m.abs() <= 0.002);
        }
        let fitted = TetraDistances::from_coils(&[t.coils[0], t.coils[1], t.coils[2], t.coils[3]]).to_pairs();
        for (f, d) in fitted.iter().zip(pairs) {
            prop_assert!((f - d).abs() < 0.003);
        }
    }

    #[test]
    fn mds_round_trips_for_many_coils(
        n in 5usize..=8,
        jitter in prop::collection::vec((-0.3..0.3f64, -0.3..0.3f64, 1.7..2.4f64), 8),
    ) {
        let c: Vec<Vec3> = (0..n).map(|k| {
            let a = k as f64 * std::f64::consts::TAU / n as f64;
            vec3(2.0 * a.cos() + jitter[k].0, 2.0 * a.sin() + jitter[k].1, jitter[k].2)
        }).collect();
        let mut d = vec![0.0; n * (n - 1) / 2];
        for i in 0..n {
            for j in i + 1..n {
                d[pair_index(i, j, n)] = (c[i] - c[j]).norm();
            }
        }
        let h: Vec<f64> = c.iter().map(|p| p.z).collect();
        let t = trilaterate_with_heights(&d, &h).unwrap();
        prop_assert!(t.rms_residual_m < 1e-9, "{}", t.rms_residual_m);
        let t = trilaterate_n(&d, &TrilaterationOptions::default()).unwrap();
        prop_assert!(t.rms_residual_m < 1e-7, "{}", t.rms_residual_m);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn planner_stays_in_the_tube_and_within_every_limit(
        coils in layout(),
        ends in (any_point(), any_point()),
    ) {
        let d = design(coils);
        let (p0, p1) = ends;
        prop_assume!(d.check(&p0).is_ok() && d.check(&p1).is_ok());
        let limits = MotionLimits::default();
        let Ok(plan) = LinePlan::new(&d, &p0, &p1, &limits) else {
            // Only a refused point on the way may stop a plan between two accepted ends.
            let e = LinePlan::new(&d, &p0, &p1, &limits).unwrap_err();
            prop_assert!(matches!(e, GeometryError::Refused(_)), "{e}");
            return Ok(());
        };
        let pts: Vec<_> = plan.map(|r| r.unwrap()).collect();
        prop_assert_eq!(pts[0].point, p0);
        prop_assert_eq!(pts.last().unwrap().point, p1);
        let dt = 1.0 / limits.rate_hz;
        let tol = 1.0 + 1e-6;
        for w in pts.windows(2) {
            let h = w[1].t_s - w[0].t_s;
            prop_assert!(h > 0.0 && h <= dt + 1e-12);
            prop_assert!((w[1].point - w[0].point).norm() / h <= limits.max_speed_m_s * tol);
            for i in 0..4 {
                let v = (w[1].lengths_m[i] - w[0].lengths_m[i]).abs() / h;
                prop_assert!(v <= limits.max_cable_speed_m_s * tol, "cable speed {}", v);
            }
            // Lengths move linearly between setpoints: the platform must stay within ε of the line.
            for q in 1..8 {
                let f = q as f64 / 8.0;
                let l: Vec<f64> = (0..4).map(|i| w[0].lengths_m[i] * (1.0 - f) + w[1].lengths_m[i] * f).collect();
                let s = d.forward(&l).unwrap();
                let off = distance_from_line(&s.position, &p0, &p1);
                prop_assert!(off <= limits.line_tolerance_m, "{} m off the line", off);
            }
        }
        for w in pts.windows(3) {
            let (h1, h2) = (w[1].t_s - w[0].t_s, w[2].t_s - w[1].t_s);
            if (h1 - dt).abs() > 1e-12 || (h2 - dt).abs() > 1e-12 {
                continue;
            }
            let acc = (w[2].point - 2.0 * w[1].point + w[0].point).norm() / (dt * dt);
            prop_assert!(acc <= limits.max_accel_m_s2 * tol + 1e-9, "accel {}", acc);
            for i in 0..4 {
                let a = (w[2].lengths_m[i] - 2.0 * w[1].lengths_m[i] + w[0].lengths_m[i]).abs() / (dt * dt);
                prop_assert!(a <= limits.max_cable_accel_m_s2 * tol + 1e-9, "cable accel {}", a);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn wild_input_never_panics(
        p in wild_point(),
        q in wild_point(),
        l in prop::array::uniform4(wild()),
        d6 in prop::array::uniform6(wild()),
        x in wild(),
        coils in prop::array::uniform4(wild_point()),
    ) {
        let good = design(square());
        let winch = WinchModel::default();
        let is_finite3 = |v: &Vec3| v.iter().all(|c| c.is_finite());
        if let Ok(l) = cable_lengths(&square(), &p) { prop_assert!(l.iter().all(|v| v.is_finite())); }
        let _ = motor_orders(&[winch; 4], &l);
        let _ = motor_steps(&[winch; 4], &l);
        let _ = winch.length_to_steps(x);
        let _ = winch.steps_to_length(x);
        let _ = winch.motor_order(x);
        let _ = WinchModel { drum_radius_m: x, build_up_m: x.abs(), ..winch }.validate(0);
        if let Ok(s) = forward_kinematics(&square(), &l) { prop_assert!(is_finite3(&s.position)); }
        if let Ok(s) = forward_kinematics(&coils, &l) { prop_assert!(is_finite3(&s.position)); }
        let _ = lowest_point_in_balls(&square(), &l);
        let _ = lowest_point_in_balls(&coils, &[1.0, 2.0, 3.0, 4.0]);
        let t = TetraDistances { ab: d6[0], ac: d6[1], ad: d6[2], bc: d6[3], bd: d6[4], cd: d6[5] };
        let _ = trilaterate(&t, &TrilaterationOptions::default());
        let _ = trilaterate(&t, &TrilaterationOptions { coplanar_tolerance_m: x });
        let _ = trilaterate_with_heights(&d6, &l);
        let _ = trilaterate_n(&d6, &TrilaterationOptions::default());
        let _ = statics(&square(), &p, &StaticsConfig::default());
        let _ = statics(&coils, &q, &StaticsConfig { mass_kg: x, ..StaticsConfig::default() });
        let _ = good.check(&p);
        let _ = good.statics(&p);
        let _ = good.forward(&l);
        let _ = good.forward_slack_aware(&l);
        let _ = SuspendedDesign::new(SuspendedConfig::with_coils(coils.to_vec()));
        let limits = MotionLimits { max_speed_m_s: x, ..MotionLimits::default() };
        if let Ok(plan) = LinePlan::new(&good, &p, &q, &limits) { for s in plan.take(5) { let _ = s; } }
        if let Ok(plan) = LinePlan::new(&good, &good.home(), &q, &MotionLimits::default()) { for s in plan.take(5) { let _ = s; } }
        if let Ok(plan) = planner::continuous_run(&good, &good.home(), &p, x, &MotionLimits::default()) { for s in plan.take(5) { let _ = s; } }
        if let Ok(mv) = SingleCableMove::new(&good, &l, 0, x, &MotionLimits::default()) { for s in mv.take(5) { let _ = s; } }
        let home_l = good.inverse(&good.home()).unwrap();
        if let Ok(mv) = SingleCableMove::new(&good, &home_l, 2, x, &MotionLimits::default()) { for s in mv.take(5) { let _ = s; } }
    }
}
