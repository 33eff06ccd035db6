//! The suspended N-cable point-mass robot (3 ≤ N ≤ 8, 4 by default): coils above, a small platform
//! hanging below, held by gravity and the cables.

use serde::{Deserialize, Serialize};

use crate::design::RobotDesign;
use crate::error::GeometryError;
use crate::fk::{sigma_min_at, ForwardSolution, ForwardSolver};
use crate::layouts;
use crate::point::{finite_point, Vec3};
use crate::refusal::Refusal;
use crate::slack::{lowest_point_in_balls, SlackAwareSolution};
use crate::statics::{statics, StaticsConfig, StaticsReport};
use crate::winch::WinchModel;
use crate::workspace::{check_target, Accepted, WorkspaceLimits};

/// Everything that describes one suspended robot; the server stores it and the UI edits it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SuspendedConfig {
    /// Coil exit points aᵢ, A first, counter-clockwise seen from above.
    pub coils: Vec<Vec3>,
    /// One winch per coil.
    pub winches: Vec<WinchModel>,
    /// Platform mass and tension bounds.
    pub statics: StaticsConfig,
    /// Floor and distance below the coils.
    pub limits: WorkspaceLimits,
    /// Home (rest) point of the platform.
    pub home: Vec3,
}

impl Default for SuspendedConfig {
    /// The SQUARE layout (3 m × 3 m at 2 m) with default winches, home at (1.5, 1.5, 1.0).
    fn default() -> Self {
        Self::with_coils(layouts::square().to_vec())
    }
}

impl SuspendedConfig {
    /// Default winches, statics and limits for the given coils; home under the coils' centroid, 1 m
    /// below the lowest coil.
    pub fn with_coils(coils: Vec<Vec3>) -> Self {
        let n = coils.len().max(1) as f64;
        let centroid = coils.iter().fold(Vec3::zeros(), |s, c| s + c) / n;
        let lowest = coils.iter().map(|c| c.z).fold(f64::INFINITY, f64::min);
        let home = Vec3::new(centroid.x, centroid.y, lowest - 1.0);
        Self {
            winches: vec![WinchModel::default(); coils.len()],
            coils,
            statics: StaticsConfig::default(),
            limits: WorkspaceLimits::default(),
            home,
        }
    }
}

/// A validated suspended robot, ready for fast queries.
#[derive(Debug, Clone, PartialEq)]
pub struct SuspendedDesign {
    config: SuspendedConfig,
    fk: ForwardSolver,
}

impl SuspendedDesign {
    /// Validates the configuration (3 ≤ N ≤ 8 finite coils not all on one line, one valid winch per
    /// coil, sane statics and limits, finite home) and prepares forward kinematics.
    pub fn new(config: SuspendedConfig) -> Result<Self, GeometryError> {
        let fk = ForwardSolver::new(&config.coils)?;
        if config.winches.len() != config.coils.len() {
            return Err(GeometryError::WrongCount {
                what: "winches (one per coil)".into(),
                expected: config.coils.len(),
                got: config.winches.len(),
            });
        }
        for (i, w) in config.winches.iter().enumerate() {
            w.validate(i)?;
        }
        config.statics.validate()?;
        let lim = &config.limits;
        if !lim.min_below_coils_m.is_finite() || lim.min_below_coils_m < 0.0 {
            return Err(GeometryError::OutOfRange {
                field: "minimum distance below the coils".into(),
                value: lim.min_below_coils_m,
                min: 0.0,
                max: f64::INFINITY,
            });
        }
        if !lim.floor_z_m.is_finite() {
            return Err(GeometryError::non_finite("limits.floor_z_m (the floor height)"));
        }
        finite_point(["home.x", "home.y", "home.z"], &config.home)?;
        Ok(Self { config, fk })
    }

    /// The configuration it was built from.
    pub fn config(&self) -> &SuspendedConfig {
        &self.config
    }
}

impl RobotDesign for SuspendedDesign {
    fn name(&self) -> String {
        format!("suspended, {} cables", self.config.coils.len())
    }

    fn coils(&self) -> &[Vec3] {
        &self.config.coils
    }

    fn winches(&self) -> &[WinchModel] {
        &self.config.winches
    }

    fn home(&self) -> Vec3 {
        self.config.home
    }

    fn forward(&self, lengths: &[f64]) -> Result<ForwardSolution, GeometryError> {
        self.fk.solve(lengths)
    }

    fn forward_slack_aware(&self, lengths: &[f64]) -> Result<SlackAwareSolution, GeometryError> {
        lowest_point_in_balls(&self.config.coils, lengths)
    }

    fn statics(&self, p: &Vec3) -> Result<StaticsReport, GeometryError> {
        statics(&self.config.coils, p, &self.config.statics)
    }

    fn check(&self, p: &Vec3) -> Result<Accepted, Refusal> {
        check_target(
            &self.config.coils,
            &self.config.winches,
            &self.config.statics,
            &self.config.limits,
            p,
        )
    }

    fn sigma_min(&self, p: &Vec3) -> f64 {
        sigma_min_at(&self.config.coils, p)
    }
}
