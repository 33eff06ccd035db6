//! The six tape distances alone, saved under the stated assumption that every coil is at one height (identical
//! tripods): the residuals are zero when the distances fit it and show the contradiction when they do not; the
//! coplanarity warning still says that the distances cannot tell the heights apart.
#![allow(clippy::unwrap_used)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use cablebot_shared::layouts::square;
use cablebot_shared::*;

#[test]
fn coils_that_are_at_one_height_solve_exactly_under_that_assumption() {
    let coils = square();
    let d = TetraDistances::from_coils(&coils).to_pairs();
    let report = trilateration_report(&d, &[2.0; 4], DEFAULT_TAPE_ERROR_M).unwrap();
    assert!(
        report.solution.rms_residual_m < 1e-9,
        "{}",
        report.solution.rms_residual_m
    );
    for (got, want) in report.solution.coils.iter().zip(&coils) {
        assert!((got - want).norm() < 1e-6, "{got} vs {want}");
    }
    // Four coils at one height: the distances alone could not have told their heights apart.
    assert!(
        report.coplanarity.distances_cannot_tell_heights,
        "{:?}",
        report.coplanarity
    );
}

#[test]
fn distances_that_contradict_one_height_show_in_the_residuals() {
    // Coil C stands 40 cm higher than the others: no layout at one height has these distances.
    let mut coils = square();
    coils[2].z += 0.4;
    let d = TetraDistances::from_coils(&coils).to_pairs();
    let report = trilateration_report(&d, &[2.0; 4], DEFAULT_TAPE_ERROR_M).unwrap();
    // Second order in the height difference (the coplanarity problem), but far above a consistent set.
    assert!(
        report.solution.rms_residual_m > 0.002,
        "rms {} m",
        report.solution.rms_residual_m
    );
    // With the true heights the same distances fit.
    let heights = coils.map(|c| c.z);
    let measured = trilateration_report(&d, &heights, DEFAULT_TAPE_ERROR_M).unwrap();
    assert!(measured.solution.rms_residual_m < 1e-9);
}
