//! Percentiles of a sample, the way the benchmarks report them.

use std::time::Duration;

/// Sorted durations, in milliseconds.
#[derive(Debug, Clone, Default)]
pub struct Sample {
    sorted_ms: Vec<f64>,
}

impl Sample {
    pub fn new(durations: impl IntoIterator<Item = Duration>) -> Self {
        let mut sorted_ms: Vec<f64> = durations.into_iter().map(|d| d.as_secs_f64() * 1e3).collect();
        sorted_ms.sort_by(f64::total_cmp);
        Self { sorted_ms }
    }

    pub fn len(&self) -> usize {
        self.sorted_ms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.sorted_ms.is_empty()
    }

    /// The `q`-quantile (0 ≤ q ≤ 1) by the nearest-rank rule: the smallest value with at least q of the
    /// sample at or below it. `NaN` for an empty sample.
    pub fn quantile(&self, q: f64) -> f64 {
        if self.sorted_ms.is_empty() {
            return f64::NAN;
        }
        let rank = (q.clamp(0.0, 1.0) * self.sorted_ms.len() as f64).ceil() as usize;
        self.sorted_ms[rank.clamp(1, self.sorted_ms.len()) - 1]
    }

    pub fn max(&self) -> f64 {
        self.sorted_ms.last().copied().unwrap_or(f64::NAN)
    }

    /// `n = 120, p50 0.41 ms, p99 2.3 ms, max 4.0 ms`.
    pub fn summary(&self) -> String {
        format!(
            "n = {}, p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
            self.len(),
            self.quantile(0.5),
            self.quantile(0.99),
            self.max()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_quantiles() {
        let sample = Sample::new((1..=100).map(Duration::from_millis));
        assert_eq!(sample.quantile(0.5), 50.0);
        assert_eq!(sample.quantile(0.99), 99.0);
        assert_eq!(sample.quantile(1.0), 100.0);
        assert_eq!(sample.quantile(0.0), 1.0);
        assert!(Sample::default().quantile(0.5).is_nan());
    }
}
