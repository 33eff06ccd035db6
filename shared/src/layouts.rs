//! Reference coil layouts (metres, z up). Coils are labelled A, B, C, D counter-clockwise seen from above.

use crate::point::{vec3, Vec3};

/// SQUARE: a 3 m × 3 m square, all coils 2 m high (coplanar, the usual classroom case):
/// A (0, 0, 2), B (3, 0, 2), C (3, 3, 2), D (0, 3, 2).
pub fn square() -> [Vec3; 4] {
    [
        vec3(0.0, 0.0, 2.0),
        vec3(3.0, 0.0, 2.0),
        vec3(3.0, 3.0, 2.0),
        vec3(0.0, 3.0, 2.0),
    ]
}

/// TILTED: the same square with coil heights 1.90 / 2.05 / 2.20 / 1.95 m.
pub fn tilted() -> [Vec3; 4] {
    [
        vec3(0.0, 0.0, 1.90),
        vec3(3.0, 0.0, 2.05),
        vec3(3.0, 3.0, 2.20),
        vec3(0.0, 3.0, 1.95),
    ]
}

/// Default home point of the platform: the centre of the square, 1 m above the floor.
pub fn default_home() -> Vec3 {
    vec3(1.5, 1.5, 1.0)
}
