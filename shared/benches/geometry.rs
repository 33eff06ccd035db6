//! criterion benches of the geometry layer. Figures and commands: docs/PERFORMANCE.md (## Geometry).

// Bench code: fixed, known-good inputs.
#![allow(clippy::unwrap_used)]

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use std::hint::black_box;

    use cablebot_shared::layouts::{square, tilted};
    use cablebot_shared::planner::{LinePlan, MotionLimits};
    use cablebot_shared::*;
    use criterion::{criterion_group, Criterion};

    fn ik(c: &mut Criterion) {
        let coils = square();
        let winches = [WinchModel::default(); 4];
        let p = vec3(1.2, 1.7, 0.9);
        c.bench_function("ik/4 lengths", |b| {
            b.iter(|| cable_lengths(black_box(&coils), black_box(&p)))
        });
        let l = cable_lengths(&coils, &p).unwrap();
        c.bench_function("ik/4 motor orders", |b| {
            b.iter(|| motor_orders(black_box(&winches), black_box(&l)))
        });
        let d = SuspendedDesign::new(SuspendedConfig::default()).unwrap();
        c.bench_function("ik/workspace check (incl. statics)", |b| {
            b.iter(|| d.check(black_box(&p)))
        });
    }

    fn fk(c: &mut Criterion) {
        for (name, coils) in [("square", square()), ("tilted", tilted())] {
            let solver = ForwardSolver::new(&coils).unwrap();
            let p = vec3(1.2, 1.7, 0.9);
            let l = cable_lengths(&coils, &p).unwrap();
            c.bench_function(&format!("fk/{name} exact"), |b| b.iter(|| solver.solve(black_box(&l))));
            let mut noisy = l;
            for (v, e) in noisy.iter_mut().zip([0.0004, -0.0003, 0.0005, -0.0002]) {
                *v += e;
            }
            c.bench_function(&format!("fk/{name} 0.5 mm noise"), |b| {
                b.iter(|| solver.solve(black_box(&noisy)))
            });
        }
        let coils = square();
        let mut l = cable_lengths(&coils, &vec3(2.0, 1.0, 1.0)).unwrap();
        l[3] += 0.01;
        c.bench_function("fk/slack-aware (D 10 mm slack)", |b| {
            b.iter(|| lowest_point_in_balls(black_box(&coils), black_box(&l)))
        });
    }

    fn trilateration(c: &mut Criterion) {
        let coils = tilted();
        let d = TetraDistances::from_coils(&coils);
        let opts = TrilaterationOptions::default();
        c.bench_function("trilateration/plain", |b| b.iter(|| trilaterate(black_box(&d), &opts)));
        let pairs = d.to_pairs();
        let h = coils.map(|c| c.z);
        c.bench_function("trilateration/with heights", |b| {
            b.iter(|| trilaterate_with_heights(black_box(&pairs), black_box(&h)))
        });
    }

    fn statics_bench(c: &mut Criterion) {
        let cfg = StaticsConfig::default();
        let p = vec3(0.5, 0.5, 1.0);
        let coils = square();
        c.bench_function("statics/4 cables", |b| {
            b.iter(|| statics(black_box(&coils), black_box(&p), &cfg))
        });
        let oct: Vec<Vec3> = (0..8)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 8.0;
                vec3(1.5 + 1.5 * a.cos(), 1.5 + 1.5 * a.sin(), 2.0)
            })
            .collect();
        let p = vec3(1.6, 1.4, 1.0);
        c.bench_function("statics/8 cables", |b| {
            b.iter(|| statics(black_box(&oct), black_box(&p), &cfg))
        });
    }

    fn planner(c: &mut Criterion) {
        let d = SuspendedDesign::new(SuspendedConfig::default()).unwrap();
        let (p0, p1) = (vec3(0.7, 0.7, 1.2), vec3(2.1, 2.1, 1.2)); // 1.98 m
        let limits = MotionLimits::default();
        c.bench_function("planner/2 m line, whole plan", |b| {
            b.iter(|| {
                let plan = LinePlan::new(&d, black_box(&p0), black_box(&p1), &limits).unwrap();
                plan.map(|s| s.map(|s| s.motor_steps[0]).unwrap_or(0)).sum::<i64>()
            })
        });
    }

    criterion_group!(benches, ik, fk, trilateration, statics_bench, planner);
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(native::benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
