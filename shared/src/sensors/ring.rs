//! The last seconds of one phone's samples, for the plot and the recorder. Bounded twice: by time (what is
//! older than the span, on the phone's clock, leaves) and by count (a fixed capacity, allocated once), so
//! memory never grows whatever the phone sends.
//!
//! Bound: with the default 60 s span and the validator's 250 samples/s, capacity is 15 001 samples of
//! `size_of::<ValidSample>()` = 128 bytes: 1.9 MB per phone, allocated when the phone connects.

use std::collections::VecDeque;

use super::sample::MotionSample;
use super::validator::ValidSample;

/// Anything stamped with the phone's clock (ms).
pub trait Timed {
    /// The timestamp (ms).
    fn t_ms(&self) -> f64;
}

impl Timed for MotionSample {
    fn t_ms(&self) -> f64 {
        self.t_ms
    }
}

impl Timed for ValidSample {
    fn t_ms(&self) -> f64 {
        self.sample().t_ms
    }
}

/// Default span of the ring (s).
pub const DEFAULT_SPAN_S: f64 = 60.0;

/// Most items allocated up front.
const PREALLOCATE_MAX: usize = 600 * 1000 + 1;

/// A ring of time-stamped items in increasing time order.
#[derive(Debug, Clone)]
pub struct TimeRing<T> {
    span_ms: f64,
    capacity: usize,
    items: VecDeque<T>,
}

/// The ring the server keeps per phone.
pub type SampleRing = TimeRing<ValidSample>;

impl<T: Timed> TimeRing<T> {
    /// Keeps `span_s` seconds at up to `max_per_s` items per second: capacity ⌈span·rate⌉ + 1.
    pub fn new(span_s: f64, max_per_s: u32) -> Self {
        let span_s = if span_s.is_finite() { span_s.max(0.0) } else { 0.0 };
        let capacity = ((span_s * f64::from(max_per_s)).ceil() as usize).saturating_add(1);
        Self {
            span_ms: span_s * 1000.0,
            capacity,
            // Allocated up front within what a valid configuration allows (600 s at 1000 samples/s): an
            // unchecked one must not abort the server.
            items: VecDeque::with_capacity(capacity.min(PREALLOCATE_MAX)),
        }
    }

    /// The most items it ever holds.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Items held.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Nothing held.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The newest item.
    pub fn newest(&self) -> Option<&T> {
        self.items.back()
    }

    /// Adds an item (later than the newest: the validator sees to it), dropping what is now too old or
    /// beyond the capacity.
    pub fn push(&mut self, item: T) {
        let t = item.t_ms();
        if self.items.len() >= self.capacity {
            self.items.pop_front();
        }
        self.items.push_back(item);
        while self.items.front().is_some_and(|f| t - f.t_ms() > self.span_ms) {
            self.items.pop_front();
        }
    }

    /// The items of the last `seconds` before the newest one (at most the span), oldest first.
    pub fn last_seconds(&self, seconds: f64) -> impl Iterator<Item = &T> {
        let from = match self.items.back() {
            Some(newest) if seconds.is_finite() => {
                let since = newest.t_ms() - seconds.max(0.0) * 1000.0;
                self.items.partition_point(|i| i.t_ms() < since)
            }
            Some(_) => 0,
            None => 0,
        };
        self.items.range(from..)
    }

    /// Forgets everything (the phone left).
    pub fn clear(&mut self) {
        self.items.clear();
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::sample::Axes;
    use super::*;

    fn at(t_ms: f64) -> MotionSample {
        MotionSample::raw(t_ms, Axes::new(0.0, 0.0, 9.81))
    }

    #[test]
    fn holds_the_last_span_and_answers_the_last_seconds() {
        let mut r = TimeRing::new(60.0, 250);
        // Two minutes at 62.5 Hz (16 ms: exact in binary, so the edges of the span are exact too).
        let dt = 16.0;
        for k in 0..7500 {
            r.push(at(k as f64 * dt));
        }
        let newest = 7499.0 * dt;
        assert_eq!(r.newest().unwrap().t_ms, newest);
        // 60 s: 3750 intervals, 3751 samples, the oldest exactly 60 s before the newest.
        assert_eq!(r.len(), 3751);
        assert_eq!(r.last_seconds(1e9).next().unwrap().t_ms, newest - 60_000.0);
        let last2: Vec<f64> = r.last_seconds(2.0).map(|s| s.t_ms).collect();
        assert_eq!(last2.len(), 126);
        assert_eq!(last2[0], newest - 2000.0);
        assert!(last2.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(r.last_seconds(0.0).count(), 1);
        assert_eq!(r.last_seconds(f64::NAN).count(), r.len());
    }

    #[test]
    fn memory_is_bounded_even_if_the_timestamps_crawl() {
        // A phone whose clock barely moves never ages anything out: the capacity still holds.
        let mut r = TimeRing::new(60.0, 250);
        assert_eq!(r.capacity(), 15_001);
        for k in 0..40_000 {
            r.push(at(k as f64 * 1e-3));
        }
        assert_eq!(r.len(), 15_001);
        assert_eq!(r.newest().unwrap().t_ms, 39_999.0 * 1e-3);
        assert_eq!(r.last_seconds(1e9).next().unwrap().t_ms, (40_000.0 - 15_001.0) * 1e-3);
    }

    #[test]
    fn an_absurd_size_does_not_abort() {
        let mut r: TimeRing<MotionSample> = TimeRing::new(1e12, u32::MAX);
        r.push(at(0.0));
        assert_eq!(r.len(), 1);
    }

    #[test]
    fn the_stated_bound_is_the_real_one() {
        assert_eq!(std::mem::size_of::<ValidSample>(), 128);
        let r = SampleRing::new(DEFAULT_SPAN_S, 250);
        assert!(r.capacity() * std::mem::size_of::<ValidSample>() <= 2_000_000);
    }
}
