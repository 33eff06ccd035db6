//! cablebot's geometry layer: pure functions from coil positions and cable lengths to points, and back.
//!
//! Frame: metres, z up, floor at z = 0; coils (cable exit points) are named A, B, C, … counter-clockwise
//! seen from above. No I/O, no async: the same code runs in the server and, compiled to WASM, in the
//! browser. Every fallible function returns a [`GeometryError`] (or a workspace [`Refusal`]) that names
//! the quantity and the reason.

pub mod calibration;
pub mod design;
pub mod error;
pub mod fk;
pub mod ik;
pub mod layouts;
pub mod linalg;
pub mod mds;
pub mod motion_curves;
pub mod pairs;
pub mod per_cable;
pub mod planner;
pub mod point;
pub mod profile;
pub mod program_steps;
pub mod reactive;
pub mod refusal;
pub mod sensors;
pub mod slack;
pub mod small_lp;
pub mod spheres;
pub mod statics;
pub mod suspended;
pub mod tagged;
pub mod trilateration;
pub mod trilateration_report;
pub mod winch;
pub mod workspace;

pub use calibration::{
    calibrate, propose_poses, CalibrationData, CalibrationOptions, CalibrationPose, CalibrationReport,
    CalibrationThresholds, CalibrationVerdict, CoilUncertainty, DrumRadiusFit, FittedValue, HeightPrior, KnownPosition,
    PoseFit, PriorResidual, ProposedPose, TapeDistance,
};
pub use design::RobotDesign;
pub use error::GeometryError;
pub use fk::{forward_kinematics, ForwardSolution, ForwardSolver};
pub use ik::{cable_length, cable_lengths, motor_orders, motor_steps};
pub use per_cable::PerCable;
pub use planner::{continuous_run, LinePlan, LinePlanSummary, MotionLimits, Setpoint, SingleCableMove};
pub use point::{coil_name, vec3, Vec3, MAX_COILS, MIN_COILS};
pub use refusal::Refusal;
pub use slack::{lowest_point_in_balls, SlackAwareSolution};
pub use statics::{statics, StaticsConfig, StaticsReport, TensionInterval};
pub use suspended::{SuspendedConfig, SuspendedDesign};
pub use trilateration::{
    trilaterate, trilaterate_n, trilaterate_with_heights, PairResidual, TetraDistances, Trilateration,
    TrilaterationOptions,
};
pub use trilateration_report::{
    coplanarity, trilateration_report, CoilSensitivity, Coplanarity, TrilaterationReport, DEFAULT_TAPE_ERROR_M,
    MIRROR_CONVENTION,
};
pub use winch::{Direction, WinchModel, PHIDGET_COUNTS_PER_TURN, SEED_DRUM_RADIUS_M, SEED_HOME_LENGTH_M};
pub use workspace::{check_target, Accepted, WorkspaceLimits};
