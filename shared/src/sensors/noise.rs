//! Small deterministic noise for the simulated phone and the tests: SplitMix64 (Steele, Lea & Flood,
//! 2014) and Box–Muller. A dozen lines instead of the `rand` crate in the browser's bundle; the same seed
//! gives the same noise on every machine, so a simulated run is reproducible.

use crate::point::Vec3;

/// A seeded generator of uniform and normal numbers.
#[derive(Debug, Clone)]
pub struct Noise {
    state: u64,
}

impl Noise {
    /// A generator; each seed gives its own sequence.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1]: the top 53 bits, never 0 (Box–Muller takes its logarithm).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// Normal with mean 0 and standard deviation `sigma`.
    pub fn normal(&mut self, sigma: f64) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Three independent normal components.
    pub fn normal_vector(&mut self, sigma: f64) -> Vec3 {
        Vec3::new(self.normal(sigma), self.normal(sigma), self.normal(sigma))
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn normal_numbers_have_the_asked_spread_and_repeat_with_the_seed() {
        let mut n = Noise::new(7);
        let xs: Vec<f64> = (0..20_000).map(|_| n.normal(0.5)).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64).sqrt();
        // Standard errors: 0.5/√20000 ≈ 0.0035 for the mean, ≈ 0.0025 for the deviation.
        assert!(mean.abs() < 0.015, "{mean}");
        assert!((sd - 0.5).abs() < 0.012, "{sd}");
        let within = xs.iter().filter(|x| x.abs() < 0.5).count() as f64 / xs.len() as f64;
        assert!((within - 0.6827).abs() < 0.015, "{within}");
        let mut again = Noise::new(7);
        assert_eq!(again.normal(0.5), xs[0]);
        assert_ne!(Noise::new(8).normal(0.5), xs[0]);
    }
}
