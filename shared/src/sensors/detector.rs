//! Bump, tilt and shake from one phone's samples, fed one by one; only edges are reported. The signals
//! are magnitudes and angles, the same in any frame: the detector needs no alignment.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::detector_config::DetectorConfig;
use super::filter::{HighPass, LowPass};
use super::signal::Signal;
use super::validator::ValidSample;
use crate::point::Vec3;

/// Most samples the shake window holds, whatever the rate (5 s at 250 samples/s, plus one).
const SHAKE_WINDOW_CAPACITY: usize = 1251;

/// A shake ends below this fraction of its threshold.
const SHAKE_END_FRACTION: f64 = 0.8;

/// The present values behind the signals, for the plot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DetectorLevels {
    /// Phone time of the latest sample (ms).
    pub t_ms: f64,
    /// Magnitude of the high-passed acceleration (m/s²), compared with the bump threshold.
    pub high_pass_m_s2: f64,
    /// Tilt from the reference (°), once a reference was taken at rest.
    pub tilt_deg: Option<f64>,
    /// RMS over the shake window of the reading minus the gravity estimate (m/s²).
    pub shake_rms_m_s2: f64,
    /// The present gravity estimate in the phone's frame (m/s²).
    pub gravity_phone: Vec3,
}

#[derive(Debug, Clone, Copy)]
struct Knock {
    start_ms: f64,
    peak: f64,
}

/// The detector of one phone.
#[derive(Debug, Clone)]
pub struct Detector {
    config: DetectorConfig,
    high_pass: HighPass,
    gravity: LowPass,
    knock: Option<Knock>,
    last_bump_ms: Option<f64>,
    quiet_since_ms: Option<f64>,
    reference: Option<Vec3>,
    tilted: bool,
    window: VecDeque<(f64, f64)>,
    window_sum: f64,
    shaking: bool,
    levels: Option<DetectorLevels>,
}

/// The angle between two vectors (°), 0 if either is zero.
fn angle_deg(a: &Vec3, b: &Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b)).to_degrees()
}

impl Detector {
    /// A detector with `config` (validated by the caller, see [`DetectorConfig::validate`]).
    pub fn new(config: DetectorConfig) -> Self {
        Self {
            config,
            high_pass: HighPass::new(config.high_pass_cutoff_hz),
            gravity: LowPass::new(config.gravity_time_constant_s),
            knock: None,
            last_bump_ms: None,
            quiet_since_ms: None,
            reference: None,
            tilted: false,
            window: VecDeque::with_capacity(SHAKE_WINDOW_CAPACITY),
            window_sum: 0.0,
            shaking: false,
            levels: None,
        }
    }

    /// The thresholds in use.
    pub fn config(&self) -> &DetectorConfig {
        &self.config
    }

    /// The latest levels, after the first sample.
    pub fn levels(&self) -> Option<DetectorLevels> {
        self.levels
    }

    /// The gravity at rest the tilt is measured from (phone frame, m/s²), once taken.
    pub fn reference(&self) -> Option<Vec3> {
        self.reference
    }

    /// Forgets the reference; the next rest of [`DetectorConfig::rest_duration_s`] takes a new one (the
    /// phone was moved on the platform). Reports nothing, even if the platform was tilted.
    pub fn retake_reference(&mut self) {
        self.reference = None;
        self.quiet_since_ms = None;
        self.tilted = false;
    }

    /// Feeds one accepted sample; returns the edges it caused (usually none: an empty `Vec` does not
    /// allocate).
    pub fn feed(&mut self, sample: &ValidSample) -> Vec<Signal> {
        let mut out = Vec::new();
        let t_ms = sample.t_ms;
        let t_s = t_ms / 1000.0;
        let raw = sample.acceleration_including_gravity.to_vector();
        let hp = self.high_pass.feed(t_s, raw).norm();
        // A knock would drag the gravity estimate by degrees: gravity only learns from calm samples.
        let gravity = if hp <= self.config.bump_threshold_m_s2 {
            self.gravity.feed(t_s, raw)
        } else {
            self.gravity.value().unwrap_or(raw)
        };
        self.bump(t_ms, hp, &mut out);
        let tilt = self.tilt(t_ms, hp, &gravity, &mut out);
        let rms = self.shake(t_ms, (raw - gravity).norm(), &mut out);
        self.levels = Some(DetectorLevels {
            t_ms,
            high_pass_m_s2: hp,
            tilt_deg: tilt,
            shake_rms_m_s2: rms,
            gravity_phone: gravity,
        });
        out
    }

    fn bump(&mut self, t_ms: f64, hp: f64, out: &mut Vec<Signal>) {
        let threshold = self.config.bump_threshold_m_s2;
        if let Some(k) = &mut self.knock {
            k.peak = k.peak.max(hp);
            if hp <= threshold {
                out.push(Signal::BumpEnded {
                    t_ms,
                    peak_m_s2: k.peak,
                    duration_ms: t_ms - k.start_ms,
                });
                self.knock = None;
            }
            return;
        }
        let refractory_ms = self.config.bump_refractory_s * 1000.0;
        let armed = self.last_bump_ms.is_none_or(|last| t_ms - last >= refractory_ms);
        if hp > threshold && armed {
            out.push(Signal::Bump {
                t_ms,
                magnitude_m_s2: hp,
            });
            self.knock = Some(Knock {
                start_ms: t_ms,
                peak: hp,
            });
            self.last_bump_ms = Some(t_ms);
        }
    }

    fn tilt(&mut self, t_ms: f64, hp: f64, gravity: &Vec3, out: &mut Vec<Signal>) -> Option<f64> {
        if hp < self.config.rest_max_m_s2 {
            let since = *self.quiet_since_ms.get_or_insert(t_ms);
            if self.reference.is_none() && t_ms - since >= self.config.rest_duration_s * 1000.0 {
                self.reference = Some(*gravity);
            }
        } else {
            self.quiet_since_ms = None;
        }
        let tilt = angle_deg(&self.reference?, gravity);
        if !self.tilted && tilt > self.config.tilt_threshold_deg {
            self.tilted = true;
            out.push(Signal::TiltEntered { t_ms, tilt_deg: tilt });
        } else if self.tilted && tilt < self.config.tilt_threshold_deg - self.config.tilt_hysteresis_deg {
            self.tilted = false;
            out.push(Signal::TiltLeft { t_ms, tilt_deg: tilt });
        }
        Some(tilt)
    }

    /// `dynamic`: the reading minus the gravity estimate. Unlike the high-passed signal it has no tail
    /// after a knock (the filter's memory would make one hard knock look like a second of shaking).
    fn shake(&mut self, t_ms: f64, dynamic: f64, out: &mut Vec<Signal>) -> f64 {
        let threshold = self.config.shake_rms_m_s2;
        let capped = dynamic.min(2.0 * threshold);
        let window_ms = self.config.shake_window_s * 1000.0;
        if self.window.len() >= SHAKE_WINDOW_CAPACITY {
            if let Some((_, e)) = self.window.pop_front() {
                self.window_sum -= e;
            }
        }
        self.window.push_back((t_ms, capped * capped));
        self.window_sum += capped * capped;
        while self.window.front().is_some_and(|&(t, _)| t_ms - t > window_ms) {
            if let Some((_, e)) = self.window.pop_front() {
                self.window_sum -= e;
            }
        }
        // The running sum may drift below zero by rounding once the window empties of large values.
        let rms = (self.window_sum.max(0.0) / self.window.len() as f64).sqrt();
        // A window not yet full is not judged: the first samples alone say little about sustained motion.
        let full = self.window.front().is_some_and(|&(t, _)| t_ms - t >= 0.9 * window_ms);
        if !self.shaking && full && rms > threshold {
            self.shaking = true;
            out.push(Signal::ShakeStarted { t_ms, rms_m_s2: rms });
        } else if self.shaking && rms < SHAKE_END_FRACTION * threshold {
            self.shaking = false;
            out.push(Signal::ShakeEnded { t_ms, rms_m_s2: rms });
        }
        rms
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::sample::{Axes, MotionSample, STANDARD_GRAVITY_M_S2};
    use super::super::validator::{SampleLimits, SampleValidator};
    use super::*;
    use crate::point::vec3;
    use nalgebra::{Rotation3, Vector3};
    use std::f64::consts::PI;

    const DT_MS: f64 = 1000.0 / 60.0;

    /// Runs raw accelerometer readings at 60 Hz (index k at k·DT_MS) through a validator and a detector.
    fn run(detector: &mut Detector, from_k: usize, readings: impl IntoIterator<Item = Vec3>) -> Vec<Signal> {
        let mut v = SampleValidator::new(SampleLimits::default());
        let mut out = Vec::new();
        for (i, a) in readings.into_iter().enumerate() {
            let t = (from_k + i) as f64 * DT_MS;
            let s = v.check(&MotionSample::raw(t, Axes::from_vector(&a)), t).unwrap();
            out.extend(detector.feed(&s));
        }
        out
    }

    /// A phone lying slightly askew: gravity along an arbitrary direction near its z.
    fn g_phone() -> Vec3 {
        Rotation3::from_euler_angles(0.05, -0.03, 1.1) * vec3(0.0, 0.0, STANDARD_GRAVITY_M_S2)
    }

    fn at_rest(n: usize) -> impl Iterator<Item = Vec3> {
        std::iter::repeat_n(g_phone(), n)
    }

    fn bumps(signals: &[Signal]) -> usize {
        signals.iter().filter(|s| matches!(s, Signal::Bump { .. })).count()
    }

    /// α of the high-pass at 60 Hz with the default 2 Hz cut-off.
    fn alpha() -> f64 {
        let rc = 1.0 / (2.0 * PI * 2.0);
        rc / (rc + DT_MS / 1000.0)
    }

    #[test]
    fn a_spike_is_a_bump_exactly_when_its_filtered_height_passes_the_threshold() {
        // From rest, a one-sample spike of height A comes out of the high-pass as α·A.
        let dir = Vector3::new(0.6, -0.8, 0.0);
        for (height, bump) in [
            (3.2, false),
            (3.0 / alpha() - 0.05, false),
            (3.0 / alpha() + 0.05, true),
            (6.0, true),
        ] {
            let mut d = Detector::new(DetectorConfig::default());
            let spike = std::iter::once(g_phone() + dir * height);
            let signals = run(&mut d, 0, at_rest(60).chain(spike).chain(at_rest(60)));
            assert_eq!(
                bumps(&signals),
                usize::from(bump),
                "spike of {height} m/s²: {signals:?}"
            );
            if bump {
                let Signal::Bump { t_ms, magnitude_m_s2 } = signals[0] else {
                    panic!("{signals:?}")
                };
                assert!((t_ms - 60.0 * DT_MS).abs() < 1e-9);
                assert!((magnitude_m_s2 - alpha() * height).abs() < 1e-9, "{magnitude_m_s2}");
                let Some(Signal::BumpEnded { peak_m_s2, .. }) = signals.get(1) else {
                    panic!("{signals:?}")
                };
                assert!((peak_m_s2 - alpha() * height).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn the_refractory_time_makes_one_knock_one_bump() {
        let dir = Vector3::new(0.0, 1.0, 0.0);
        let knock = |k| std::iter::once(g_phone() + dir * 6.0).chain(at_rest(k));
        let mut d = Detector::new(DetectorConfig::default());
        // Knocks 0.2 s apart (12 samples): the second falls within 0.5 s of the first.
        let s = run(
            &mut d,
            0,
            at_rest(60).chain(knock(11)).chain(knock(23)).chain(knock(60)),
        );
        assert_eq!(bumps(&s), 2, "{s:?}");
        let times: Vec<f64> = s
            .iter()
            .filter_map(|s| match s {
                Signal::Bump { t_ms, .. } => Some(*t_ms),
                _ => None,
            })
            .collect();
        // The first and the third (0.4 s after the second, 0.6 s after the first).
        assert!((times[0] - 60.0 * DT_MS).abs() < 1e-9);
        assert!((times[1] - 96.0 * DT_MS).abs() < 1e-9, "{times:?}");
    }

    #[test]
    fn the_planners_steps_are_not_bumps() {
        // 0.2 m/s² steps on and off along x, as a trapezoid commands them, for several seconds.
        let mut d = Detector::new(DetectorConfig::default());
        let a = vec3(0.2, 0.0, 0.0);
        let steps = at_rest(60)
            .chain(std::iter::repeat_n(g_phone() + a, 30))
            .chain(at_rest(120))
            .chain(std::iter::repeat_n(g_phone() - a, 30))
            .chain(at_rest(60));
        let s = run(&mut d, 0, steps);
        assert!(s.is_empty(), "{s:?}");
        assert!(d.levels().unwrap().high_pass_m_s2 < 0.01);
    }

    #[test]
    fn tilt_is_measured_from_the_gravity_at_rest() {
        let mut d = Detector::new(DetectorConfig::default());
        // 1 s at rest: the reference is taken after 0.5 s.
        assert!(run(&mut d, 0, at_rest(60)).is_empty());
        let reference = d.reference().unwrap();
        assert!((reference - g_phone()).norm() < 1e-9);
        // Tilt slowly (6°/s) about an axis across gravity up to 12°, hold, then back to 3°.
        let axis = nalgebra::Unit::new_normalize(g_phone().cross(&vec3(1.0, 0.0, 0.0)));
        let tilted = |deg: f64| Rotation3::from_axis_angle(&axis, deg.to_radians()) * g_phone();
        let up = (0..=120).map(|k| tilted(k as f64 * 0.1));
        let hold = std::iter::repeat_n(tilted(12.0), 60);
        let down = (0..=90).map(|k| tilted(12.0 - k as f64 * 0.1));
        let s = run(&mut d, 60, up.chain(hold).chain(down));
        assert_eq!(s.len(), 2, "{s:?}");
        let Signal::TiltEntered { tilt_deg, .. } = s[0] else {
            panic!("{s:?}")
        };
        // The gravity low-pass lags 0.2 s behind a 6°/s tilt: ~1.2°, so it enters at just over 10°.
        assert!(tilt_deg > 10.0 && tilt_deg < 10.2, "{tilt_deg}");
        let Signal::TiltLeft { tilt_deg, .. } = s[1] else {
            panic!("{s:?}")
        };
        assert!(tilt_deg < 8.0 && tilt_deg > 7.8, "{tilt_deg}");
        let final_tilt = d.levels().unwrap().tilt_deg.unwrap();
        assert!((final_tilt - 3.0).abs() < 1.5, "{final_tilt}");
    }

    #[test]
    fn no_tilt_before_a_reference_and_none_below_the_threshold() {
        let mut d = Detector::new(DetectorConfig::default());
        let axis = nalgebra::Unit::new_normalize(g_phone().cross(&vec3(0.0, 1.0, 0.0)));
        // Vibrating (±0.5 m/s², never at rest) from the first sample: no reference, so no tilt, though it
        // turns 15°.
        let turning = (0..150).map(|k| {
            let jiggle = vec3(if k % 2 == 0 { 0.5 } else { -0.5 }, 0.0, 0.0);
            Rotation3::from_axis_angle(&axis, (k as f64 * 0.1).to_radians()) * g_phone() + jiggle
        });
        assert!(run(&mut d, 0, turning).is_empty());
        assert_eq!(d.levels().unwrap().tilt_deg, None);
        let mut d = Detector::new(DetectorConfig::default());
        let up = (0..=90).map(|k| Rotation3::from_axis_angle(&axis, (k as f64 * 0.1).to_radians()) * g_phone());
        assert!(run(
            &mut d,
            0,
            at_rest(60).chain(up).chain(std::iter::repeat_n(
                Rotation3::from_axis_angle(&axis, 9f64.to_radians()) * g_phone(),
                60
            ))
        )
        .is_empty());
        assert!((d.levels().unwrap().tilt_deg.unwrap() - 9.0).abs() < 0.01);
    }

    #[test]
    fn shaking_is_a_shake_and_a_hard_knock_is_not() {
        let mut d = Detector::new(DetectorConfig::default());
        // 2 s of a 5 Hz shake of 8 m/s² along x, then rest.
        let shake =
            (0..120).map(|k| g_phone() + vec3(8.0 * (2.0 * PI * 5.0 * k as f64 * DT_MS / 1000.0).sin(), 0.0, 0.0));
        let s = run(&mut d, 0, at_rest(60).chain(shake).chain(at_rest(120)));
        let starts = s.iter().filter(|s| matches!(s, Signal::ShakeStarted { .. })).count();
        let ends = s.iter().filter(|s| matches!(s, Signal::ShakeEnded { .. })).count();
        assert_eq!((starts, ends), (1, 1), "{s:?}");
        // A single knock, however hard (up to the 200 m/s² the validator allows): one bump, not a shake,
        // and no tilt (the gravity estimate ignores it).
        for peak in [10.0, 30.0, 100.0, 199.0] {
            let mut d = Detector::new(DetectorConfig::default());
            let knock = [g_phone() + vec3(0.0, peak, 0.0), g_phone() + vec3(0.0, peak * 0.6, 0.0)];
            let s = run(&mut d, 0, at_rest(60).chain(knock).chain(at_rest(60)));
            assert_eq!(bumps(&s), 1, "{peak}: {s:?}");
            assert_eq!(s.len(), 2, "{peak}: {s:?}");
        }
    }
}
