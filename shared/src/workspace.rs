//! The workspace check: may the platform be sent to this target? Each refusal names the rule, the cable
//! and the numbers.

use serde::{Deserialize, Serialize};

use crate::error::GeometryError;
use crate::fk::sigma_min_at;
use crate::per_cable::PerCable;
use crate::point::{coil_name, finite_point, Vec3, TARGET};
use crate::refusal::Refusal;
use crate::statics::{distribute, StaticsConfig, StaticsReport};
use crate::winch::WinchModel;

/// Where the platform may go, besides the winch ranges and tension bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorkspaceLimits {
    /// The platform must stay at least this far below every coil, metres (default 0.15). Near the coil
    /// plane tensions explode and 1 mm of length error moves the platform by centimetres.
    pub min_below_coils_m: f64,
    /// Lowest allowed platform height (the floor), metres (default 0).
    pub floor_z_m: f64,
}

impl Default for WorkspaceLimits {
    fn default() -> Self {
        Self {
            min_below_coils_m: 0.15,
            floor_z_m: 0.0,
        }
    }
}

/// What an accepted target needs: lengths, the tensions, and the conditioning there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Accepted {
    /// Cable lengths lᵢ = |p − aᵢ| (m).
    pub lengths_m: PerCable<f64>,
    /// Statics at the target.
    pub statics: StaticsReport,
    /// σ_min(J) at the target: 1 mm of length error moves the platform up to ≈ 1/σ_min mm.
    pub sigma_min: f64,
}

fn invalid(e: GeometryError) -> Refusal {
    match e {
        GeometryError::Refused(r) => r,
        other => Refusal::InvalidTarget {
            reason: other.to_string().into(),
        },
    }
}

/// Checks a target p in order: finite; z ≥ floor; a_z − p_z ≥ h_min for every coil; l_min ≤ |p − aᵢ| ≤ l_max
/// for every winch; some equilibrium Σ tᵢuᵢ = m·g·e_z has every tᵢ ≥ t_min (taut) and every tᵢ ≤ t_max.
/// Returns the first rule broken.
pub fn check_target(
    coils: &[Vec3],
    winches: &[WinchModel],
    statics: &StaticsConfig,
    limits: &WorkspaceLimits,
    p: &Vec3,
) -> Result<Accepted, Refusal> {
    finite_point(TARGET, p).map_err(invalid)?;
    if p.z < limits.floor_z_m {
        return Err(Refusal::BelowFloor {
            z_m: p.z,
            floor_m: limits.floor_z_m,
        });
    }
    for (i, a) in coils.iter().enumerate() {
        let below = a.z - p.z;
        if below < limits.min_below_coils_m {
            return Err(Refusal::TooCloseToCoils {
                cable: coil_name(i),
                below_m: below,
                min_m: limits.min_below_coils_m,
            });
        }
    }
    let lengths = PerCable::from_fn(coils.len(), |i| (p - coils[i]).norm());
    for (i, (l, w)) in lengths.iter().zip(winches).enumerate() {
        if *l > w.max_length_m {
            return Err(Refusal::CableTooLong {
                cable: coil_name(i),
                needed_m: *l,
                max_m: w.max_length_m,
            });
        }
        if *l < w.min_length_m {
            return Err(Refusal::CableTooShort {
                cable: coil_name(i),
                needed_m: *l,
                min_m: w.min_length_m,
            });
        }
    }
    let units = PerCable::from_fn(coils.len(), |i| (coils[i] - p) / lengths[i]);
    let report =
        distribute(&units, statics.weight_n(), statics.min_tension_n, statics.max_tension_n).map_err(invalid)?;
    if !report.can_be_taut {
        return Err(Refusal::Slack {
            cable: coil_name(report.slackest_cable),
            best_n: report.best_min_tension_n.unwrap_or(0.0),
            min_n: statics.min_tension_n,
        });
    }
    if !report.feasible {
        return Err(Refusal::TensionTooHigh {
            cable: coil_name(report.tightest_cable),
            needed_n: report.least_max_tension_n.unwrap_or(f64::MAX),
            max_n: statics.max_tension_n,
        });
    }
    Ok(Accepted {
        lengths_m: lengths,
        statics: report,
        sigma_min: sigma_min_at(coils, p),
    })
}
