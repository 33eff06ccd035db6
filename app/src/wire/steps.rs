//! Programs written as steps (`cablebot_shared::program_steps`): the step editor's rules for the steps it
//! saves, named the way the editor names its fields (`steps[2].steps[0].seconds`), so a bad field is marked
//! before anything is sent. A program's text itself is checked by the language's compiler, here and on the
//! server.

use super::Said;
pub use cablebot_shared::program_steps::{Step, StepPlace, StepProgram};
use cablebot_shared::reactive::limits::{MAX_COORD_M, MAX_REPEAT, MAX_SECONDS, MAX_STATEMENTS};

/// A bad step: the field (`steps[2].steps[0].seconds`) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct StepError {
    pub field: String,
    pub reason: Said,
}

/// Checks the steps' structure and numbers (not the workspace, not that saved positions exist): at least one
/// step, and one in every repeat block; no repeat inside a repeat; waits above 0 s and at most the language's
/// longest; whole repetition counts from 1; finite coordinates within the language's bound; a saved
/// position's name that a program can quote; and at most as many statements as a program may have.
pub fn validate_steps(steps: &[Step]) -> Result<(), StepError> {
    check_steps(steps, "steps", false)?;
    let count = statements(steps);
    if count > MAX_STATEMENTS {
        return Err(StepError {
            field: "steps".into(),
            reason: Said::TooManySteps {
                count,
                max: MAX_STATEMENTS,
            },
        });
    }
    Ok(())
}

/// How many statements the steps are in a program (a repeat block and each of its steps).
pub fn statements(steps: &[Step]) -> usize {
    steps
        .iter()
        .map(|step| match step {
            Step::Repeat { steps, .. } => 1 + steps.len(),
            _ => 1,
        })
        .sum()
}

/// How many plain steps a run goes through, repetitions counted (`12 steps in all`).
pub fn run_steps(steps: &[Step]) -> usize {
    steps
        .iter()
        .map(|step| match step {
            Step::Repeat { times, steps } => (*times as usize).saturating_mul(steps.len()),
            _ => 1,
        })
        .fold(0, usize::saturating_add)
}

fn check_steps(steps: &[Step], field: &str, inside_repeat: bool) -> Result<(), StepError> {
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
            Step::GoToPosition { name } => {
                if name.trim().is_empty() {
                    return Err(error("name", Said::NamesNoPosition));
                }
                if name.contains(['"', '\n']) || name.trim() != name {
                    return Err(error("name", Said::UnquotableName { name: name.clone() }));
                }
            }
            Step::GoTo { target: point } | Step::MoveBy { delta: point } => {
                let what = if matches!(step, Step::GoTo { .. }) {
                    "target"
                } else {
                    "delta"
                };
                if let Some(axis) = point.iter().position(|v| !v.is_finite() || v.abs() > MAX_COORD_M) {
                    return Err(error(&format!("{what}[{axis}]"), Said::NotFiniteMetres));
                }
            }
            Step::Wait { seconds } => {
                if !seconds.is_finite() || *seconds <= 0.0 || *seconds > MAX_SECONDS {
                    return Err(error(
                        "seconds",
                        Said::WaitSeconds {
                            value: *seconds,
                            max: MAX_SECONDS,
                        },
                    ));
                }
            }
            Step::Repeat { times, steps } => {
                if inside_repeat {
                    return Err(error("kind", Said::NestedRepeat));
                }
                if !(1..=MAX_REPEAT).contains(times) {
                    return Err(error(
                        "times",
                        Said::Times {
                            value: *times,
                            max: MAX_REPEAT,
                        },
                    ));
                }
                check_steps(steps, &format!("{here}.steps"), true)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_checked_and_a_bad_one_names_its_field() {
        let json = r#"[{"kind":"go_to","target":[1,1,1]},
            {"kind":"repeat","times":2,"steps":[{"kind":"move_by","delta":[0.1,0,0]},{"kind":"wait","seconds":1}]}]"#;
        let steps: Vec<Step> = serde_json::from_str(json).expect("valid");
        assert_eq!(validate_steps(&steps), Ok(()));
        assert_eq!(run_steps(&steps), 5);
        assert_eq!(statements(&steps), 4);
        let mut bad = steps.clone();
        bad[1] = Step::Repeat {
            times: 2,
            steps: vec![Step::Wait { seconds: -1.0 }],
        };
        assert_eq!(
            validate_steps(&bad).map_err(|e| e.field),
            Err("steps[1].steps[0].seconds".into())
        );
        bad[0] = Step::GoTo {
            target: [1.0, f64::NAN, 1.0],
        };
        assert_eq!(
            validate_steps(&bad).map_err(|e| e.field),
            Err("steps[0].target[1]".into())
        );
        bad[0] = Step::MoveBy { delta: [0.0, 0.0, 1e4] };
        assert_eq!(
            validate_steps(&bad).map_err(|e| e.field),
            Err("steps[0].delta[2]".into())
        );
        bad[0] = Step::GoToPosition {
            name: "the \"desk\"".into(),
        };
        assert_eq!(validate_steps(&bad).map_err(|e| e.field), Err("steps[0].name".into()));
        assert_eq!(validate_steps(&[]).map_err(|e| e.field), Err("steps".into()));
        let many = vec![Step::Wait { seconds: 1.0 }; MAX_STATEMENTS + 1];
        assert_eq!(
            validate_steps(&many).map_err(|e| e.reason),
            Err(Said::TooManySteps {
                count: MAX_STATEMENTS + 1,
                max: MAX_STATEMENTS
            })
        );
    }
}
