//! One phone's pipeline, as the server runs it per connected phone: validate, keep, detect, and learn the
//! phone's clock. A refused sample is counted and goes no further, so it can neither enter the plot nor
//! emit a signal.

use super::clock::PhoneClock;
use super::config::SensorConfig;
use super::detector::Detector;
use super::refusal::{SampleCounts, SampleRefusal};
use super::ring::SampleRing;
use super::sample::MotionSample;
use super::signal::Signal;
use super::validator::SampleValidator;
use crate::error::GeometryError;

/// Validator, ring and detector of one phone.
#[derive(Debug, Clone)]
pub struct PhoneStream {
    validator: SampleValidator,
    ring: SampleRing,
    detector: Detector,
    clock: PhoneClock,
}

impl PhoneStream {
    /// A stream for a phone that just connected; refuses a configuration that does not validate.
    pub fn new(config: &SensorConfig) -> Result<Self, GeometryError> {
        config.validate()?;
        Ok(Self {
            validator: SampleValidator::new(config.limits),
            ring: SampleRing::new(config.history.span_s, config.limits.max_samples_per_s),
            detector: Detector::new(config.detector),
            clock: PhoneClock::new(),
        })
    }

    /// Takes a sample received at `now_ms` (the server's clock: for the rate limit and to learn the phone's
    /// clock): the edges it caused, or why it was refused.
    pub fn receive(&mut self, sample: &MotionSample, now_ms: f64) -> Result<Vec<Signal>, SampleRefusal> {
        let valid = self.validator.check(sample, now_ms)?;
        self.clock.observe(valid.t_ms, now_ms);
        let signals = self.detector.feed(&valid);
        self.ring.push(valid);
        Ok(signals)
    }

    /// Accepted and refused samples.
    pub fn counts(&self) -> SampleCounts {
        self.validator.counts()
    }

    /// The accepted samples of the last span.
    pub fn ring(&self) -> &SampleRing {
        &self.ring
    }

    /// The phone's clock on the server's.
    pub fn clock(&self) -> &PhoneClock {
        &self.clock
    }

    /// The detector (its levels and gravity reference).
    pub fn detector(&self) -> &Detector {
        &self.detector
    }

    /// The detector, to retake its reference.
    pub fn detector_mut(&mut self) -> &mut Detector {
        &mut self.detector
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::sample::Axes;
    use super::*;

    #[test]
    fn a_bad_configuration_is_refused_by_name() {
        let mut c = SensorConfig::default();
        c.detector.high_pass_cutoff_hz = 0.0;
        let e = PhoneStream::new(&c).unwrap_err();
        assert!(e.to_string().contains("high_pass_cutoff_hz"), "{e}");
    }

    #[test]
    fn a_refused_sample_never_emits_a_signal_nor_enters_the_ring() {
        let mut p = PhoneStream::new(&SensorConfig::default()).unwrap();
        let dt = 1000.0 / 60.0;
        let rest = |t: f64| MotionSample::raw(t, Axes::new(0.0, 0.0, 9.81));
        let knock = |t: f64| MotionSample::raw(t, Axes::new(6.0, 0.0, 9.81));
        for k in 0..60 {
            // The server receives them within 60 ms (a burst after a Wi-Fi hiccup): all in the rate window.
            assert_eq!(p.receive(&rest(k as f64 * dt), k as f64), Ok(vec![]));
        }
        // A knock too violent to be true (250 m/s²), one with a replayed timestamp, one in a flood.
        let absurd = MotionSample::raw(60.0 * dt, Axes::new(250.0, 0.0, 9.81));
        assert!(matches!(
            p.receive(&absurd, 60.0),
            Err(SampleRefusal::OutOfRange { .. })
        ));
        assert!(matches!(
            p.receive(&knock(59.0 * dt), 60.0),
            Err(SampleRefusal::NotAfterPrevious { .. })
        ));
        let mut t = 60.0 * dt;
        let mut flooded = 0;
        let mut last_accepted = 0.0;
        for k in 0..400 {
            // 400 rests in 0.2 s of server time (the phone's clock still advances): 250 pass, the rest flood.
            t += 0.01;
            match p.receive(&rest(t), 100.0 + k as f64 * 0.5) {
                Ok(_) => last_accepted = t,
                Err(_) => flooded += 1,
            }
        }
        assert_eq!(flooded, 400 - (250 - 60));
        let len = p.ring().len();
        assert!(matches!(
            p.receive(&knock(t + dt), 300.0),
            Err(SampleRefusal::Flood { .. })
        ));
        assert_eq!(p.ring().len(), len);
        assert_eq!(p.ring().newest().unwrap().t_ms, last_accepted);
        let c = p.counts();
        assert_eq!(
            (c.out_of_range, c.not_after_previous, c.flood, c.accepted),
            (1, 1, 211, 250)
        );
        // The clock learnt only from accepted samples: the smallest server − phone time is the 60th rest's
        // (the refused 250 m/s² sample, 60 − 1000 ms, would have been smaller).
        assert_eq!(p.clock().offset_ms(), Some(59.0 - 59.0 * dt));
        // The same knock, accepted, is a bump.
        let signals = p.receive(&knock(t + 2.0 * dt), 2000.0).unwrap();
        assert!(matches!(signals[..], [Signal::Bump { .. }]), "{signals:?}");
    }
}
