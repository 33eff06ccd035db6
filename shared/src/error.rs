//! The one error type of the geometry layer: every variant names the quantity and the reason.

use std::borrow::Cow;

use thiserror::Error;

use crate::refusal::Refusal;

crate::tagged_enum! {
    #[serde(rename_all = "PascalCase")]
    /// Why a geometry function refused its input or could not produce an answer.
    ///
    /// Messages are written for a teacher: they say which quantity, which cable and which numbers.
    ///
    /// Not `#[non_exhaustive]`: the app translates every variant with an exhaustive match, so a new variant
    /// cannot reach a French page in English without failing to compile.
    #[derive(Debug, Clone, PartialEq, Error)]
    pub enum GeometryError {
        /// An input (or an intermediate result) is NaN or infinite.
        #[error("{field} is not a finite number")]
        NonFinite {
            /// The quantity, e.g. `target.x` or `length C`.
            field: Cow<'static, str>,
        },
        /// A quantity that must be strictly positive is not.
        #[error("{field} must be greater than zero (got {value})")]
        NonPositive {
            /// The quantity.
            field: Cow<'static, str>,
            /// The value that was given.
            value: f64,
        },
        /// A quantity lies outside its allowed range.
        #[error("{field} = {value} is outside the allowed range {min} to {max}")]
        OutOfRange {
            /// The quantity.
            field: Cow<'static, str>,
            /// The value that was given.
            value: f64,
            /// Smallest allowed value.
            min: f64,
            /// Largest allowed value.
            max: f64,
        },
        /// A robot must have between 3 and 8 coils.
        #[error("a robot needs between {min} and {max} coils, this one has {got}")]
        CoilCount {
            /// Number of coils given.
            got: usize,
            /// Smallest supported number.
            min: usize,
            /// Largest supported number.
            max: usize,
        },
        /// A list has the wrong number of entries (e.g. 3 lengths for a 4-cable robot).
        #[error("expected {expected} {what}, got {got}")]
        WrongCount {
            /// What was counted, e.g. `cable lengths`.
            what: Cow<'static, str>,
            /// How many the robot needs.
            expected: usize,
            /// How many were given.
            got: usize,
        },
        /// The coils do not span the space the computation needs (e.g. all on one line).
        #[error("the coil layout is degenerate: {reason}")]
        DegenerateLayout {
            /// What is wrong with it.
            reason: Cow<'static, str>,
        },
        /// Three measured distances cannot form a triangle.
        #[error(
            "distances of face {face} break the triangle inequality: {longest_m:.4} m is longer than \
             {other_sum_m:.4} m, the sum of the two others"
        )]
        TriangleInequality {
            /// The three coils, e.g. `ABD`.
            face: Cow<'static, str>,
            /// The longest side.
            longest_m: f64,
            /// The sum of the two other sides.
            other_sum_m: f64,
        },
        /// The six distances pass every triangle test but no tetrahedron has them.
        #[error(
            "the six distances cannot belong to four real points: the Cayley-Menger test gives \
             z_D^2 = {z_d_squared_m2:.4} m^2 (must not be below -{tolerance_m2:.4} m^2); re-measure"
        )]
        CayleyMenger {
            /// z_D² = CM/(8·d_AB²·y_C²) in m².
            z_d_squared_m2: f64,
            /// The accepted negative slack (measurement noise on coplanar coils) in m².
            tolerance_m2: f64,
        },
        /// A slanted distance is shorter than the height difference of its two coils.
        #[error(
            "distance {pair} = {distance_m:.4} m is shorter than the height difference \
             {height_difference_m:.4} m of its coils"
        )]
        DistanceBelowHeightDifference {
            /// The two coils, e.g. `AC`.
            pair: Cow<'static, str>,
            /// Measured distance.
            distance_m: f64,
            /// |h_i − h_j|.
            height_difference_m: f64,
        },
        /// The balls |p − aᵢ| ≤ lᵢ have no common point: the lengths are too short to meet.
        #[error("the cables are too short to meet at one point: {detail}")]
        NoCommonPoint {
            /// Which cables, by how much.
            detail: Cow<'static, str>,
        },
        /// An iterative method did not converge.
        #[error("{what} did not converge after {iterations} iterations")]
        NotConverged {
            /// The method.
            what: Cow<'static, str>,
            /// Iterations done.
            iterations: u32,
        },
        /// Calibration: fewer poses than the unknowns need.
        #[error(
            "calibration needs at least {needed} poses, {given} given: record {missing} more (spread over the \
             workspace)",
            missing = needed - given
        )]
        TooFewPoses {
            /// Poses needed.
            needed: usize,
            /// Poses given.
            given: usize,
        },
        /// Calibration: the poses are too close together to tell the coils apart.
        #[error(
            "the poses are bunched together: their spread (RMS distance from their centre) is {spread_m:.3} m, \
             at least {needed_m:.3} m is needed; add poses near the edges of the workspace and at other heights"
        )]
        PosesBunched {
            /// RMS distance of the poses from their centroid (m).
            spread_m: f64,
            /// The least accepted spread (m).
            needed_m: f64,
        },
        /// Calibration: the data leave a combination of unknowns (a gauge or a weak shape mode) undetermined.
        #[error("the data cannot determine the robot: {mode} is free to within {uncertainty_m:.3} m (95 %); add {advice}")]
        PoorlyDetermined {
            /// The weak combination, e.g. `rotation about the vertical` or `coil C.z, coil D.z, offset C`.
            mode: Cow<'static, str>,
            /// Its 95 % uncertainty (m; infinite for a true gauge freedom).
            uncertainty_m: f64,
            /// What to add to the data.
            advice: Cow<'static, str>,
        },
        /// A target point was refused by the workspace check.
        #[error(transparent)]
        Refused(#[from] Refusal),
    }
}

impl GeometryError {
    /// Shorthand for [`GeometryError::NonFinite`].
    pub fn non_finite(field: impl Into<Cow<'static, str>>) -> Self {
        Self::NonFinite { field: field.into() }
    }
}

/// `Ok(v)` if `v` is finite, otherwise [`GeometryError::NonFinite`] naming `field`.
pub fn finite(field: &'static str, v: f64) -> Result<f64, GeometryError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(GeometryError::non_finite(field))
    }
}

/// `Ok(v)` if `v` is finite and > 0, otherwise the error naming `field`.
pub fn positive(field: &'static str, v: f64) -> Result<f64, GeometryError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(GeometryError::NonPositive {
            field: field.into(),
            value: v,
        })
    }
}
