//! Why a target was refused: the rule, the cable and the numbers. A leaf of its own, below both the workspace
//! check that makes these refusals and the geometry error that carries them.

use std::borrow::Cow;

use thiserror::Error;

crate::tagged_enum! {
    #[serde(rename_all = "PascalCase")]
    /// Why a target was refused.
    #[derive(Debug, Clone, PartialEq, Error)]
    #[non_exhaustive]
    pub enum Refusal {
        /// The target is not made of finite numbers of sensible size.
        #[error("the target is not valid: {reason}")]
        InvalidTarget {
            /// Which coordinate and why.
            reason: Cow<'static, str>,
        },
        /// The target is below the floor.
        #[error("the target is {z_m:.3} m high, below the floor at {floor_m:.3} m")]
        BelowFloor {
            /// Target height.
            z_m: f64,
            /// Floor height.
            floor_m: f64,
        },
        /// The target is too close below (or above) a coil.
        #[error(
            "the target is only {below_m:.3} m below coil {cable}; keep at least {min_m:.3} m (near the \
             coils the cables pull sideways, tensions explode and the robot is imprecise)"
        )]
        TooCloseToCoils {
            /// The coil.
            cable: char,
            /// How far below that coil the target is (negative: above it).
            below_m: f64,
            /// The required distance.
            min_m: f64,
        },
        /// A cable would have to be longer than its winch holds.
        #[error("cable {cable} would need {needed_m:.2} m, the winch holds {max_m:.2} m")]
        CableTooLong {
            /// The cable.
            cable: char,
            /// Length needed.
            needed_m: f64,
            /// Longest length of that winch.
            max_m: f64,
        },
        /// A cable would have to be shorter than its winch allows.
        #[error("cable {cable} would need only {needed_m:.3} m, less than the winch's minimum {min_m:.3} m")]
        CableTooShort {
            /// The cable.
            cable: char,
            /// Length needed.
            needed_m: f64,
            /// Shortest length of that winch.
            min_m: f64,
        },
        /// No equilibrium keeps every cable taut.
        #[error(
            "cable {cable} would go slack: at best it gets {best_n:.2} N and a taut cable needs {min_n:.2} N \
             (is the target outside the area between the coils?)"
        )]
        Slack {
            /// The cable that goes slack first.
            cable: char,
            /// Its tension in the best distribution (N); 0 when no equilibrium exists at all.
            best_n: f64,
            /// The least tension for a taut cable (N).
            min_n: f64,
        },
        /// Every equilibrium overloads a cable.
        #[error("cable {cable} would need at least {needed_n:.2} N, more than the allowed {max_n:.2} N")]
        TensionTooHigh {
            /// The most loaded cable.
            cable: char,
            /// Its tension in the least-loaded distribution (N).
            needed_n: f64,
            /// Allowed maximum (N).
            max_n: f64,
        },
    }
}
