//! The robot's configuration file: what the server must remember across restarts.

mod file;
mod phidget;
pub mod sequences;

pub use cablebot_app::wire::{SavedPosition, SavedProgram};
pub use file::{ConfigError, ConfigStore};
pub use phidget::PhidgetConfig;
pub use sequences::{Migrated, Sequence};

use cablebot_shared::{MotionLimits, RobotDesign, SuspendedConfig, SuspendedDesign, Vec3, WinchModel};
use serde::{Deserialize, Serialize};

/// Everything cablebot keeps in its TOML file. Unknown keys are refused, so a typo is reported, not ignored.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// Language of the interface for a first visit: `en` or `fr`.
    pub language: Language,
    /// Coil coordinates (metres, z up), one winch model per coil, platform mass, workspace limits, home.
    pub robot: SuspendedConfig,
    /// Speed and acceleration limits of the platform and of each cable.
    pub motion: MotionLimits,
    /// Positions saved with "Save!", in the order they were saved.
    pub positions: Vec<SavedPosition>,
    /// Where the stepper boards are plugged (`--backend phidget`).
    pub phidget: PhidgetConfig,
    /// The phone on the platform: which samples are accepted, the bump, tilt and shake thresholds, the
    /// alignment's checks and the history kept (`[platform.limits]`, `[platform.detector]`, …).
    pub platform: cablebot_shared::sensors::SensorConfig,
    /// Cable lengths (metres) when the server last saw the robot, so a restart can offer to restore them.
    pub last_lengths: Option<Vec<f64>>,
    /// The sequences of a file an older version wrote (`[[sequences]]`): read, then made programs when the
    /// file is opened (`sequences::migrate`), never written.
    #[serde(skip_serializing)]
    pub sequences: Vec<Sequence>,
    /// The programs (`[[programs]]`, docs/REACTIVE.md) — text or steps — in the order they were saved.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub programs: Vec<SavedProgram>,
    /// The teacher's PIN, stored as typed. Absent: demo mode, everyone may drive.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub teacher_pin: Option<String>,
    /// The calibrations an applied self-calibration replaced, oldest first (`POST /api/calibration/undo`
    /// restores the last one).
    pub calibration_history: Vec<CalibrationHistoryEntry>,
    /// Other origins whose pages may command the robot, beside its own (a reverse proxy's
    /// `https://robot.school.example`); their hosts are allowed names too.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub allowed_origins: Vec<String>,
    /// Other names the robot answers to (`Host`), beside its addresses, `localhost` and its host name.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub allowed_hosts: Vec<String>,
    /// Serve HTTPS too (with a certificate the server makes itself), for the platform phone's motion sensors;
    /// `--tls true|false` overrides it (crate::tls).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub tls: bool,
}

/// Most earlier calibrations the file keeps; older ones are dropped.
pub const MAX_CALIBRATION_HISTORY: usize = 20;

/// A calibration that was replaced: the coils and winches as they were.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationHistoryEntry {
    /// 1 for the first replaced calibration, then one more each time (no dates: the robot has no clock).
    pub sequence: u64,
    /// Coil exit points, A first.
    pub coils: Vec<Vec3>,
    /// One winch per coil.
    pub winches: Vec<WinchModel>,
}

/// A program's name: 1 to 60 characters, no spaces at either end.
pub fn valid_program_name(name: &str) -> bool {
    let count = name.chars().count();
    (1..=60).contains(&count) && name.trim() == name
}

/// Length bounds of the teacher PIN, in characters.
pub const PIN_LENGTH: std::ops::RangeInclusive<usize> = 4..=64;

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Language {
    #[default]
    En,
    Fr,
}

impl Config {
    /// Checks everything that cannot be expressed in types; the error names the key and the reason.
    pub fn validate(&self) -> Result<SuspendedDesign, String> {
        self.motion.validate().map_err(|error| format!("motion: {error}"))?;
        let design = SuspendedDesign::new(self.robot.clone()).map_err(|error| format!("robot: {error}"))?;
        for (i, position) in self.positions.iter().enumerate() {
            position.validate(i, design.coils().len())?;
        }
        self.phidget.validate(design.coils().len())?;
        self.platform.validate().map_err(|error| format!("platform: {error}"))?;
        if let Some(lengths) = &self.last_lengths {
            if lengths.len() != design.coils().len() {
                return Err(format!(
                    "last_lengths has {} entries, one per coil ({}) expected",
                    lengths.len(),
                    design.coils().len()
                ));
            }
            if let Some(bad) = lengths.iter().position(|l| !l.is_finite()) {
                return Err(format!("last_lengths[{bad}] is not a finite number"));
            }
        }
        for (i, program) in self.programs.iter().enumerate() {
            if !valid_program_name(&program.name) {
                return Err(format!(
                    "programs[{i}].name: must have 1 to 60 characters, no spaces at either end"
                ));
            }
            if self.programs[..i].iter().any(|other| other.name == program.name) {
                return Err(format!("programs[{i}].name: {:?} is used twice", program.name));
            }
            if let Err(errors) = cablebot_shared::reactive::compile(&program.source) {
                let first = errors.iter().find(|d| d.is_error()).or(errors.first());
                let why = first.map_or_else(String::new, |d| {
                    format!("line {}, column {}: {}", d.span.start.line, d.span.start.column, d.code)
                });
                return Err(format!("programs[{i}].source does not compile: {why}"));
            }
        }
        if let Some(pin) = &self.teacher_pin {
            if !PIN_LENGTH.contains(&pin.chars().count()) || pin.trim() != pin {
                return Err(format!(
                    "teacher_pin must have {} to {} characters, without spaces at either end",
                    PIN_LENGTH.start(),
                    PIN_LENGTH.end()
                ));
            }
        }
        crate::web_names::validate(&self.allowed_origins, &self.allowed_hosts)?;
        for entry in &self.calibration_history {
            let mut robot = self.robot.clone();
            robot.coils = entry.coils.clone();
            robot.winches = entry.winches.clone();
            SuspendedDesign::new(robot)
                .map_err(|error| format!("calibration_history (sequence {}): {error}", entry.sequence))?;
        }
        Ok(design)
    }
}
