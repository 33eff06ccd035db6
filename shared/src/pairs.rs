//! The pairs of coils, in the order the tape distances come: AB, AC, …, BC, … (N coils, N(N − 1)/2 pairs).
//! A convention of its own, shared by the trilateration, its report, the distance-geometry fit and the
//! calibration's tape measurements.

use crate::error::GeometryError;
use crate::point::{coil_name, MAX_COILS};

/// Index of pair (i, j), i < j, among N coils in the order AB, AC, …, BC, …:
/// k = i·N − i(i+1)/2 + (j − i − 1).
pub fn pair_index(i: usize, j: usize, n: usize) -> usize {
    i * n - i * (i + 1) / 2 + (j - i - 1)
}

/// Name of pair (i, j), e.g. `"AC"`.
pub fn pair_name(i: usize, j: usize) -> String {
    [coil_name(i), coil_name(j)].iter().collect()
}

/// Number of coils N whose pair count N(N − 1)/2 is `pairs`.
pub fn coils_for_pairs(pairs: usize) -> Result<usize, GeometryError> {
    (3..=MAX_COILS)
        .find(|n| n * (n - 1) / 2 == pairs)
        .ok_or(GeometryError::WrongCount {
            what: "distances (N(N-1)/2 for N coils, 3 <= N <= 8)".into(),
            expected: 6,
            got: pairs,
        })
}
