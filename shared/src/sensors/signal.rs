//! The edges the detector reports: what the event stream publishes and the reactive programs react to.

crate::tagged_enum! {
    #[serde(tag = "signal", rename_all = "snake_case")]
    /// One edge of a derived signal, stamped with the phone time of the sample that caused it. Serialised
    /// with a `signal` tag, e.g. `{"signal": "bump", "t_ms": 1520.0, "magnitude_m_s2": 4.2}`.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub enum Signal {
        /// A knock: the high-passed acceleration crossed the bump threshold. Reported on the first sample
        /// above it, so that a stop does not wait for the knock to end.
        Bump {
            /// Phone time (ms).
            t_ms: f64,
            /// Magnitude of that first sample (m/s²).
            magnitude_m_s2: f64,
        },
        /// The knock is over (below the threshold again): its peak, for the plot and the stop's reason.
        BumpEnded {
            /// Phone time (ms).
            t_ms: f64,
            /// Largest high-passed magnitude during the knock (m/s²).
            peak_m_s2: f64,
            /// How long it stayed above the threshold (ms).
            duration_ms: f64,
        },
        /// The platform tilted beyond the threshold from its attitude at rest.
        TiltEntered {
            /// Phone time (ms).
            t_ms: f64,
            /// Tilt (°).
            tilt_deg: f64,
        },
        /// Back within the threshold (minus the hysteresis).
        TiltLeft {
            /// Phone time (ms).
            t_ms: f64,
            /// Tilt (°).
            tilt_deg: f64,
        },
        /// Sustained shaking: the RMS over the window rose above the threshold.
        ShakeStarted {
            /// Phone time (ms).
            t_ms: f64,
            /// RMS over the window of the reading minus the gravity estimate (m/s²).
            rms_m_s2: f64,
        },
        /// The shaking stopped (RMS below 80 % of the threshold).
        ShakeEnded {
            /// Phone time (ms).
            t_ms: f64,
            /// RMS over the window (m/s²).
            rms_m_s2: f64,
        },
    }
}

impl Signal {
    /// The phone time of the edge (ms).
    pub fn t_ms(&self) -> f64 {
        match *self {
            Self::Bump { t_ms, .. }
            | Self::BumpEnded { t_ms, .. }
            | Self::TiltEntered { t_ms, .. }
            | Self::TiltLeft { t_ms, .. }
            | Self::ShakeStarted { t_ms, .. }
            | Self::ShakeEnded { t_ms, .. } => t_ms,
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn edges_travel_with_a_signal_tag() {
        let b = Signal::Bump {
            t_ms: 1520.0,
            magnitude_m_s2: 4.2,
        };
        let json = serde_json::to_value(b).unwrap();
        assert_eq!(
            json,
            serde_json::json!({"signal": "bump", "t_ms": 1520.0, "magnitude_m_s2": 4.2})
        );
        assert_eq!(serde_json::from_value::<Signal>(json).unwrap(), b);
        let t = Signal::TiltEntered {
            t_ms: 3.0,
            tilt_deg: 10.5,
        };
        assert_eq!(serde_json::to_value(t).unwrap()["signal"], "tilt_entered");
        assert_eq!(t.t_ms(), 3.0);
    }
}
