//! The class summary of the challenge, as the seed reports it: per mode, how many rounds, the share of
//! students who made it within a minute, and the median time of the successful rounds.

use super::{ChallengeMode, ChallengeResult};
use serde::{Deserialize, Serialize};

/// The seed's yardstick: a round won within this many seconds.
pub const WITHIN_S: f64 = 60.0;

/// One mode's figures (`GET /api/challenge/summary`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeSummary {
    pub mode: ChallengeMode,
    pub rounds: usize,
    pub successes: usize,
    /// Successful rounds that took at most [`WITHIN_S`].
    pub within_minute: usize,
    /// Median time of the successful rounds, seconds (`null` when none succeeded).
    pub median_s: Option<f64>,
}

impl ModeSummary {
    pub fn of(results: &[ChallengeResult], mode: ChallengeMode) -> Self {
        let rounds = results.iter().filter(|r| r.mode == mode).count();
        let mut times: Vec<f64> = results
            .iter()
            .filter(|r| r.mode == mode && r.success)
            .map(|r| r.time_s)
            .collect();
        times.sort_by(f64::total_cmp);
        let median_s = match times.len() {
            0 => None,
            n if n % 2 == 1 => Some(times[n / 2]),
            n => Some((times[n / 2 - 1] + times[n / 2]) / 2.0),
        };
        Self {
            mode,
            rounds,
            successes: times.len(),
            within_minute: times.iter().filter(|&&t| t <= WITHIN_S).count(),
            median_s,
        }
    }

    /// Both modes, coils first (the order the seed's classes played them).
    pub fn both(results: &[ChallengeResult]) -> [Self; 2] {
        [ChallengeMode::Coils, ChallengeMode::Cartesian].map(|mode| Self::of(results, mode))
    }

    /// Share of successful rounds, 0 to 1 (0 when none was played).
    pub fn success_rate(&self) -> f64 {
        share(self.successes, self.rounds)
    }

    /// Share of rounds won within a minute, 0 to 1 (0 when none was played).
    pub fn within_minute_rate(&self) -> f64 {
        share(self.within_minute, self.rounds)
    }
}

fn share(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        0.0
    } else {
        part as f64 / whole as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ChallengeMode::{Cartesian, Coils};

    fn round(mode: ChallengeMode, time_s: f64, success: bool) -> ChallengeResult {
        ChallengeResult {
            student: None,
            mode,
            time_s,
            success,
            target: [1.0, 1.0, 1.0],
            radius_m: 0.05,
            distance_m: Some(0.01),
            judged: false,
            start: None,
        }
    }

    #[test]
    fn each_mode_has_its_success_rate_share_within_a_minute_and_median_time_of_its_successes() {
        let results = [
            round(Coils, 50.0, true),
            round(Coils, 60.0, false),
            round(Cartesian, 12.0, true),
            round(Coils, 90.0, true),
            round(Cartesian, 8.0, true),
            round(Cartesian, 20.0, true),
            round(Coils, 60.0, true),
        ];
        let [coils, cartesian] = ModeSummary::both(&results);
        assert_eq!((coils.rounds, coils.successes, coils.within_minute), (4, 3, 2));
        assert!((coils.success_rate() - 0.75).abs() < 1e-12);
        assert!(
            (coils.within_minute_rate() - 0.5).abs() < 1e-12,
            "60 s is still within the minute"
        );
        assert_eq!(coils.median_s, Some(60.0));
        assert_eq!(cartesian.median_s, Some(12.0));
        assert_eq!(cartesian.within_minute_rate(), 1.0);
        let even = ModeSummary::of(&[round(Coils, 30.0, true), round(Coils, 50.0, true)], Coils);
        assert_eq!(even.median_s, Some(40.0), "even count: the mean of the middle two");
        let none = ModeSummary::of(&[round(Coils, 5.0, false)], Cartesian);
        assert_eq!((none.rounds, none.median_s, none.success_rate()), (0, None, 0.0));
    }
}
