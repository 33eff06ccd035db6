//! The pose proposer: poses spread over the reachable workspace and well conditioned, deterministic.
//!
//! Candidates lie on a grid over the coils' horizontal bounding box and from the floor up to the lowest
//! coil; a candidate is kept when the design's workspace check accepts it and σ_min(J) ≥ the threshold.
//! The first pose is the design's home (the known point of a calibration); each next one is the candidate
//! farthest from all chosen ones (farthest-point sampling), so the poses cover the workspace evenly.

use serde::{Deserialize, Serialize};

use crate::design::RobotDesign;
use crate::error::{positive, GeometryError};
use crate::point::Vec3;

/// Grid points per horizontal axis.
const GRID_XY: usize = 15;
/// Grid points vertically.
const GRID_Z: usize = 8;
/// Default σ_min(J) threshold: 1 mm of length error moves the platform by at most 2.5 mm.
pub const DEFAULT_MIN_SIGMA: f64 = 0.4;

/// One proposed pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProposedPose {
    /// Where to send the platform (m).
    pub position: Vec3,
    /// σ_min(J) there.
    pub sigma_min: f64,
    /// Whether this is the design's home (record its known position).
    pub is_home: bool,
}

/// `count` poses for a calibration: home first (if it passes the check and the threshold), then the
/// farthest-point sequence of reachable candidates with σ_min ≥ `min_sigma`. Refuses a count below 1 or
/// above the number of good candidates (a [`GeometryError::WrongCount`] saying how many exist).
pub fn propose_poses(
    design: &dyn RobotDesign,
    count: usize,
    min_sigma: f64,
) -> Result<Vec<ProposedPose>, GeometryError> {
    positive("minimum σ_min", min_sigma)?;
    let coils = design.coils();
    let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    for c in coils {
        lo = lo.inf(c);
        hi = hi.sup(c);
    }
    let top = lo.z;
    let good = |p: Vec3| -> Option<ProposedPose> {
        let accepted = design.check(&p).ok()?;
        (accepted.sigma_min >= min_sigma).then_some(ProposedPose {
            position: p,
            sigma_min: accepted.sigma_min,
            is_home: false,
        })
    };
    let mut candidates = Vec::new();
    for iz in 0..GRID_Z {
        let z = top * (iz as f64 + 0.5) / GRID_Z as f64;
        for ix in 0..GRID_XY {
            for iy in 0..GRID_XY {
                let fx = (ix as f64 + 0.5) / GRID_XY as f64;
                let fy = (iy as f64 + 0.5) / GRID_XY as f64;
                let p = Vec3::new(lo.x + fx * (hi.x - lo.x), lo.y + fy * (hi.y - lo.y), z);
                candidates.extend(good(p));
            }
        }
    }
    let home = design.home();
    let mut chosen: Vec<ProposedPose> = Vec::with_capacity(count);
    if let Some(mut h) = good(home) {
        h.is_home = true;
        chosen.push(h);
    }
    let available = candidates.len() + chosen.len();
    if count == 0 || count > available {
        return Err(GeometryError::WrongCount {
            what: "well-conditioned reachable poses (grid candidates that pass)".into(),
            expected: count,
            got: available,
        });
    }
    let mut nearest: Vec<f64> = candidates
        .iter()
        .map(|c| {
            chosen
                .iter()
                .map(|s| (s.position - c.position).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    while chosen.len() < count {
        let Some((k, _)) = nearest.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) else {
            break;
        };
        let next = candidates[k];
        chosen.push(next);
        for (d, c) in nearest.iter_mut().zip(&candidates) {
            *d = d.min((c.position - next.position).norm());
        }
    }
    Ok(chosen)
}
