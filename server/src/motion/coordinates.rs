//! Editing the coil coordinates at run time (the Setup page): checked, under the motion lock, saved
//! atomically, then the geometry of every later motion and of the monitor is the new one.
//!
//! Only the coordinates change: each drive keeps its count, so the cable lengths stay what they were and
//! the position computed from them moves, as on a real robot whose anchors were re-measured. The simulator
//! does the same (its cables keep their lengths; the simulated platform is where those lengths put it).

use super::error::{invalid, turning, MotionError};
use super::handle::MotionHandle;
use cablebot_app::wire::{MotionName, Said};
use cablebot_shared::{coil_name, GeometryError, SuspendedDesign, Vec3};

/// Two coils closer than this are one point: two cables cannot leave from it.
const MIN_COIL_DISTANCE_M: f64 = 0.01;
/// Seen from above, the coils must span at least this area (m²): otherwise they lie on one vertical plane
/// (a line in plan) and no platform can hang between them.
const MIN_FOOTPRINT_M2: f64 = 1e-4;

/// The coil coordinates, edited.
#[derive(Clone)]
pub struct Coordinates {
    handle: MotionHandle,
}

impl Coordinates {
    pub(super) fn new(handle: MotionHandle) -> Self {
        Self { handle }
    }

    /// Replaces the coil coordinates (metres, one `[x, y, z]` per coil, in coil order). Refused without
    /// changing anything when a value or the layout is wrong, or while a motion runs.
    pub async fn set(&self, coils: &[[f64; 3]]) -> Result<(), MotionError> {
        let handle = &self.handle;
        let points = check_points(coils, handle.coil_count())?;
        let mut robot = handle.config().get().robot;
        check_above_floor(&points, robot.limits.floor_z_m)?;
        let held = handle.exclusive(MotionName::ChangeCoils)?;
        if let Some(coil) = handle.coils().iter().find(|coil| coil.drive.status().moving) {
            return Err(turning(coil));
        }
        robot.coils = points;
        let design = SuspendedDesign::new(robot.clone()).map_err(layout_error)?;
        handle.config().update(|config| config.robot = robot)?;
        handle.replace_design(&held, design);
        handle.publish_state();
        tracing::info!(coils = ?coils, "coil coordinates changed");
        Ok(())
    }
}

/// One finite point per coil, no two at the same place, not all on one vertical plane.
fn check_points(coils: &[[f64; 3]], expected: usize) -> Result<Vec<Vec3>, MotionError> {
    if coils.len() != expected {
        let names: Vec<String> = (0..expected).map(|i| coil_name(i).to_string()).collect();
        return Err(invalid(
            "coils",
            format!(
                "has {} entries; this robot has {expected} coils ({}), one [x, y, z] each",
                coils.len(),
                names.join(", ")
            ),
        ));
    }
    let mut points: Vec<Vec3> = Vec::with_capacity(coils.len());
    for (i, c) in coils.iter().enumerate() {
        for (axis, value) in ["x", "y", "z"].iter().zip(c) {
            if !value.is_finite() {
                return Err(invalid(
                    &format!("coils[{i}]"),
                    format!("{axis} = {value} is not a finite number of metres"),
                ));
            }
        }
        let point = Vec3::new(c[0], c[1], c[2]);
        if let Some(j) = points.iter().position(|p| (p - point).norm() < MIN_COIL_DISTANCE_M) {
            return Err(invalid(
                &format!("coils[{i}]"),
                Said::CoilsTooClose {
                    coil: coil_name(i).to_string(),
                    other: coil_name(j).to_string(),
                    min_cm: MIN_COIL_DISTANCE_M * 100.0,
                },
            ));
        }
        points.push(point);
    }
    if footprint(&points) < MIN_FOOTPRINT_M2 {
        return Err(invalid("coils", Said::CoilsOnALine));
    }
    Ok(points)
}

/// A cable leaves its coil downwards to the platform: a coil at or below the floor holds nothing up (usually
/// a height typed with the wrong sign, or in centimetres from the ceiling).
fn check_above_floor(points: &[Vec3], floor_z_m: f64) -> Result<(), MotionError> {
    match points.iter().position(|p| p.z <= floor_z_m) {
        Some(i) => Err(invalid(
            &format!("coils[{i}]"),
            Said::CoilBelowFloor {
                coil: coil_name(i).to_string(),
                z_m: points[i].z,
                floor_m: floor_z_m,
            },
        )),
        None => Ok(()),
    }
}

/// The largest triangle the coils make seen from above (m²).
fn footprint(points: &[Vec3]) -> f64 {
    let mut best = 0.0_f64;
    for (a, pa) in points.iter().enumerate() {
        for (b, pb) in points.iter().enumerate().skip(a + 1) {
            for pc in points.iter().skip(b + 1) {
                let (u, v) = (pb - pa, pc - pa);
                best = best.max((u.x * v.y - u.y * v.x).abs() / 2.0);
            }
        }
    }
    best
}

/// A geometry refusal of the new layout, naming the coil when the geometry names one (`coil C.z`).
fn layout_error(error: GeometryError) -> MotionError {
    let field = match &error {
        GeometryError::NonFinite { field } | GeometryError::OutOfRange { field, .. } => field
            .strip_prefix("coil ")
            .and_then(|rest| rest.chars().next())
            .filter(char::is_ascii_uppercase)
            .map(|letter| format!("coils[{}]", letter as usize - 'A' as usize)),
        _ => None,
    };
    invalid(&field.unwrap_or_else(|| "coils".into()), Said::Geometry { error })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f64; 3]; 4] = [[0.0, 0.0, 2.0], [3.0, 0.0, 2.0], [3.0, 3.0, 2.0], [0.0, 3.0, 2.0]];

    fn field(result: Result<Vec<Vec3>, MotionError>) -> String {
        match result {
            Err(MotionError::Invalid { field, .. }) => field,
            other => panic!("expected a refusal, got {other:?}"),
        }
    }

    #[test]
    fn a_square_is_accepted_and_bad_layouts_name_the_coil() {
        assert_eq!(check_points(&SQUARE, 4).map(|p| p.len()).ok(), Some(4));
        assert_eq!(field(check_points(&SQUARE[..3], 4)), "coils");
        let mut nan = SQUARE;
        nan[2][1] = f64::NAN;
        assert_eq!(field(check_points(&nan, 4)), "coils[2]");
        let mut duplicate = SQUARE;
        duplicate[3] = [3.0, 3.0, 2.005];
        assert_eq!(field(check_points(&duplicate, 4)), "coils[3]");
        let wall = [[0.0, 0.0, 2.0], [3.0, 0.0, 2.0], [3.0, 0.0, 1.0], [0.0, 0.0, 1.0]];
        assert_eq!(field(check_points(&wall, 4)), "coils");
    }

    #[test]
    fn a_coil_on_or_below_the_floor_is_refused_naming_it() {
        let points = check_points(&SQUARE, 4).unwrap();
        assert!(check_above_floor(&points, 0.0).is_ok());
        let mut low = SQUARE;
        low[1][2] = -2.0;
        let points = check_points(&low, 4).unwrap();
        assert!(
            matches!(check_above_floor(&points, 0.0), Err(MotionError::Invalid { ref field, .. }) if field == "coils[1]")
        );
    }

    #[test]
    fn a_geometry_error_about_one_coil_names_it() {
        let error = layout_error(GeometryError::OutOfRange {
            field: "coil C.z".into(),
            value: 1e9,
            min: -1e3,
            max: 1e3,
        });
        assert!(
            matches!(error, MotionError::Invalid { ref field, .. } if field == "coils[2]"),
            "{error:?}"
        );
    }
}
