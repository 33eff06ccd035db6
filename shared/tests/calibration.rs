//! Self-calibration on synthetic data from a known robot (the TILTED and SQUARE layouts) with noise:
//! recovery within figures that follow from the noise over several seeds, convergence from a start a few
//! centimetres off, refusals with the right message, and named NaN inputs.
// Test code: helpers outside #[test] functions may unwrap too (clippy.toml only covers tests).
#![allow(clippy::unwrap_used)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use cablebot_shared::calibration::DEFAULT_MIN_SIGMA;
use cablebot_shared::layouts::{square, tilted};
use cablebot_shared::*;

/// Deterministic normal deviates (xorshift64* and Box–Muller).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

const MM: f64 = 0.001;

struct Synthetic {
    truth: Vec<Vec3>,
    true_offsets: Vec<f64>,
    start: Vec<Vec3>,
    winches: Vec<WinchModel>,
    data: CalibrationData,
}

/// `poses` proposed poses of the true robot, 1 mm noise on every length, tape distance, height and the
/// known home point (when asked).
fn synthetic(coils: [Vec3; 4], poses: usize, seed: u64, tape: bool, heights: bool, home: bool) -> Synthetic {
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let truth = coils.to_vec();
    let true_offsets: Vec<f64> = (0..4).map(|i| 2.2 + 0.05 * i as f64).collect();
    let true_winches: Vec<WinchModel> = true_offsets
        .iter()
        .map(|&o| WinchModel {
            home_length_m: o,
            ..WinchModel::default()
        })
        .collect();
    let design = SuspendedDesign::new(SuspendedConfig::with_coils(truth.clone())).unwrap();
    let proposed = propose_poses(&design, poses, DEFAULT_MIN_SIGMA).unwrap();
    let poses = proposed
        .iter()
        .map(|p| {
            let counts = (0..4)
                .map(|i| {
                    let l = (p.position - truth[i]).norm() + MM * rng.normal();
                    true_winches[i].length_to_steps(l).unwrap()
                })
                .collect();
            let known_position = (home && p.is_home).then(|| KnownPosition {
                position: p.position + Vec3::new(rng.normal(), rng.normal(), rng.normal()) * MM,
                sigma_m: MM,
            });
            CalibrationPose { counts, known_position }
        })
        .collect();
    let mut tapes = Vec::new();
    if tape {
        for i in 0..4 {
            for j in i + 1..4 {
                tapes.push(TapeDistance {
                    from: i,
                    to: j,
                    distance_m: (truth[i] - truth[j]).norm() + MM * rng.normal(),
                    sigma_m: MM,
                });
            }
        }
    }
    let hs = if heights {
        (0..4)
            .map(|i| HeightPrior {
                coil: i,
                height_m: truth[i].z + MM * rng.normal(),
                sigma_m: MM,
            })
            .collect()
    } else {
        Vec::new()
    };
    // Start a few centimetres off: coils by up to 4 cm per coordinate, offsets by 2–3 cm.
    let start: Vec<Vec3> = truth
        .iter()
        .map(|c| c + Vec3::new(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5) * 0.08)
        .collect();
    let winches = true_winches
        .iter()
        .enumerate()
        .map(|(i, w)| WinchModel {
            home_length_m: w.home_length_m + if i % 2 == 0 { 0.02 } else { -0.03 },
            ..*w
        })
        .collect();
    Synthetic {
        truth,
        true_offsets,
        start,
        winches,
        data: CalibrationData {
            poses,
            tape: tapes,
            heights: hs,
        },
    }
}

fn errors(s: &Synthetic, r: &CalibrationReport) -> (Vec<f64>, Vec<f64>) {
    let coil: Vec<f64> = r.coils.iter().zip(&s.truth).map(|(a, b)| (a - b).norm()).collect();
    let off: Vec<f64> = r
        .offsets
        .iter()
        .zip(&s.true_offsets)
        .map(|(a, b)| (a.value_m - b).abs())
        .collect();
    (coil, off)
}

#[test]
fn tape_heights_and_home_recover_the_robot_over_many_seeds() {
    let seeds = 8;
    for layout in [tilted(), square()] {
        let (mut coil_ss, mut off_ss, mut maha, mut count) = (0.0, 0.0, 0.0, 0usize);
        let mut worst = 0.0_f64;
        for seed in 0..seeds {
            let s = synthetic(layout, 20, seed, true, true, true);
            let r = calibrate(&s.start, &s.winches, &s.data, &CalibrationOptions::default()).unwrap();
            let (ce, oe) = errors(&s, &r);
            for (i, u) in r.coil_uncertainty.iter().enumerate() {
                coil_ss += ce[i] * ce[i];
                worst = worst.max(ce[i]);
                // Mahalanobis distance² of the error under the reported covariance (free coordinates).
                let d = r.coils[i] - s.truth[i];
                let c = nalgebra::Matrix3::from_fn(|a, b| u.covariance_m2[a][b]);
                let free: Vec<usize> = (0..3).filter(|&k| c[(k, k)] > 0.0).collect();
                let sub = nalgebra::DMatrix::from_fn(free.len(), free.len(), |a, b| c[(free[a], free[b])]);
                let dv = nalgebra::DVector::from_iterator(free.len(), free.iter().map(|&k| d[k]));
                maha += (dv.transpose() * sub.try_inverse().unwrap() * &dv)[0] / free.len() as f64;
                count += 1;
            }
            off_ss += oe.iter().map(|e| e * e).sum::<f64>();
            eprintln!(
                "seed {seed}: coils {:?} mm, offsets {:?} mm, rms {:.2} mm, worst 95 % {:.1} mm, {} it, passed {}",
                ce.iter().map(|e| (e * 1e4).round() / 10.0).collect::<Vec<_>>(),
                oe.iter().map(|e| (e * 1e4).round() / 10.0).collect::<Vec<_>>(),
                r.rms_mm,
                r.verdict.worst_coil_95_mm,
                r.iterations,
                r.verdict.passed
            );
            assert!(r.rms_mm < 1.3, "rms {} mm with 1 mm noise", r.rms_mm);
        }
        let coil_rms = (coil_ss / count as f64).sqrt();
        let off_rms = (off_ss / (4 * seeds) as f64).sqrt();
        let maha = maha / count as f64;
        eprintln!(
            "coil RMS error {:.2} mm, worst {:.2} mm, offset RMS {:.2} mm, mean Mahalanobis²/dim {maha:.2}",
            coil_rms * 1e3,
            worst * 1e3,
            off_rms * 1e3
        );
        // docs/GEOMETRY.md: coils ≈ 2 mm, offsets ≈ 1 mm.
        assert!(coil_rms < 3.0 * MM, "coil RMS error {coil_rms}");
        assert!(worst < 8.0 * MM, "worst coil error {worst}");
        assert!(off_rms < 1.5 * MM, "offset RMS error {off_rms}");
        // The covariance is honest: errors are about as large as it says (mean ≈ 1 per dimension).
        assert!((0.3..3.0).contains(&maha), "mean Mahalanobis² per dimension {maha}");
    }
}

#[test]
fn length_only_data_are_refused_with_what_to_add() {
    let s = synthetic(tilted(), 20, 1, false, false, false);
    let e = calibrate(&s.start, &s.winches, &s.data, &CalibrationOptions::default()).unwrap_err();
    assert!(matches!(e, GeometryError::PoorlyDetermined { .. }), "{e}");
    let msg = e.to_string();
    assert!(msg.contains("up or down") && msg.contains("coil heights"), "{msg}");
    // Heights fix the height, but nothing fixes the weak shape mode.
    let s = synthetic(tilted(), 20, 1, false, true, false);
    let e = calibrate(&s.start, &s.winches, &s.data, &CalibrationOptions::default()).unwrap_err();
    let msg = e.to_string();
    eprintln!("{msg}");
    assert!(matches!(e, GeometryError::PoorlyDetermined { .. }), "{msg}");
    assert!(
        msg.contains("tape distances") && msg.contains("known platform position"),
        "{msg}"
    );
}

#[test]
fn too_few_and_bunched_poses_are_refused() {
    let s = synthetic(tilted(), 5, 2, true, true, true);
    let e = calibrate(&s.start, &s.winches, &s.data, &CalibrationOptions::default()).unwrap_err();
    assert_eq!(e, GeometryError::TooFewPoses { needed: 8, given: 5 });
    assert!(e.to_string().contains("record 3 more"), "{e}");
    // Twelve poses within a few centimetres of home.
    let mut s = synthetic(tilted(), 12, 2, true, true, true);
    let home = layouts::default_home();
    let w = s.winches.clone();
    for (k, pose) in s.data.poses.iter_mut().enumerate() {
        let p = home + Vec3::new(0.01 * (k % 3) as f64, 0.01 * (k % 4) as f64, 0.02 * (k % 2) as f64);
        pose.counts = (0..4)
            .map(|i| w[i].length_to_steps((p - s.truth[i]).norm()).unwrap())
            .collect();
        pose.known_position = None;
    }
    let e = calibrate(&s.start, &s.winches, &s.data, &CalibrationOptions::default()).unwrap_err();
    assert!(matches!(e, GeometryError::PosesBunched { .. }), "{e}");
    assert!(e.to_string().contains("near the edges"), "{e}");
}

#[test]
fn non_finite_inputs_are_named() {
    let base = synthetic(square(), 10, 3, true, true, true);
    let run = |f: &dyn Fn(&mut Synthetic)| {
        let mut s = synthetic(square(), 10, 3, true, true, true);
        f(&mut s);
        calibrate(&s.start, &s.winches, &s.data, &CalibrationOptions::default())
            .unwrap_err()
            .to_string()
    };
    assert!(calibrate(&base.start, &base.winches, &base.data, &CalibrationOptions::default()).is_ok());
    assert_eq!(
        run(&|s| s.data.poses[1].counts[2] = f64::NAN),
        "pose 2 counts C is not a finite number"
    );
    assert_eq!(
        run(&|s| s.data.tape[1].distance_m = f64::NAN),
        "tape distance AC is not a finite number"
    );
    assert_eq!(
        run(&|s| s.data.tape[0].sigma_m = f64::INFINITY),
        "tape distance AB σ is not a finite number"
    );
    assert_eq!(
        run(&|s| s.data.heights[3].height_m = f64::NAN),
        "height of coil D is not a finite number"
    );
    assert_eq!(
        run(&|s| s.data.poses[0].known_position.as_mut().unwrap().position.z = f64::NAN),
        "pose 1 known position.z is not a finite number"
    );
    assert_eq!(run(&|s| s.start[1].x = f64::NAN), "coil B.x is not a finite number");
    assert_eq!(
        run(&|s| s.winches[2].drum_radius_m = f64::NAN),
        "winch C drum radius is not a finite number"
    );
    assert!(run(&|s| s.data.heights[0].sigma_m = 0.0).contains("greater than zero"));
    let bad = CalibrationOptions {
        length_sigma_m: f64::NAN,
        ..CalibrationOptions::default()
    };
    let e = calibrate(&base.start, &base.winches, &base.data, &bad).unwrap_err();
    assert_eq!(e.to_string(), "length σ is not a finite number");
}

#[test]
fn a_shared_drum_radius_can_be_fitted_with_a_prior() {
    let mut s = synthetic(tilted(), 20, 4, true, true, true);
    // The data come from the default radius; the configuration says ten prior σ more (1 mm), so a fit that
    // leaned on the prior (or ignored the data) would stay far from the truth.
    let options = CalibrationOptions {
        drum_radius: DrumRadiusFit::Shared,
        ..CalibrationOptions::default()
    };
    let prior_sigma = options.drum_radius_sigma_m.unwrap();
    let truth = WinchModel::default().drum_radius_m;
    let configured = truth + 10.0 * prior_sigma;
    for w in &mut s.winches {
        w.drum_radius_m = configured;
    }
    let r = calibrate(&s.start, &s.winches, &s.data, &options).unwrap();
    assert_eq!(r.drum_radii.len(), 4);
    let est = r.drum_radii[0].value_m;
    let sigma = r.drum_radii[0].sigma_m;
    eprintln!("radius {est} ± {sigma} (truth {truth}, configured {configured})");
    // Near the truth: within its own 3σ and within a tenth of the configured error.
    assert!((est - truth).abs() < 3.0 * sigma, "{est} ± {sigma}, truth {truth}");
    assert!((est - truth).abs() < 0.1 * (configured - truth), "{est}, truth {truth}");
    assert!(r.drum_radii.iter().all(|d| d.value_m == est));
    assert_eq!(r.winches[0].drum_radius_m, est);
    let (ce, _) = errors(&s, &r);
    assert!(ce.iter().all(|e| *e < 8.0 * MM), "{ce:?}");
}

#[test]
fn proposed_poses_are_reachable_spread_and_deterministic() {
    for layout in [square(), tilted()] {
        let design = SuspendedDesign::new(SuspendedConfig::with_coils(layout.to_vec())).unwrap();
        let a = propose_poses(&design, 20, DEFAULT_MIN_SIGMA).unwrap();
        let b = propose_poses(&design, 20, DEFAULT_MIN_SIGMA).unwrap();
        assert_eq!(a, b);
        assert!(a[0].is_home && a[0].position == design.home());
        for p in &a {
            assert!(design.check(&p.position).is_ok());
            assert!(p.sigma_min >= DEFAULT_MIN_SIGMA);
        }
        // Spread: no two closer than 0.3 m.
        for i in 0..a.len() {
            for j in i + 1..a.len() {
                assert!((a[i].position - a[j].position).norm() > 0.3, "{i} {j}");
            }
        }
        let e = propose_poses(&design, 100_000, DEFAULT_MIN_SIGMA).unwrap_err();
        assert!(matches!(e, GeometryError::WrongCount { .. }), "{e}");
        assert!(propose_poses(&design, 5, f64::NAN).is_err());
    }
}

#[test]
fn reports_travel_as_json() {
    let s = synthetic(square(), 10, 5, true, true, true);
    let r = calibrate(&s.start, &s.winches, &s.data, &CalibrationOptions::default()).unwrap();
    let json = serde_json::to_string(&r).unwrap();
    let back: CalibrationReport = serde_json::from_str(&json).unwrap();
    assert_eq!(back.coils.len(), 4);
    let data: CalibrationData = serde_json::from_str(&serde_json::to_string(&s.data).unwrap()).unwrap();
    // serde_json may round the last bit of a float; the structure survives.
    assert_eq!(data.poses.len(), s.data.poses.len());
    assert_eq!(data.tape.len(), 6);
}
