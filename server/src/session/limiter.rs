//! The limit on PIN attempts: at most [`MAX_FAILURES`] wrong PINs per [`WINDOW`] from one address.

use std::collections::{HashMap, VecDeque};
use std::net::IpAddr;
use std::time::{Duration, Instant};

pub const MAX_FAILURES: usize = 5;
pub const WINDOW: Duration = Duration::from_secs(60);

/// Refused: wait this long before the next attempt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limited {
    pub wait: Duration,
}

impl Limited {
    /// Whole seconds to wait, at least 1.
    pub fn wait_s(&self) -> u64 {
        self.wait.as_secs() + u64::from(self.wait.subsec_nanos() > 0)
    }
}

#[derive(Debug, Default)]
pub struct AttemptLimiter {
    failures: HashMap<IpAddr, VecDeque<Instant>>,
}

impl AttemptLimiter {
    fn recent(&mut self, ip: IpAddr) -> &mut VecDeque<Instant> {
        // Forget addresses whose failures are all old, so the map cannot grow without end.
        self.failures
            .retain(|_, times| times.back().is_some_and(|last| last.elapsed() < WINDOW));
        let times = self.failures.entry(ip).or_default();
        while times.front().is_some_and(|first| first.elapsed() >= WINDOW) {
            times.pop_front();
        }
        times
    }

    /// May `ip` try a PIN now?
    pub fn check(&mut self, ip: IpAddr) -> Result<(), Limited> {
        let times = self.recent(ip);
        match times.front() {
            Some(first) if times.len() >= MAX_FAILURES => Err(Limited {
                wait: WINDOW.saturating_sub(first.elapsed()),
            }),
            _ => Ok(()),
        }
    }

    pub fn failed(&mut self, ip: IpAddr) {
        self.recent(ip).push_back(Instant::now());
    }

    pub fn succeeded(&mut self, ip: IpAddr) {
        self.failures.remove(&ip);
    }

    /// Attempts left in the window.
    pub fn left(&mut self, ip: IpAddr) -> usize {
        MAX_FAILURES.saturating_sub(self.recent(ip).len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::net::Ipv4Addr;

    #[test]
    fn five_failures_lock_one_address_out_not_another() {
        let mut limiter = AttemptLimiter::default();
        let (a, b) = (
            IpAddr::V4(Ipv4Addr::new(10, 0, 0, 1)),
            IpAddr::V4(Ipv4Addr::new(10, 0, 0, 2)),
        );
        for _ in 0..MAX_FAILURES {
            assert!(limiter.check(a).is_ok());
            limiter.failed(a);
        }
        let limited = limiter.check(a).unwrap_err();
        assert!((1..=60).contains(&limited.wait_s()), "{limited:?}");
        assert!(limiter.check(b).is_ok());
    }
}
