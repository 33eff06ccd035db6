//! The frame (metres, z up, floor at z = 0), points, and the names of the coils (A, B, C, …).

use nalgebra::Vector3;

use crate::error::GeometryError;

/// A point or a vector in the robot frame: metres, z up, floor at z = 0.
pub type Vec3 = Vector3<f64>;

/// Fewest coils a robot design may have.
pub const MIN_COILS: usize = 3;
/// Most coils a robot design may have.
pub const MAX_COILS: usize = 8;

/// Shorthand for `Vec3::new(x, y, z)`.
pub fn vec3(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The name of coil (and cable) number `i`, counting from 0: A, B, C, …
pub fn coil_name(i: usize) -> char {
    const NAMES: &[u8; 26] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZ";
    NAMES.get(i).map_or('?', |&b| b as char)
}

/// The field names used when a point is checked (`[x, y, z]`).
pub type PointFields = [&'static str; 3];

/// Field names for a target point.
pub const TARGET: PointFields = ["target.x", "target.y", "target.z"];
/// Field names for a start point.
pub const START: PointFields = ["start.x", "start.y", "start.z"];

/// Largest coordinate magnitude accepted anywhere (1000 km): beyond it squares of distances lose meaning.
pub const COORD_LIMIT_M: f64 = 1.0e6;

/// `Ok(p)` if all three coordinates are finite and within ±[`COORD_LIMIT_M`], otherwise the error naming
/// the first bad one.
pub fn finite_point(fields: PointFields, p: &Vec3) -> Result<Vec3, GeometryError> {
    for (k, name) in fields.iter().enumerate() {
        check_coordinate(p[k], || (*name).into())?;
    }
    Ok(*p)
}

fn check_coordinate(v: f64, name: impl FnOnce() -> std::borrow::Cow<'static, str>) -> Result<(), GeometryError> {
    if !v.is_finite() {
        return Err(GeometryError::NonFinite { field: name() });
    }
    if v.abs() > COORD_LIMIT_M {
        return Err(GeometryError::OutOfRange {
            field: name(),
            value: v,
            min: -COORD_LIMIT_M,
            max: COORD_LIMIT_M,
        });
    }
    Ok(())
}

/// Name of coordinate `k` (0, 1, 2) of coil `i`, e.g. `coil C.z`.
pub fn coil_field(i: usize, k: usize) -> String {
    let axis = ['x', 'y', 'z'].get(k).copied().unwrap_or('?');
    format!("coil {}.{}", coil_name(i), axis)
}

/// Checks a coil list: 3 ≤ N ≤ 8 and every coordinate finite.
pub fn check_coils(coils: &[Vec3]) -> Result<(), GeometryError> {
    if !(MIN_COILS..=MAX_COILS).contains(&coils.len()) {
        return Err(GeometryError::CoilCount {
            got: coils.len(),
            min: MIN_COILS,
            max: MAX_COILS,
        });
    }
    for (i, c) in coils.iter().enumerate() {
        for k in 0..3 {
            check_coordinate(c[k], || coil_field(i, k).into())?;
        }
    }
    Ok(())
}
