//! Simulated time: wall time multiplied by a scale that tests can change (10× makes a 3 s move take 0.3 s).

use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Shared by every simulated stepper of one robot, so that they stay in step with each other.
#[derive(Debug, Clone)]
pub struct SimClock {
    inner: Arc<Mutex<ClockState>>,
}

#[derive(Debug)]
struct ClockState {
    /// Simulated seconds at `wall_origin`.
    sim_origin: f64,
    wall_origin: Instant,
    scale: f64,
}

impl Default for SimClock {
    fn default() -> Self {
        Self::new(1.0)
    }
}

impl SimClock {
    pub fn new(scale: f64) -> Self {
        let state = ClockState {
            sim_origin: 0.0,
            wall_origin: Instant::now(),
            scale: scale.max(0.0),
        };
        Self {
            inner: Arc::new(Mutex::new(state)),
        }
    }

    /// Simulated seconds since the clock was made.
    pub fn now(&self) -> f64 {
        match self.inner.lock() {
            Ok(state) => state.sim_origin + state.wall_origin.elapsed().as_secs_f64() * state.scale,
            Err(poisoned) => {
                let state = poisoned.into_inner();
                state.sim_origin + state.wall_origin.elapsed().as_secs_f64() * state.scale
            }
        }
    }

    /// Changes the speed of simulated time from now on (0 freezes it); past time is kept.
    pub fn set_scale(&self, scale: f64) {
        let now = self.now();
        if let Ok(mut state) = self.inner.lock() {
            state.sim_origin = now;
            state.wall_origin = Instant::now();
            state.scale = if scale.is_finite() { scale.max(0.0) } else { 1.0 };
        }
    }

    /// Moves simulated time forward by `seconds` at once (tests freeze the clock with scale 0, then step it).
    pub fn advance(&self, seconds: f64) {
        if let Ok(mut state) = self.inner.lock() {
            state.sim_origin += seconds.max(0.0);
        }
    }

    pub fn scale(&self) -> f64 {
        self.inner.lock().map(|state| state.scale).unwrap_or(1.0)
    }
}
