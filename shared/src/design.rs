//! `RobotDesign`: the one interface between a robot's geometry and the rest of cablebot.
//!
//! The suspended N-cable robot ([`crate::suspended::SuspendedDesign`]) is one implementation; another
//! design (e.g. a 2-cable planar plotter) is a new module implementing this trait, not a branch in the
//! 4-cable code. The trait is object safe: `Arc<dyn RobotDesign>` works.

use std::fmt::Debug;

use crate::error::GeometryError;
use crate::fk::ForwardSolution;
use crate::ik;
use crate::per_cable::PerCable;
use crate::point::Vec3;
use crate::refusal::Refusal;
use crate::slack::SlackAwareSolution;
use crate::statics::StaticsReport;
use crate::winch::WinchModel;
use crate::workspace::Accepted;

/// The geometry of one cable robot.
pub trait RobotDesign: Debug + Send + Sync {
    /// A short name for the UI, e.g. `"suspended, 4 cables"`.
    fn name(&self) -> String;

    /// Cable exit points aᵢ (the coils), A first.
    fn coils(&self) -> &[Vec3];

    /// One winch model per cable.
    fn winches(&self) -> &[WinchModel];

    /// The platform's home (rest) point.
    fn home(&self) -> Vec3;

    /// Number of cables N.
    fn cable_count(&self) -> usize {
        self.coils().len()
    }

    /// Inverse kinematics: cable lengths lᵢ = |p − aᵢ| for platform point p.
    fn inverse(&self, p: &Vec3) -> Result<PerCable<f64>, GeometryError> {
        ik::cable_lengths(self.coils(), p)
    }

    /// Motor orders for lengths: ρᵢ = round((lᵢ − l₀)/(2πr)·N) (or the build-up model).
    fn motor_orders(&self, lengths: &[f64]) -> Result<PerCable<i64>, GeometryError> {
        ik::motor_orders(self.winches(), lengths)
    }

    /// Forward kinematics: the least-squares point for N lengths, its residual and conditioning.
    fn forward(&self, lengths: &[f64]) -> Result<ForwardSolution, GeometryError>;

    /// Where the platform hangs when the lengths disagree, and which cables are slack.
    fn forward_slack_aware(&self, lengths: &[f64]) -> Result<SlackAwareSolution, GeometryError>;

    /// Cable tensions at p.
    fn statics(&self, p: &Vec3) -> Result<StaticsReport, GeometryError>;

    /// The workspace check of a target.
    fn check(&self, p: &Vec3) -> Result<Accepted, Refusal>;

    /// σ_min(J) at p (conditioning: small means weak and imprecise).
    fn sigma_min(&self, p: &Vec3) -> f64;
}
