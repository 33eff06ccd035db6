//! A sliding one-second window of accepted samples: at most `limit` in any second. Pure: the caller
//! passes its own clock (the server's receive time, not the phone's, which a flooding client could fake).

use std::collections::VecDeque;

/// Length of the window (ms).
pub const WINDOW_MS: f64 = 1000.0;

/// Most samples per second a configuration may allow: no phone sends more than a few hundred, and the
/// rate window and the ring are sized by it.
pub const MAX_SAMPLES_PER_S: u32 = 1000;

/// At most `limit` admissions in any window of [`WINDOW_MS`]. Memory: `limit` timestamps.
#[derive(Debug, Clone)]
pub struct RateLimiter {
    limit: u32,
    admitted: VecDeque<f64>,
}

impl RateLimiter {
    /// A limiter admitting `limit_per_s` per second.
    pub fn new(limit_per_s: u32) -> Self {
        Self {
            limit: limit_per_s,
            // Allocated up front for a sane limit only: an unchecked configuration must not abort the server.
            admitted: VecDeque::with_capacity((limit_per_s as usize).min(MAX_SAMPLES_PER_S as usize)),
        }
    }

    /// The limit per second.
    pub fn limit(&self) -> u32 {
        self.limit
    }

    /// Would a sample arriving at `now_ms` stay within the limit? Does not admit it.
    pub fn allows(&mut self, now_ms: f64) -> bool {
        // A clock that went backwards forgets nothing: the entries only leave once they are a window old.
        while self.admitted.front().is_some_and(|&t| now_ms - t >= WINDOW_MS) {
            self.admitted.pop_front();
        }
        self.admitted.len() < self.limit as usize
    }

    /// Counts a sample admitted at `now_ms` (call after [`Self::allows`] said yes).
    pub fn admit(&mut self, now_ms: f64) {
        if self.admitted.len() >= self.limit as usize {
            self.admitted.pop_front();
        }
        self.admitted.push_back(now_ms);
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    fn offer(r: &mut RateLimiter, now: f64) -> bool {
        let ok = r.allows(now);
        if ok {
            r.admit(now);
        }
        ok
    }

    #[test]
    fn no_window_of_one_second_holds_more_than_the_limit() {
        // 400 samples/s for 3 s against a limit of 250: count the admitted ones in every 1 s window.
        let mut r = RateLimiter::new(250);
        let admitted: Vec<f64> = (0..1200)
            .map(|k| k as f64 * 2.5)
            .filter(|&t| offer(&mut r, t))
            .collect();
        for &t0 in &admitted {
            let n = admitted.iter().filter(|&&t| t >= t0 && t < t0 + WINDOW_MS).count();
            assert!(n <= 250, "{n} in the second from {t0} ms");
        }
        // ...and the limiter does not starve the phone: about 250 per second get through.
        assert!(admitted.len() >= 3 * 250 - 1, "{}", admitted.len());
        assert!(admitted.len() <= 3 * 250 + 1, "{}", admitted.len());
    }

    #[test]
    fn an_ordinary_phone_is_never_limited() {
        let mut r = RateLimiter::new(250);
        assert!((0..600).all(|k| offer(&mut r, k as f64 * 1000.0 / 60.0)));
    }
}
