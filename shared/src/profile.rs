//! Motion profiles along a path parameter s: trapezoidal (accelerate, cruise, decelerate), and stopping
//! early with the same deceleration.

use serde::{Deserialize, Serialize};

/// A piece of constant acceleration starting at time t₀: s(t) = s₀ + v₀τ + ½aτ², τ = t − t₀.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Phase {
    /// Start time (s).
    pub t0: f64,
    /// Position at t₀ (m).
    pub s0: f64,
    /// Speed at t₀ (m/s).
    pub v0: f64,
    /// Constant acceleration (m/s²).
    pub a: f64,
}

impl Phase {
    fn at(&self, t: f64) -> (f64, f64) {
        let tau = t - self.t0;
        (
            self.s0 + self.v0 * tau + 0.5 * self.a * tau * tau,
            self.v0 + self.a * tau,
        )
    }
}

/// Up to four phases of constant acceleration, ending at rest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    phases: [Phase; 4],
    count: usize,
    end_t: f64,
    end_s: f64,
}

impl Profile {
    /// Trapezoidal profile over a distance L with speed limit v and acceleration limit a: accelerate for
    /// t_a = v/a, cruise for (L − v²/a)/v, decelerate for t_a; if L < v²/a it is triangular with peak
    /// speed √(a·L). Starts and ends at rest.
    pub fn trapezoid(length: f64, v_max: f64, a_max: f64) -> Self {
        let mut p = Self {
            phases: [Phase::default(); 4],
            count: 1,
            end_t: 0.0,
            end_s: 0.0,
        };
        if length <= 0.0 || v_max <= 0.0 || a_max <= 0.0 {
            return p;
        }
        let v = v_max.min((a_max * length).sqrt());
        let t_a = v / a_max;
        let d_a = 0.5 * v * t_a;
        let t_c = ((length - 2.0 * d_a) / v).max(0.0);
        p.phases[0] = Phase {
            t0: 0.0,
            s0: 0.0,
            v0: 0.0,
            a: a_max,
        };
        p.phases[1] = Phase {
            t0: t_a,
            s0: d_a,
            v0: v,
            a: 0.0,
        };
        p.phases[2] = Phase {
            t0: t_a + t_c,
            s0: length - d_a,
            v0: v,
            a: -a_max,
        };
        p.count = 3;
        p.end_t = 2.0 * t_a + t_c;
        p.end_s = length;
        p
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.end_t
    }

    /// Final position (m).
    pub fn end_position(&self) -> f64 {
        self.end_s
    }

    /// Position and speed at time t (clamped to the profile's span).
    pub fn sample(&self, t: f64) -> (f64, f64) {
        if t >= self.end_t {
            return (self.end_s, 0.0);
        }
        let t = t.max(0.0);
        let mut ph = self.phases[0];
        for q in &self.phases[..self.count] {
            if t >= q.t0 {
                ph = *q;
            }
        }
        ph.at(t)
    }

    /// The same profile up to time t, then braking at `a_dec` to rest: from (s, v) at t it stops after
    /// v/a_dec seconds at s + v²/(2·a_dec). Unchanged if it would already stop sooner.
    pub fn stopped_at(&self, t: f64, a_dec: f64) -> Self {
        if t >= self.end_t || a_dec <= 0.0 {
            return *self;
        }
        let (s, v) = self.sample(t);
        let end_t = t + v / a_dec;
        if end_t >= self.end_t {
            return *self;
        }
        let mut out = *self;
        let keep = self.phases[..self.count].iter().filter(|q| q.t0 <= t).count().max(1);
        out.count = keep + 1;
        out.phases[keep] = Phase {
            t0: t,
            s0: s,
            v0: v,
            a: -a_dec,
        };
        out.end_t = end_t;
        out.end_s = s + v * v / (2.0 * a_dec);
        out
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn trapezoid_by_hand() {
        // 1 m at 0.1 m/s and 0.2 m/s²: 0.5 s up (2.5 cm), 9.5 s cruise, 0.5 s down: 10.5 s.
        let p = Profile::trapezoid(1.0, 0.1, 0.2);
        assert!((p.duration() - 10.5).abs() < 1e-12);
        assert!((p.sample(0.5).0 - 0.025).abs() < 1e-12);
        assert!((p.sample(5.25).0 - 0.5).abs() < 1e-12);
        assert_eq!(p.sample(11.0), (1.0, 0.0));
        // Short move: triangular, peak √(a·L).
        let p = Profile::trapezoid(0.002, 0.1, 0.2);
        assert!((p.sample(p.duration() / 2.0).1 - 0.02).abs() < 1e-12);
    }

    #[test]
    fn stopping_early_brakes_at_the_same_rate() {
        let p = Profile::trapezoid(1.0, 0.1, 0.2).stopped_at(2.0, 0.2);
        // At t = 2 s: s = 0.025 + 0.15 = 0.175, v = 0.1 → stops 0.5 s later at 0.2.
        assert!((p.duration() - 2.5).abs() < 1e-12);
        assert!((p.end_position() - 0.2).abs() < 1e-12);
        assert!((p.sample(2.25).0 - (0.175 + 0.025 - 0.00625)).abs() < 1e-12);
    }
}
