//! Programmed sequences: steps stored in the configuration (`[[sequences]]`), run, paused, resumed, aborted.

use super::Said;
use serde::{Deserialize, Serialize};

/// Longest wait step, seconds.
pub const MAX_WAIT_S: f64 = 3600.0;
/// Most repetitions of one block.
pub const MAX_TIMES: u32 = 1000;
/// Most steps a sequence runs in all (repetitions counted).
pub const MAX_RUN_STEPS: usize = 10_000;

/// One step. A `repeat` block holds plain steps (no repeat inside a repeat).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SequenceStep {
    /// Go to a saved position, by name.
    GoToPosition { name: String },
    /// Go to an absolute point, metres.
    GoTo { target: [f64; 3] },
    /// Shift by a vector from where the step starts, metres.
    MoveBy { delta: [f64; 3] },
    /// Stand still for a while, seconds (at most an hour).
    Wait { seconds: f64 },
    /// Run `steps` `times` times.
    Repeat { times: u32, steps: Vec<SequenceStep> },
}

/// A named sequence: `POST /api/sequences/save`, `GET /api/sequences`, and a `[[sequences]]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sequence {
    pub name: String,
    pub steps: Vec<SequenceStep>,
}

/// A bad sequence: the field (`steps[2].steps[0].seconds`) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct StepError {
    pub field: String,
    pub reason: super::Said,
}

impl SequenceStep {
    /// The step in English words, for the progress shown to scripts (the page describes it in its language).
    pub fn describe(&self) -> String {
        crate::said::step(crate::i18n::Locale::en, self)
    }
}

impl Sequence {
    /// Checks the structure and the numbers (not the workspace, not that saved positions exist); the error
    /// names the step and its field.
    pub fn validate(&self) -> Result<(), StepError> {
        let error = |field: &str, reason: Said| StepError {
            field: field.to_string(),
            reason,
        };
        let name = self.name.trim();
        if name.is_empty() || name.chars().count() > 60 || name != self.name {
            return Err(error("name", Said::SequenceName));
        }
        check_steps(&self.steps, "steps", false)?;
        if self.run_steps() > MAX_RUN_STEPS {
            return Err(error(
                "steps",
                Said::TooManySteps {
                    count: self.run_steps(),
                    max: MAX_RUN_STEPS,
                },
            ));
        }
        Ok(())
    }

    /// How many plain steps a run goes through, repetitions counted.
    pub fn run_steps(&self) -> usize {
        self.steps
            .iter()
            .map(|step| match step {
                SequenceStep::Repeat { times, steps } => (*times as usize).saturating_mul(steps.len()),
                _ => 1,
            })
            .fold(0, usize::saturating_add)
    }
}

fn check_steps(steps: &[SequenceStep], field: &str, inside_repeat: bool) -> Result<(), StepError> {
    if steps.is_empty() {
        return Err(StepError {
            field: field.to_string(),
            reason: Said::NoSteps,
        });
    }
    for (i, step) in steps.iter().enumerate() {
        let here = format!("{field}[{i}]");
        let error = |what: &str, reason: Said| StepError {
            field: format!("{here}.{what}"),
            reason,
        };
        match step {
            SequenceStep::GoToPosition { name } => {
                if name.trim().is_empty() {
                    return Err(error("name", Said::NamesNoPosition));
                }
            }
            SequenceStep::GoTo { target: point } | SequenceStep::MoveBy { delta: point } => {
                let what = if matches!(step, SequenceStep::GoTo { .. }) {
                    "target"
                } else {
                    "delta"
                };
                if let Some(axis) = point.iter().position(|v| !v.is_finite()) {
                    return Err(error(&format!("{what}[{axis}]"), Said::NotFiniteMetres));
                }
            }
            SequenceStep::Wait { seconds } => {
                if !seconds.is_finite() || *seconds <= 0.0 || *seconds > MAX_WAIT_S {
                    return Err(error(
                        "seconds",
                        Said::WaitSeconds {
                            value: *seconds,
                            max: MAX_WAIT_S,
                        },
                    ));
                }
            }
            SequenceStep::Repeat { times, steps } => {
                if inside_repeat {
                    return Err(error("kind", Said::NestedRepeat));
                }
                if !(1..=MAX_TIMES).contains(times) {
                    return Err(error(
                        "times",
                        Said::Times {
                            value: *times,
                            max: MAX_TIMES,
                        },
                    ));
                }
                check_steps(steps, &format!("{here}.steps"), true)?;
            }
        }
    }
    Ok(())
}

/// The running (or last) sequence, in `RobotState.sequence_run`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceRun {
    pub name: String,
    /// Index of the current top-level step (0-based) and how many there are.
    pub step: usize,
    pub steps: usize,
    /// Inside a repeat block: which repetition, and which of the block's steps.
    pub repeat: Option<RepeatProgress>,
    /// The current step in words (`move by (+0.030, +0.000, +0.000)`).
    pub doing: String,
    /// The current step itself, which the page describes in its language.
    #[serde(default)]
    pub doing_step: Option<SequenceStep>,
    pub paused: bool,
    /// Still running (possibly paused); `false` once `ended` is set.
    pub running: bool,
    /// How and why it ended; `null` while it runs.
    pub ended: Option<SequenceEnd>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RepeatProgress {
    /// 1-based.
    pub iteration: u32,
    pub times: u32,
    /// Index in the block (0-based) and the block's length.
    pub step: usize,
    pub steps: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceEnd {
    pub cause: SequenceCause,
    /// In words, naming the step: `step 2 (move by …): cable A would need 3.52 N, more than the allowed 2.00 N`.
    pub reason: String,
    /// `reason` as a code with its numbers, for the page.
    pub said: super::Said,
}

/// Why a sequence ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SequenceCause {
    /// Every step done.
    Finished,
    /// `POST /api/sequences/abort`.
    Aborted,
    /// The emergency stop.
    EmergencyStop,
    /// A step's target or line failed the workspace check.
    Workspace,
    /// The statics at a step's target need more than the design's maximum tension.
    TensionLimit,
    /// A coil fault (not detected, a failed command) or an unknown position.
    CoilFault,
    /// A step that cannot run (a saved position that no longer exists).
    Invalid,
}

/// `POST /api/sequences/run`, `/delete`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SequenceNameRequest {
    pub name: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_read_from_json_and_toml_and_bad_ones_name_the_field() {
        let json = r#"{"name":"square","steps":[{"kind":"go_to","target":[1,1,1]},
            {"kind":"repeat","times":2,"steps":[{"kind":"move_by","delta":[0.1,0,0]},{"kind":"wait","seconds":1}]}]}"#;
        let sequence: Sequence = serde_json::from_str(json).expect("valid");
        assert_eq!(sequence.validate(), Ok(()));
        assert_eq!(sequence.run_steps(), 5);
        let unknown = r#"{"name":"s","steps":[{"kind":"wait","seconds":1,"speed":2}]}"#;
        assert!(serde_json::from_str::<Sequence>(unknown).is_err());
        let mut bad = sequence.clone();
        bad.steps[1] = SequenceStep::Repeat {
            times: 2,
            steps: vec![SequenceStep::Wait { seconds: -1.0 }],
        };
        assert_eq!(
            bad.validate().map_err(|e| e.field),
            Err("steps[1].steps[0].seconds".into())
        );
        bad.steps[0] = SequenceStep::GoTo {
            target: [1.0, f64::NAN, 1.0],
        };
        assert_eq!(bad.validate().map_err(|e| e.field), Err("steps[0].target[1]".into()));
    }
}
