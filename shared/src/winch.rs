//! The winch model of one coil: drum radius, steps per turn, home length, direction and spool build-up.
//!
//! Conversions between the free cable length l (coil exit → platform) and the motor position ρ (in motor
//! counts, e.g. 1/16 microsteps) are exact in both directions.

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use crate::error::GeometryError;
use crate::point::coil_name;

/// Which way the motor counts when cable is paid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Paying out cable (longer l) increases the motor position.
    #[default]
    Normal,
    /// Paying out cable decreases the motor position (motor mounted the other way round).
    Reversed,
}

impl Direction {
    /// +1 for [`Direction::Normal`], −1 for [`Direction::Reversed`].
    pub fn sign(self) -> f64 {
        match self {
            Direction::Normal => 1.0,
            Direction::Reversed => -1.0,
        }
    }
}

/// One winch: a drum driven by a stepper motor.
///
/// Constant radius (β = 0, the default) gives the seed's formula ρ = (l − l₀)/(2πr)·N. With spool
/// build-up the radius grows with the cable wound on the drum, r² = r₀² + β·w (square-root model, as in
/// RepRapFirmware), where w is the wound length and β = cable cross-section/(π·spool width).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WinchModel {
    /// Drum radius r₀ in metres (the empty core when β > 0).
    pub drum_radius_m: f64,
    /// Motor counts per drum turn N (default 3200 = 200 full steps × 1/16 microstepping).
    pub steps_per_turn: f64,
    /// Home length l₀ in metres: the free cable length when the motor position is 0 (the mark on the cable).
    pub home_length_m: f64,
    /// Sign of the motor position when cable is paid out.
    pub direction: Direction,
    /// Spool build-up β in metres (cross-section/(π·width)); 0 = constant radius.
    pub build_up_m: f64,
    /// Cable wound on the drum at home, w_h, in metres (used only when β > 0).
    pub wound_at_home_m: f64,
    /// Shortest free cable length the winch may be asked for, metres.
    pub min_length_m: f64,
    /// Longest free cable length the winch holds, metres.
    pub max_length_m: f64,
}

/// The seed robot's drum radius: its coil block moves "a coil by a half-turn which roughly corresponds to
/// 3.5 cm", so half a circumference π·r is 0.035 m and r = 0.035/π ≈ 11.14 mm.
pub const SEED_DRUM_RADIUS_M: f64 = 0.035 / std::f64::consts::PI;
/// Motor counts per drum turn on a Phidget stepper board: it counts 1/16 steps, and a 1.8° motor has 200 full
/// steps a turn (200 × 16 = 3200; a 0.9° motor would be 6400).
pub const PHIDGET_COUNTS_PER_TURN: f64 = 3200.0;
/// The seed's cable mark: 1.00 m of free cable when the mark is at the cable exit (the zero).
pub const SEED_HOME_LENGTH_M: f64 = 1.0;

impl Default for WinchModel {
    /// The seed robot's winch.
    fn default() -> Self {
        Self {
            drum_radius_m: SEED_DRUM_RADIUS_M,
            steps_per_turn: PHIDGET_COUNTS_PER_TURN,
            home_length_m: SEED_HOME_LENGTH_M,
            direction: Direction::Normal,
            build_up_m: 0.0,
            wound_at_home_m: 5.0,
            min_length_m: 0.05,
            max_length_m: 3.5,
        }
    }
}

impl WinchModel {
    /// Checks every parameter (finite; r₀, N, l₀ > 0; β, w_h ≥ 0; 0 ≤ min length < max length).
    pub fn validate(&self, cable: usize) -> Result<(), GeometryError> {
        let name = coil_name(cable);
        let field = |q: &str| format!("winch {name} {q}");
        let checks = [
            ("drum radius", self.drum_radius_m, true),
            ("steps per turn", self.steps_per_turn, true),
            ("home length", self.home_length_m, true),
            ("build-up", self.build_up_m, false),
            ("wound length at home", self.wound_at_home_m, false),
            ("minimum length", self.min_length_m, false),
            ("maximum length", self.max_length_m, true),
        ];
        for (q, v, strictly) in checks {
            if !v.is_finite() {
                return Err(GeometryError::non_finite(field(q)));
            }
            if v < 0.0 || (strictly && v == 0.0) {
                return Err(GeometryError::NonPositive {
                    field: field(q).into(),
                    value: v,
                });
            }
        }
        if self.min_length_m >= self.max_length_m {
            return Err(GeometryError::OutOfRange {
                field: field("minimum length").into(),
                value: self.min_length_m,
                min: 0.0,
                max: self.max_length_m,
            });
        }
        Ok(())
    }

    /// Drum turn angle (radians) needed to wind a length w starting from the empty core:
    /// θ(w) = (2/β)(√(r₀² + βw) − r₀), written as 2w/(√(r₀² + βw) + r₀) so that β → 0 gives w/r₀ exactly.
    pub fn wind_angle(&self, wound_m: f64) -> f64 {
        let r0 = self.drum_radius_m;
        2.0 * wound_m / ((r0 * r0 + self.build_up_m * wound_m).sqrt() + r0)
    }

    /// Inverse of [`WinchModel::wind_angle`]: w(θ) = r₀θ + βθ²/4.
    pub fn wound_for_angle(&self, angle_rad: f64) -> f64 {
        self.drum_radius_m * angle_rad + self.build_up_m * angle_rad * angle_rad / 4.0
    }

    /// Exact motor position (real-valued counts) for a free cable length l:
    /// ρ = s·N/(2π)·(θ(w_h) − θ(w_h − (l − l₀))); with β = 0 this is ρ = s·(l − l₀)/(2πr₀)·N.
    pub fn length_to_steps(&self, length_m: f64) -> Result<f64, GeometryError> {
        if !length_m.is_finite() {
            return Err(GeometryError::non_finite("cable length"));
        }
        let paid = length_m - self.home_length_m;
        let angle = if self.build_up_m == 0.0 {
            paid / self.drum_radius_m
        } else {
            let wound = self.wound_at_home_m - paid;
            if wound < 0.0 {
                return Err(GeometryError::OutOfRange {
                    field: "cable length (more than the drum holds)".into(),
                    value: length_m,
                    min: 0.0,
                    max: self.home_length_m + self.wound_at_home_m,
                });
            }
            self.wind_angle(self.wound_at_home_m) - self.wind_angle(wound)
        };
        let steps = self.direction.sign() * self.steps_per_turn * angle / TAU;
        if steps.is_finite() {
            Ok(steps)
        } else {
            Err(GeometryError::non_finite("motor position"))
        }
    }

    /// Exact free cable length for a (real-valued) motor position ρ, the inverse of
    /// [`WinchModel::length_to_steps`]: θ = 2πρ/(s·N), l = l₀ + w_h − w(θ(w_h) − θ).
    pub fn steps_to_length(&self, steps: f64) -> Result<f64, GeometryError> {
        if !steps.is_finite() {
            return Err(GeometryError::non_finite("motor position"));
        }
        let angle = steps * TAU / (self.direction.sign() * self.steps_per_turn);
        let length = if self.build_up_m == 0.0 {
            self.home_length_m + angle * self.drum_radius_m
        } else {
            let remaining = self.wind_angle(self.wound_at_home_m) - angle;
            if remaining < 0.0 {
                return Err(GeometryError::OutOfRange {
                    field: "motor position (drum would be empty)".into(),
                    value: steps,
                    min: f64::NEG_INFINITY,
                    max: self.wind_angle(self.wound_at_home_m) * self.steps_per_turn / TAU,
                });
            }
            self.home_length_m + self.wound_at_home_m - self.wound_for_angle(remaining)
        };
        if length.is_finite() {
            Ok(length)
        } else {
            Err(GeometryError::non_finite("cable length"))
        }
    }

    /// The motor order: [`WinchModel::length_to_steps`] rounded to the nearest whole count.
    pub fn motor_order(&self, length_m: f64) -> Result<i64, GeometryError> {
        /// Beyond 2⁵³ counts an f64 no longer holds whole numbers exactly.
        const LIMIT: f64 = 9.0e15;
        let steps = self.length_to_steps(length_m)?.round();
        if steps.abs() > LIMIT {
            return Err(GeometryError::OutOfRange {
                field: "motor position".into(),
                value: steps,
                min: -LIMIT,
                max: LIMIT,
            });
        }
        Ok(steps as i64)
    }

    /// Local gearing |dρ/dl| = N/(2π·r) in counts per metre, with r = √(r₀² + βw) the current radius.
    pub fn steps_per_metre(&self, length_m: f64) -> f64 {
        let wound = (self.wound_at_home_m - (length_m - self.home_length_m)).max(0.0);
        let r = if self.build_up_m == 0.0 {
            self.drum_radius_m
        } else {
            (self.drum_radius_m.powi(2) + self.build_up_m * wound).sqrt()
        };
        self.steps_per_turn / (TAU * r)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn the_default_winch_is_the_seeds_half_a_turn_is_3_5_cm() {
        let w = WinchModel::default();
        let half_turn = w.steps_to_length(-1600.0 * w.direction.sign()).unwrap() - w.home_length_m;
        assert!((half_turn.abs() - 0.035).abs() < 1e-12, "{half_turn}");
        assert_eq!((w.steps_per_turn, w.home_length_m), (3200.0, 1.0));
    }

    #[test]
    fn constant_radius_is_the_seed_formula() {
        let w = WinchModel::default();
        // One drum turn pays out 2π·r and counts 3200.
        let l = 1.0 + TAU * w.drum_radius_m;
        assert!((w.length_to_steps(l).unwrap() - 3200.0).abs() < 1e-9);
        assert!((w.steps_to_length(3200.0).unwrap() - l).abs() < 1e-15);
        assert_eq!(w.motor_order(1.0).unwrap(), 0);
        let rev = WinchModel {
            direction: Direction::Reversed,
            ..w
        };
        assert!((rev.length_to_steps(l).unwrap() + 3200.0).abs() < 1e-9);
        assert!((rev.steps_to_length(-3200.0).unwrap() - l).abs() < 1e-15);
    }

    #[test]
    fn build_up_follows_the_square_root_model() {
        // θ(L) = (2/β)(√(r₀² + βL) − r₀), written directly.
        let w = WinchModel {
            drum_radius_m: 0.005,
            build_up_m: 0.5e-6 * 0.5e-6 * std::f64::consts::PI / 4.0 / (std::f64::consts::PI * 0.002),
            wound_at_home_m: 4.0,
            ..WinchModel::default()
        };
        let beta = w.build_up_m;
        let r0 = w.drum_radius_m;
        let theta = |l: f64| (2.0 / beta) * ((r0 * r0 + beta * l).sqrt() - r0);
        for wound in [0.0, 0.3, 1.0, 2.5, 4.0] {
            let rel = (w.wind_angle(wound) - theta(wound)).abs() / theta(wound).max(1.0);
            assert!(rel < 1e-9, "wound {wound}: {rel}");
        }
        // Round trips both ways, over the whole drum.
        for l in [0.1, 0.5, 1.0, 2.0, 3.5, 4.9] {
            let s = w.length_to_steps(l).unwrap();
            assert!((w.steps_to_length(s).unwrap() - l).abs() < 1e-12, "{l}");
        }
        // Paying out more cable than the drum holds is refused.
        assert!(w.length_to_steps(1.0 + 4.0 + 0.01).is_err());
        // β → 0 joins the constant-radius formula continuously.
        let tiny = WinchModel { build_up_m: 1e-18, ..w };
        let flat = WinchModel { build_up_m: 0.0, ..w };
        assert!((tiny.length_to_steps(2.0).unwrap() - flat.length_to_steps(2.0).unwrap()).abs() < 1e-6);
    }

    #[test]
    fn build_up_on_a_10_mm_core_differs_from_constant_radius() {
        // A thick cable on a small core: the radius grows, so fewer turns are needed than r₀ predicts.
        let w = WinchModel {
            drum_radius_m: 0.005,
            build_up_m: 2.0e-6,
            wound_at_home_m: 3.0,
            home_length_m: 0.5,
            ..WinchModel::default()
        };
        let flat = WinchModel { build_up_m: 0.0, ..w };
        let s = w.length_to_steps(3.5).unwrap();
        let s_flat = flat.length_to_steps(3.5).unwrap();
        assert!(s.abs() < s_flat.abs());
    }

    #[test]
    fn invalid_parameters_are_named() {
        let w = WinchModel {
            drum_radius_m: 0.0,
            ..WinchModel::default()
        };
        let e = w.validate(2).unwrap_err();
        assert_eq!(e.to_string(), "winch C drum radius must be greater than zero (got 0)");
        let w = WinchModel {
            steps_per_turn: f64::NAN,
            ..WinchModel::default()
        };
        assert!(matches!(w.validate(0), Err(GeometryError::NonFinite { .. })));
        assert!(WinchModel::default().length_to_steps(f64::INFINITY).is_err());
        assert!(WinchModel::default().steps_to_length(f64::NAN).is_err());
        assert!(WinchModel::default().motor_order(1e300).is_err());
    }
}
