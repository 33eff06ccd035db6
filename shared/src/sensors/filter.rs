//! First-order filters on 3-vectors for samples at an uneven rate (phones jitter): the coefficient is
//! worked out from each actual interval.
//!
//! High-pass (RC = 1/(2π·f_c)): y[n] = α·(y[n−1] + x[n] − x[n−1]), α = RC/(RC + Δt). It removes gravity
//! and anything slower than f_c (the planner's gentle accelerations, a slow tilt) and keeps a knock.
//! Low-pass: y[n] = y[n−1] + β·(x[n] − y[n−1]), β = Δt/(τ + Δt).

use crate::point::Vec3;

/// A first-order high-pass filter.
#[derive(Debug, Clone)]
pub struct HighPass {
    rc_s: f64,
    last: Option<(f64, Vec3, Vec3)>,
}

impl HighPass {
    /// Cut-off `cutoff_hz` (> 0).
    pub fn new(cutoff_hz: f64) -> Self {
        Self {
            rc_s: 1.0 / (2.0 * std::f64::consts::PI * cutoff_hz),
            last: None,
        }
    }

    /// Filters the input `x` at time `t_s` (increasing). The first input gives zero: the filter starts
    /// settled, as if the phone had always read that.
    pub fn feed(&mut self, t_s: f64, x: Vec3) -> Vec3 {
        let y = match self.last {
            None => Vec3::zeros(),
            Some((t0, x0, y0)) => {
                let alpha = self.rc_s / (self.rc_s + (t_s - t0).max(0.0));
                (y0 + x - x0) * alpha
            }
        };
        self.last = Some((t_s, x, y));
        y
    }
}

/// A first-order low-pass filter.
#[derive(Debug, Clone)]
pub struct LowPass {
    tau_s: f64,
    last: Option<(f64, Vec3)>,
}

impl LowPass {
    /// Time constant `tau_s` (≥ 0; 0 passes the input through).
    pub fn new(tau_s: f64) -> Self {
        Self { tau_s, last: None }
    }

    /// Filters the input `x` at time `t_s`; the first input is taken as is.
    pub fn feed(&mut self, t_s: f64, x: Vec3) -> Vec3 {
        let y = match self.last {
            None => x,
            Some((t0, y0)) => {
                let dt = (t_s - t0).max(0.0);
                let beta = if self.tau_s + dt > 0.0 {
                    dt / (self.tau_s + dt)
                } else {
                    1.0
                };
                y0 + (x - y0) * beta
            }
        };
        self.last = Some((t_s, y));
        y
    }

    /// The latest output.
    pub fn value(&self) -> Option<Vec3> {
        self.last.map(|(_, y)| y)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::point::vec3;
    use std::f64::consts::PI;

    /// Steady-state gain of the filter for a sine of frequency f sampled at `rate` Hz.
    fn gain(f: f64, cutoff: f64, rate: f64) -> f64 {
        let mut hp = HighPass::new(cutoff);
        let mut peak: f64 = 0.0;
        for k in 0..(20.0 * rate) as usize {
            let t = k as f64 / rate;
            let y = hp.feed(t, vec3((2.0 * PI * f * t).sin(), 0.0, 0.0));
            if t > 15.0 {
                peak = peak.max(y.x.abs());
            }
        }
        peak
    }

    #[test]
    fn the_high_pass_has_its_cut_off_where_stated() {
        // An ideal first-order high-pass passes f/√(f² + f_c²): 1/√2 at f_c, little below, all above.
        // At 1 kHz sampling the discrete filter is close to the continuous one.
        for (f, want) in [
            (2.0, 0.5f64.sqrt()),
            (0.2, 0.2 / (0.04f64 + 4.0).sqrt()),
            (20.0, 20.0 / 404f64.sqrt()),
        ] {
            let g = gain(f, 2.0, 1000.0);
            assert!((g - want).abs() < 0.01, "gain at {f} Hz: {g}, want {want}");
        }
    }

    #[test]
    fn the_high_pass_removes_a_constant_and_keeps_a_step_for_a_while() {
        let mut hp = HighPass::new(2.0);
        let g = vec3(0.3, -0.2, 9.8);
        assert_eq!(hp.feed(0.0, g), Vec3::zeros());
        assert_eq!(hp.feed(0.0167, g), Vec3::zeros());
        // A step of 1 m/s² along y: passes at once (×α), decays as e^(−t/RC).
        let rc = 1.0 / (4.0 * PI);
        let y = hp.feed(0.0334, g + vec3(0.0, 1.0, 0.0));
        assert!((y.y - rc / (rc + 0.0167)).abs() < 1e-12, "{y:?}");
        let mut t = 0.0334;
        let mut out = y;
        while t < 0.5334 {
            t += 0.001;
            out = hp.feed(t, g + vec3(0.0, 1.0, 0.0));
        }
        assert!((out.y - y.y * (-0.5f64 / rc).exp()).abs() < 0.01, "{out:?}");
    }

    #[test]
    fn the_low_pass_settles_with_its_time_constant() {
        let mut lp = LowPass::new(0.2);
        lp.feed(0.0, Vec3::zeros());
        let mut t = 0.0;
        let mut y = Vec3::zeros();
        while t < 0.2 - 1e-9 {
            t += 0.0005;
            y = lp.feed(t, vec3(1.0, 0.0, 0.0));
        }
        // After one time constant: 1 − 1/e.
        assert!((y.x - (1.0 - (-1.0f64).exp())).abs() < 0.005, "{y:?}");
    }
}
