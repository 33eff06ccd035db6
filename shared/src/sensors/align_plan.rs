//! The guided "align" run: small moves out and back along the robot's x, then along its y, from where the
//! platform is. Pure: it gives the targets, each checked against the workspace (and mirrored to −x or −y
//! if the + side is refused); the server plans and runs them as ordinary checked moves.
//!
//! Default size 5 cm: at the default limits (0.10 m/s, 0.20 m/s²) a move of v²/a = 5 cm is the shortest
//! that reaches the full acceleration, so each move gives 0.5 s of speeding up and 0.5 s of braking: about
//! 240 pairs at 60 Hz over the run, well above [`AlignOptions::min_pairs`](super::AlignOptions).

use serde::{Deserialize, Serialize};

use crate::design::RobotDesign;
use crate::error::{positive, GeometryError};
use crate::point::{finite_point, Vec3, START};

/// Default length of each align move (m).
pub const DEFAULT_ALIGN_DISTANCE_M: f64 = 0.05;

/// Longest align move accepted (m): the run is meant to be small.
pub const MAX_ALIGN_DISTANCE_M: f64 = 0.20;

/// The robot axis a move runs along.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AlignAxis {
    /// Along x.
    X,
    /// Along y.
    Y,
}

/// One move of the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AlignMove {
    /// Along which axis.
    pub axis: AlignAxis,
    /// Where to go (m).
    pub target: Vec3,
}

/// The four moves from `start`: out along x and back, out along y and back, each `distance_m` long.
/// Refuses a distance that is not in (0, [`MAX_ALIGN_DISTANCE_M`]], a start or a target (on both sides)
/// the workspace refuses.
pub fn align_moves(design: &dyn RobotDesign, start: &Vec3, distance_m: f64) -> Result<Vec<AlignMove>, GeometryError> {
    finite_point(START, start)?;
    positive("align distance", distance_m)?;
    if distance_m > MAX_ALIGN_DISTANCE_M {
        return Err(GeometryError::OutOfRange {
            field: "align distance".into(),
            value: distance_m,
            min: 0.0,
            max: MAX_ALIGN_DISTANCE_M,
        });
    }
    design.check(start)?;
    let mut moves = Vec::with_capacity(4);
    for (axis, unit) in [(AlignAxis::X, Vec3::x()), (AlignAxis::Y, Vec3::y())] {
        let plus = start + unit * distance_m;
        let target = match design.check(&plus) {
            Ok(_) => plus,
            Err(refused) => {
                let minus = start - unit * distance_m;
                design.check(&minus).map_err(|_| refused)?;
                minus
            }
        };
        moves.push(AlignMove { axis, target });
        moves.push(AlignMove { axis, target: *start });
    }
    Ok(moves)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::point::vec3;
    use crate::suspended::{SuspendedConfig, SuspendedDesign};

    fn design() -> SuspendedDesign {
        SuspendedDesign::new(SuspendedConfig::default()).unwrap()
    }

    #[test]
    fn out_and_back_along_x_then_y() {
        let d = design();
        let p = vec3(1.4, 1.6, 0.9);
        let m = align_moves(&d, &p, 0.05).unwrap();
        let want = [
            (AlignAxis::X, vec3(1.45, 1.6, 0.9)),
            (AlignAxis::X, p),
            (AlignAxis::Y, vec3(1.4, 1.65, 0.9)),
            (AlignAxis::Y, p),
        ];
        assert_eq!(m.len(), 4);
        for (got, (axis, target)) in m.iter().zip(want) {
            assert_eq!(got.axis, axis);
            assert!((got.target - target).norm() < 1e-12, "{got:?}");
        }
    }

    #[test]
    fn near_the_edge_it_moves_the_other_way() {
        let d = design();
        // March along +x from the centre to the first point whose +5 cm neighbour the workspace refuses.
        let mut p = vec3(1.5, 1.5, 1.0);
        while d.check(&(p + Vec3::x() * 0.05)).is_ok() && p.x < 3.0 {
            p.x += 0.001;
        }
        assert!(d.check(&p).is_ok() && d.check(&(p - Vec3::x() * 0.05)).is_ok(), "{p:?}");
        let m = align_moves(&d, &p, 0.05).unwrap();
        assert!((m[0].target - (p - Vec3::x() * 0.05)).norm() < 1e-12, "{:?}", m[0]);
    }

    #[test]
    fn bad_sizes_and_starts_are_refused_by_name() {
        let d = design();
        let p = vec3(1.5, 1.5, 1.0);
        for bad in [0.0, -0.01, f64::NAN] {
            let e = align_moves(&d, &p, bad).unwrap_err();
            assert!(e.to_string().contains("align distance"), "{e}");
        }
        let e = align_moves(&d, &p, 0.5).unwrap_err();
        assert!(matches!(e, GeometryError::OutOfRange { .. }), "{e}");
        let e = align_moves(&d, &vec3(1.5, 1.5, 1.95), 0.05).unwrap_err();
        assert!(matches!(e, GeometryError::Refused(_)), "{e}");
        let e = align_moves(&d, &vec3(f64::INFINITY, 1.5, 1.0), 0.05).unwrap_err();
        assert!(e.to_string().contains("start.x"), "{e}");
    }
}
