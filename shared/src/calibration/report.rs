//! What a calibration returns: the fitted robot, residuals, uncertainties and a verdict.

use nalgebra::{Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::point::Vec3;
use crate::winch::WinchModel;

/// Radius factor of the 95 % ellipsoid of a 3-D Gaussian: √χ²₃(0.95) = √7.815.
pub const ELLIPSOID_95: f64 = 2.795;
/// Half-width factor of a 95 % interval of one Gaussian value.
pub const INTERVAL_95: f64 = 1.96;

/// A fitted scalar and its standard deviation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FittedValue {
    /// The value (m).
    pub value_m: f64,
    /// Its standard deviation (m).
    pub sigma_m: f64,
}

/// The uncertainty of one fitted coil.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoilUncertainty {
    /// The coil, e.g. `'C'`.
    pub coil: char,
    /// Covariance of (x, y, z) in m², rows of a symmetric 3×3 matrix. Coordinates fixed by the frame
    /// (A.x, A.y, B.y) have zero variance.
    pub covariance_m2: [[f64; 3]; 3],
    /// Semi-axes of the 95 % ellipsoid (m), largest first: [`ELLIPSOID_95`]·√λ of the covariance.
    pub semi_axes_95_m: [f64; 3],
    /// The unit axes matching `semi_axes_95_m`.
    pub axes: [Vec3; 3],
}

impl CoilUncertainty {
    pub(crate) fn from_covariance(coil: char, c: Matrix3<f64>) -> Self {
        let eig = SymmetricEigen::new(c);
        let mut order = [0, 1, 2];
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let semi = order.map(|k| ELLIPSOID_95 * eig.eigenvalues[k].max(0.0).sqrt());
        let axes = order.map(|k| eig.eigenvectors.column(k).into_owned());
        Self {
            coil,
            covariance_m2: [0, 1, 2].map(|r| [c[(r, 0)], c[(r, 1)], c[(r, 2)]]),
            semi_axes_95_m: semi,
            axes,
        }
    }

    /// The largest semi-axis of the 95 % ellipsoid (m).
    pub fn worst_95_m(&self) -> f64 {
        self.semi_axes_95_m[0]
    }
}

/// How well one pose fits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseFit {
    /// Fitted platform position (m).
    pub position: Vec3,
    /// Length residuals |p − aᵢ| − oᵢ − Lᵢ per cable (mm), A first.
    pub residuals_mm: Vec<f64>,
    /// RMS of those (mm).
    pub rms_mm: f64,
}

/// How well one prior (tape distance, height, known point, radius) agrees with the fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PriorResidual {
    /// What it is, e.g. `tape distance AC`.
    pub what: String,
    /// Fitted minus measured (mm).
    pub residual_mm: f64,
    /// Residual in units of its σ.
    pub normalized: f64,
}

/// The verdict against the stated thresholds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationVerdict {
    /// Every threshold met.
    pub passed: bool,
    /// Largest coil 95 % semi-axis (mm) and its threshold.
    pub worst_coil_95_mm: f64,
    /// Threshold for it (mm).
    pub coil_95_threshold_mm: f64,
    /// Largest offset 95 % half-width (mm).
    pub worst_offset_95_mm: f64,
    /// Threshold for it (mm).
    pub offset_95_threshold_mm: f64,
    /// RMS length residual (mm).
    pub rms_mm: f64,
    /// Threshold for it (mm).
    pub rms_threshold_mm: f64,
    /// Largest single length residual (mm).
    pub worst_residual_mm: f64,
    /// Threshold for it (mm).
    pub residual_threshold_mm: f64,
    /// One sentence per failed threshold (empty when passed), e.g. `coil C: 95 % ellipsoid 7.1 mm > 5 mm`.
    pub reasons: Vec<String>,
}

/// The calibration result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationReport {
    /// The frame of the result (the trilateration convention).
    pub frame: String,
    /// Fitted coil positions (m), A first.
    pub coils: Vec<Vec3>,
    /// Their uncertainty, A first.
    pub coil_uncertainty: Vec<CoilUncertainty>,
    /// Cable zero offsets: the free length at count 0 (m), A first.
    pub offsets: Vec<FittedValue>,
    /// Fitted drum radii per winch (m); empty when the radii were kept.
    pub drum_radii: Vec<FittedValue>,
    /// The winches with the fitted home length (= offset) and drum radius: what "apply" stores.
    pub winches: Vec<WinchModel>,
    /// One entry per pose.
    pub poses: Vec<PoseFit>,
    /// The priors' residuals.
    pub priors: Vec<PriorResidual>,
    /// RMS of all cable-length residuals (mm).
    pub rms_mm: f64,
    /// χ² per degree of freedom (≈ 1 when the σ are right). The covariance is scaled by it when above 1.
    pub chi2_per_dof: f64,
    /// Levenberg–Marquardt iterations used.
    pub iterations: u32,
    /// The verdict.
    pub verdict: CalibrationVerdict,
}
