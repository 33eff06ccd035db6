//! Self-calibration of a suspended robot from recorded poses, with uncertainty (issue 7).
//!
//! The model (docs/GEOMETRY.md, "Calibration"): |p_k − aᵢ| = oᵢ + Lᵢ(c_ik), with coil positions aᵢ, cable zero
//! offsets oᵢ (the free length at count 0), Lᵢ the paid-out length from motor count c_ik through the winch
//! model (drum radius optionally fitted) and platform positions p_k. Priors: tape distances, coil heights
//! and known platform positions, each with its σ. Weighted Levenberg–Marquardt; the covariance (JᵀJ)⁻¹
//! gives each coil's 95 % ellipsoid and each offset's σ; a verdict compares them with stated thresholds.
//!
//! Length-only data are badly conditioned on a near-coplanar layout (a weak shape mode leaves ≈ 60 mm);
//! such data are refused with what to add. With 1 mm length noise, tape distances, heights and one known
//! home point the coils come back to ≈ 2 mm and the offsets to ≈ 1 mm.
//!
//! One idea per file: [`data`] (inputs and their checks), [`model`] (unknowns, residuals, Jacobian),
//! [`fit`] (refusals, Levenberg–Marquardt, covariance, verdict), [`report`] (results), [`poses`] (the
//! pose proposer).

pub mod data;
pub mod fit;
pub(crate) mod model;
pub mod poses;
pub mod report;

pub use data::{
    CalibrationData, CalibrationOptions, CalibrationPose, CalibrationThresholds, DrumRadiusFit, HeightPrior,
    KnownPosition, TapeDistance,
};
pub use fit::{calibrate, MIN_POSES, MIN_SPREAD_FRACTION, REFUSE_95_M};
pub use poses::{propose_poses, ProposedPose, DEFAULT_MIN_SIGMA};
pub use report::{
    CalibrationReport, CalibrationVerdict, CoilUncertainty, FittedValue, PoseFit, PriorResidual, ELLIPSOID_95,
};
