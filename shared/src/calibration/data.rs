//! What a calibration is fitted to: recorded poses, the priors (tape distances, heights, known points)
//! and the options; every number is checked and a bad one is named.

use serde::{Deserialize, Serialize};

use crate::error::GeometryError;
use crate::pairs::pair_name;
use crate::point::{check_coils, coil_name, COORD_LIMIT_M};
use crate::winch::WinchModel;

/// A platform position known independently of the cables (a home mark, a point measured with a tape).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KnownPosition {
    /// Where the platform is (m), in the coils' frame (A at the origin, B on +x).
    pub position: crate::point::Vec3,
    /// Standard deviation of each coordinate (m).
    pub sigma_m: f64,
}

/// One recorded pose: the motor position of every coil, and optionally where the platform was.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationPose {
    /// Motor position of each coil in counts, A first (as the motor controller reports it).
    pub counts: Vec<f64>,
    /// The platform's position when it is known (home mark, measured point).
    #[serde(default)]
    pub known_position: Option<KnownPosition>,
}

/// A tape-measured distance between two coils.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TapeDistance {
    /// First coil (0 = A).
    pub from: usize,
    /// Second coil.
    pub to: usize,
    /// Measured distance (m).
    pub distance_m: f64,
    /// Its standard deviation (m).
    pub sigma_m: f64,
}

/// A measured coil height above the floor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HeightPrior {
    /// The coil (0 = A).
    pub coil: usize,
    /// Height of its exit point above the floor (m).
    pub height_m: f64,
    /// Its standard deviation (m).
    pub sigma_m: f64,
}

/// Everything measured.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct CalibrationData {
    /// The recorded poses.
    pub poses: Vec<CalibrationPose>,
    /// Tape distances between coils.
    pub tape: Vec<TapeDistance>,
    /// Measured coil heights.
    pub heights: Vec<HeightPrior>,
}

/// Which drum radii are fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DrumRadiusFit {
    /// Keep the configured radii (the default: measure the drum instead, poses identify it poorly).
    #[default]
    Fixed,
    /// One radius shared by all winches (same drums).
    Shared,
    /// One radius per winch.
    PerWinch,
}

/// The verdict's thresholds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CalibrationThresholds {
    /// Largest accepted semi-axis of a coil's 95 % ellipsoid (m). Default 5 mm: docs/GEOMETRY.md expects
    /// ≈ 2 mm coil error with 1 mm noise, tape, heights and a known home point.
    pub coil_95_m: f64,
    /// Largest accepted 95 % half-width of a cable zero offset, 1.96·σ (m). Default 3 mm (offsets ≈ 1 mm).
    pub offset_95_m: f64,
    /// Largest accepted RMS cable-length residual (m). Default 2 mm: twice the 1 mm length noise.
    pub rms_m: f64,
    /// Largest accepted length residual at any pose and cable (m). Default 5 mm: more means a slipped or
    /// slack cable at that pose.
    pub pose_residual_m: f64,
}

impl Default for CalibrationThresholds {
    fn default() -> Self {
        Self {
            coil_95_m: 0.005,
            offset_95_m: 0.003,
            rms_m: 0.002,
            pose_residual_m: 0.005,
        }
    }
}

/// Options of the fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CalibrationOptions {
    /// Standard deviation of a cable length read from the motor counts (m). Default 1 mm.
    pub length_sigma_m: f64,
    /// Which drum radii to fit.
    pub drum_radius: DrumRadiusFit,
    /// Standard deviation of the configured drum radius, used as a prior when radii are fitted (m);
    /// `None`: no prior. Default 0.1 mm.
    pub drum_radius_sigma_m: Option<f64>,
    /// Most Levenberg–Marquardt iterations.
    pub max_iterations: u32,
    /// The verdict's thresholds.
    pub thresholds: CalibrationThresholds,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            length_sigma_m: 0.001,
            drum_radius: DrumRadiusFit::Fixed,
            drum_radius_sigma_m: Some(1e-4),
            max_iterations: 100,
            thresholds: CalibrationThresholds::default(),
        }
    }
}

fn check(field: impl Fn() -> String, v: f64, positive: bool) -> Result<(), GeometryError> {
    if !v.is_finite() {
        return Err(GeometryError::non_finite(field()));
    }
    if v.abs() > COORD_LIMIT_M {
        return Err(GeometryError::OutOfRange {
            field: field().into(),
            value: v,
            min: -COORD_LIMIT_M,
            max: COORD_LIMIT_M,
        });
    }
    if positive && v <= 0.0 {
        return Err(GeometryError::NonPositive {
            field: field().into(),
            value: v,
        });
    }
    Ok(())
}

fn check_coil_index(what: impl Fn() -> String, i: usize, n: usize) -> Result<(), GeometryError> {
    if i >= n {
        return Err(GeometryError::OutOfRange {
            field: what().into(),
            value: i as f64,
            min: 0.0,
            max: (n - 1) as f64,
        });
    }
    Ok(())
}

/// Checks the start guess, the winches, the data and the options; names the first bad number.
pub fn validate(
    start_coils: &[crate::point::Vec3],
    winches: &[WinchModel],
    data: &CalibrationData,
    options: &CalibrationOptions,
) -> Result<(), GeometryError> {
    check_coils(start_coils)?;
    let n = start_coils.len();
    if winches.len() != n {
        return Err(GeometryError::WrongCount {
            what: "winches (one per coil)".into(),
            expected: n,
            got: winches.len(),
        });
    }
    for (i, w) in winches.iter().enumerate() {
        w.validate(i)?;
    }
    check(|| "length σ".into(), options.length_sigma_m, true)?;
    if let Some(s) = options.drum_radius_sigma_m {
        check(|| "drum radius σ".into(), s, true)?;
    }
    let t = &options.thresholds;
    for (name, v) in [
        ("coil 95 % threshold", t.coil_95_m),
        ("offset 95 % threshold", t.offset_95_m),
        ("RMS threshold", t.rms_m),
        ("pose residual threshold", t.pose_residual_m),
    ] {
        check(|| name.into(), v, true)?;
    }
    for (k, pose) in data.poses.iter().enumerate() {
        if pose.counts.len() != n {
            return Err(GeometryError::WrongCount {
                what: format!("motor counts in pose {}", k + 1).into(),
                expected: n,
                got: pose.counts.len(),
            });
        }
        for (i, &c) in pose.counts.iter().enumerate() {
            if !c.is_finite() {
                return Err(GeometryError::non_finite(format!(
                    "pose {} counts {}",
                    k + 1,
                    coil_name(i)
                )));
            }
        }
        if let Some(known) = &pose.known_position {
            for (a, axis) in ['x', 'y', 'z'].iter().enumerate() {
                check(
                    || format!("pose {} known position.{axis}", k + 1),
                    known.position[a],
                    false,
                )?;
            }
            check(|| format!("pose {} known position σ", k + 1), known.sigma_m, true)?;
        }
    }
    for t in &data.tape {
        check_coil_index(|| "tape distance coil".into(), t.from, n)?;
        check_coil_index(|| "tape distance coil".into(), t.to, n)?;
        if t.from == t.to {
            return Err(GeometryError::DegenerateLayout {
                reason: format!("tape distance from coil {} to itself", coil_name(t.from)).into(),
            });
        }
        let name = pair_name(t.from.min(t.to), t.from.max(t.to));
        check(|| format!("tape distance {name}"), t.distance_m, true)?;
        check(|| format!("tape distance {name} σ"), t.sigma_m, true)?;
    }
    for h in &data.heights {
        check_coil_index(|| "height coil".into(), h.coil, n)?;
        let name = coil_name(h.coil);
        check(|| format!("height of coil {name}"), h.height_m, false)?;
        check(|| format!("height of coil {name} σ"), h.sigma_m, true)?;
    }
    Ok(())
}
