//! The phone's clock on the server's: a phone stamps samples with its own page clock (`event.timeStamp`,
//! from an arbitrary origin), the server plans moves on its own. Each sample gives server receive time
//! − phone time = offset + network delay; the smallest over the session is the offset with the least
//! delay (one fast packet is enough), so phone time + that offset is when the sample was taken, on the
//! server's clock, to within the shortest delay seen. Clock drift (≈ 50 ppm: 3 ms over a minute) is
//! below what matters for the planner's 0.5 s steps.

use serde::{Deserialize, Serialize};

/// The offset server − phone (ms), learnt from the samples.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PhoneClock {
    offset_ms: Option<f64>,
}

impl PhoneClock {
    /// A clock that has seen nothing.
    pub fn new() -> Self {
        Self::default()
    }

    /// Learns from an accepted sample stamped `phone_ms` and received at `server_ms`.
    pub fn observe(&mut self, phone_ms: f64, server_ms: f64) {
        let d = server_ms - phone_ms;
        if d.is_finite() {
            self.offset_ms = Some(self.offset_ms.map_or(d, |o| o.min(d)));
        }
    }

    /// The offset (ms), once a sample was seen.
    pub fn offset_ms(&self) -> Option<f64> {
        self.offset_ms
    }

    /// A phone time on the server's clock (ms).
    pub fn to_server_ms(&self, phone_ms: f64) -> Option<f64> {
        self.offset_ms.map(|o| phone_ms + o)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::noise::Noise;
    use super::*;

    #[test]
    fn the_least_delayed_sample_gives_the_offset() {
        // The phone's page started 12 345.6 ms after the server's origin; Wi-Fi delays of 3 to 80 ms.
        let mut n = Noise::new(9);
        let mut c = PhoneClock::new();
        assert_eq!(c.to_server_ms(5.0), None);
        for k in 0..300 {
            let phone = k as f64 * 1000.0 / 60.0;
            let delay = 3.0 + 77.0 * n.uniform().powi(4);
            c.observe(phone, phone + 12_345.6 + delay);
        }
        let offset = c.offset_ms().unwrap();
        assert!((12_348.6..12_349.6).contains(&offset), "{offset}");
        assert!((c.to_server_ms(1000.0).unwrap() - 13_345.6).abs() < 4.0);
        c.observe(f64::NAN, 1.0);
        assert_eq!(c.offset_ms(), Some(offset));
    }
}
