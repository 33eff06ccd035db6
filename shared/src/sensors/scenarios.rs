//! Whole runs with the simulated phone on planned moves: what the server's simulator will do, checked
//! end to end in the pure core (plan → commanded acceleration → virtual phone → validation → detector
//! and alignment).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use super::*;
use crate::planner::{LinePlan, MotionLimits};
use crate::point::{vec3, Vec3};
use crate::suspended::{SuspendedConfig, SuspendedDesign};

/// The phone's rate (Hz).
const RATE_HZ: f64 = 60.0;

/// A simulated session: one clock, one phone, one stream; samples every 1/60 s.
struct Session {
    phone: SimulatedPhone,
    stream: PhoneStream,
    k: u64,
    signals: Vec<Signal>,
    pairs: Vec<AlignmentPair>,
    /// Use the phone's gravity-free reading (else the raw one minus the detector's reference).
    phone_fusion: bool,
}

impl Session {
    fn new(phone: SimPhoneConfig, phone_fusion: bool) -> Self {
        Self {
            phone: SimulatedPhone::new(phone),
            stream: PhoneStream::new(&SensorConfig::default()).unwrap(),
            k: 0,
            signals: Vec::new(),
            pairs: Vec::new(),
            phone_fusion,
        }
    }

    fn now_s(&self) -> f64 {
        self.k as f64 / RATE_HZ
    }

    /// One sample while the platform accelerates by `commanded` (the simulated platform follows the plan).
    fn step(&mut self, commanded: Vec3) {
        let t = self.now_s();
        let mut sample = self.phone.sample(t, &commanded);
        if !self.phone_fusion {
            sample.acceleration = None;
        }
        let signals = self.stream.receive(&sample, t * 1000.0).unwrap();
        self.signals.extend(signals);
        let reference = self.stream.detector().reference();
        if let Some(measured) = sample.dynamic_acceleration(reference.as_ref()) {
            self.pairs.push(AlignmentPair {
                commanded_robot_m_s2: commanded,
                measured_phone_m_s2: measured,
            });
        }
        self.k += 1;
    }

    fn rest(&mut self, seconds: f64) {
        let end = self.now_s() + seconds;
        while self.now_s() < end {
            self.step(Vec3::zeros());
        }
    }

    /// Runs the planned move p0 → p1, the phone sampling at its own rate.
    fn planned_move(&mut self, design: &SuspendedDesign, p0: &Vec3, p1: &Vec3) {
        let plan = LinePlan::new(design, p0, p1, &MotionLimits::default()).unwrap();
        let commanded = CommandedAcceleration::for_line(plan.summary());
        let start = self.now_s();
        while self.now_s() < start + commanded.duration_s() {
            let a = commanded.at(self.now_s() - start);
            self.step(a);
        }
    }

    fn bumps(&self) -> Vec<f64> {
        self.signals
            .iter()
            .filter_map(|s| match s {
                Signal::Bump { magnitude_m_s2, .. } => Some(*magnitude_m_s2),
                _ => None,
            })
            .collect()
    }
}

fn design() -> SuspendedDesign {
    SuspendedDesign::new(SuspendedConfig::default()).unwrap()
}

/// Angle between two rotations (rad), robust near zero (see the alignment's tests).
fn angle_between(a: &nalgebra::Rotation3<f64>, b: &nalgebra::Rotation3<f64>) -> f64 {
    2.0 * ((a.matrix() - b.matrix()).norm() / (2.0 * 2f64.sqrt())).min(1.0).asin()
}

#[test]
fn an_align_run_recovers_the_simulated_phones_yaw() {
    let d = design();
    let home = vec3(1.5, 1.5, 1.0);
    let moves = align_moves(&d, &home, DEFAULT_ALIGN_DISTANCE_M).unwrap();
    // Several headings, with and without the phone's own gravity-free reading.
    for (yaw, fusion) in [(33.0, true), (-127.0, true), (171.0, false), (33.0, false)] {
        let phone = SimPhoneConfig {
            yaw_deg: yaw,
            seed: yaw.to_bits() ^ u64::from(fusion),
            ..SimPhoneConfig::default()
        };
        let mut s = Session::new(phone, fusion);
        s.rest(1.0);
        let mut from = home;
        for m in &moves {
            s.planned_move(&d, &from, &m.target);
            s.rest(0.3);
            from = m.target;
        }
        let reference = s.stream.detector().reference().unwrap();
        let a = align(&s.pairs, Some(&reference), &AlignOptions::default()).unwrap();
        let truth = s.phone.phone_to_robot();
        // Noise 0.02 m/s² against steps of 0.2 m/s², ~240 informative pairs: σ ≈ 0.1/√240 rad ≈ 0.4° for
        // the heading. 1.5° is over three standard errors. The tilt comes from gravity at rest.
        let yaw_error = (a.yaw_deg - yaw + 540.0).rem_euclid(360.0) - 180.0;
        assert!(yaw_error.abs() < 1.5, "yaw {yaw}: found {}", a.yaw_deg);
        let error = angle_between(&a.phone_to_robot, &truth).to_degrees();
        assert!(error < 1.5, "yaw {yaw}: rotation off by {error}°");
        let true_tilt = (truth * Vec3::z()).angle(&Vec3::z()).to_degrees();
        assert!(
            (a.tilt_deg - true_tilt).abs() < 0.2,
            "tilt {} vs {true_tilt}",
            a.tilt_deg
        );
        // Without the vertical the moves alone still find the heading.
        let moves_only = align(&s.pairs, None, &AlignOptions::default()).unwrap();
        let yaw_error = (moves_only.yaw_deg - yaw + 540.0).rem_euclid(360.0) - 180.0;
        assert!(
            yaw_error.abs() < 1.5,
            "yaw {yaw}: found {} from the moves alone",
            moves_only.yaw_deg
        );
        assert!(a.pairs_used > 150, "{}", a.pairs_used);
        // The residual is about the noise (√3 · 0.02 ≈ 0.035 m/s²).
        assert!(a.rms_residual_m_s2 < 0.05, "{}", a.rms_residual_m_s2);
        // The align run itself raised nothing.
        assert!(s.signals.is_empty(), "{:?}", s.signals);
    }
}

#[test]
fn a_knock_is_one_bump_and_a_plain_move_is_none() {
    let d = design();
    let (p0, p1) = (vec3(1.0, 1.5, 1.0), vec3(2.0, 1.5, 1.0));
    // A 1 m move at the default limits (0.2 m/s²), the phone at rest before and after: no signal at all.
    let mut s = Session::new(SimPhoneConfig::default(), true);
    s.rest(1.0);
    s.planned_move(&d, &p0, &p1);
    s.rest(1.0);
    assert!(s.signals.is_empty(), "{:?}", s.signals);
    assert!(s.stream.detector().levels().unwrap().tilt_deg.unwrap() < 1.0);

    // The same move with a knock at cruise, and one at rest afterwards: exactly two bumps.
    let mut s = Session::new(SimPhoneConfig::default(), true);
    s.rest(1.0);
    let knock_at = s.now_s() + 4.004;
    assert!(s.phone.knock(knock_at));
    s.planned_move(&d, &p0, &p1);
    let after = s.now_s() + 0.5;
    assert!(s.phone.knock(after));
    s.rest(1.5);
    let bumps = s.bumps();
    assert_eq!(bumps.len(), 2, "{:?}", s.signals);
    for b in &bumps {
        assert!(*b > 3.0 && *b < 9.0, "{b}");
    }
    // Only bumps and their ends: a knock neither tilts the platform nor shakes it.
    assert!(
        s.signals
            .iter()
            .all(|x| matches!(x, Signal::Bump { .. } | Signal::BumpEnded { .. })),
        "{:?}",
        s.signals
    );
    let Signal::Bump { t_ms, .. } = s.signals[0] else {
        panic!("{:?}", s.signals)
    };
    assert!(t_ms >= knock_at * 1000.0 && t_ms < knock_at * 1000.0 + 50.0, "{t_ms}");
}

#[test]
fn the_recorded_run_in_the_robot_frame_follows_the_command() {
    // Align, then record a move: the measured acceleration turned into the robot's frame matches the
    // commanded one to within the noise, which is what the class's plot and CSV show.
    let d = design();
    let home = vec3(1.5, 1.5, 1.0);
    let mut s = Session::new(SimPhoneConfig::default(), true);
    s.rest(1.0);
    let mut from = home;
    for m in align_moves(&d, &home, DEFAULT_ALIGN_DISTANCE_M).unwrap() {
        s.planned_move(&d, &from, &m.target);
        from = m.target;
    }
    let alignment = align(
        &s.pairs,
        s.stream.detector().reference().as_ref(),
        &AlignOptions::default(),
    )
    .unwrap();
    s.pairs.clear();
    let t0 = s.now_s();
    s.planned_move(&d, &home, &vec3(1.8, 1.3, 1.1));
    let rows: Vec<RecordedRow> = s
        .pairs
        .iter()
        .enumerate()
        .map(|(i, p)| RecordedRow {
            t_s: i as f64 / RATE_HZ,
            measured_m_s2: alignment.to_robot(&p.measured_phone_m_s2),
            commanded_m_s2: p.commanded_robot_m_s2,
        })
        .collect();
    let worst = rows
        .iter()
        .map(|r| (r.measured_m_s2 - r.commanded_m_s2).norm())
        .fold(0.0, f64::max);
    // Noise 0.02 per axis (≤ 4.5σ·√3 over ~200 samples) plus the rotation's error times 0.2 m/s².
    assert!(worst < 0.16, "{worst}");
    assert!(t0 > 0.0);
    let csv = write_csv(&rows);
    assert_eq!(csv.lines().count(), rows.len() + 1);
}
