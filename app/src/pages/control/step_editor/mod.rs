//! The step editor, the Programs block's view of a program made only of steps (`cablebot_shared::program_steps`):
//! the drafts of its steps as typed, the editor that writes them into the program's text, and what the server
//! says about a line of that text, told as the step it is.

mod draft;
mod editor;

pub use editor::{Editor, StepEditor};

use crate::wire::{Said, Step, StepProgram};
use cablebot_shared::program_steps::step_at_line;
use draft::{FieldError, Reason};

/// A refusal of the program's text (`field` `source`, a `said` about one of its lines) as the step editor
/// names it: `steps[3].target` for a target outside the workspace, `steps[0].name` for a saved position that
/// does not exist, `steps[1]` for anything else about that step's line. `None` when no step is on that line.
pub fn refusal_at_step(program: &StepProgram, said: &Said) -> Option<FieldError> {
    let (line, inner) = match said {
        Said::InLine { line, said } | Said::AtColumn { line, said, .. } => (*line, (**said).clone()),
        Said::ProgramInvalid { diagnostics } => {
            let first = diagnostics.iter().find(|d| d.is_error()).or(diagnostics.first())?;
            (first.span.start.line, said.clone())
        }
        _ => return None,
    };
    let place = step_at_line(program, line)?;
    let step = match place.inner {
        None => program.steps.get(place.top)?,
        Some(inner) => match program.steps.get(place.top)? {
            Step::Repeat { steps, .. } => steps.get(inner)?,
            _ => return None,
        },
    };
    let what = match (&inner, step) {
        (Said::WorkspaceRefused { .. } | Said::TensionLimit { .. }, Step::GoTo { .. }) => ".target",
        (Said::NoSavedPosition { .. }, Step::GoToPosition { .. }) => ".name",
        _ => "",
    };
    Some(FieldError {
        field: format!("{}{what}", place.field()),
        reason: Reason::Said(inner),
    })
}

/// The step on `line` of a program's text in words, numbered as the editor numbers it (`step 3`,
/// `step 2.1` inside a repeat block), for what the page says about a run.
pub fn step_on_line(locale: crate::i18n::Locale, program: &StepProgram, line: u32) -> Option<String> {
    let place = step_at_line(program, line)?;
    let top = program.steps.get(place.top)?;
    let (number, step) = match (place.inner, top) {
        (None, step) => ((place.top + 1).to_string(), step),
        (Some(inner), Step::Repeat { steps, .. }) => (format!("{}.{}", place.top + 1, inner + 1), steps.get(inner)?),
        _ => return None,
    };
    Some(crate::said::step_label(locale, &number, step))
}

#[cfg(test)]
mod tests {
    use super::*;
    use cablebot_shared::program_steps::write;
    use cablebot_shared::reactive::Lang;

    #[test]
    fn what_the_server_says_of_a_line_is_said_of_its_step() {
        let program = StepProgram {
            notes: vec!["# tour".into()],
            steps: vec![
                Step::Wait { seconds: 1.0 },
                Step::Repeat {
                    times: 2,
                    steps: vec![
                        Step::GoToPosition { name: "desk".into() },
                        Step::GoTo {
                            target: [1.5, 1.5, -3.0],
                        },
                    ],
                },
            ],
        };
        let text = write(&program, Lang::En);
        assert_eq!(text.lines().nth(4), Some("  move to (1.5, 1.5, -3)"));
        let refusal = Said::Detail { text: "below".into() };
        let outside = Said::InLine {
            line: 5,
            said: Box::new(Said::WorkspaceRefused {
                refusal: cablebot_shared::Refusal::BelowFloor {
                    z_m: -3.0,
                    floor_m: 0.0,
                },
            }),
        };
        assert_eq!(
            refusal_at_step(&program, &outside).map(|e| e.field),
            Some("steps[1].steps[1].target".into())
        );
        let missing = Said::InLine {
            line: 4,
            said: Box::new(Said::NoSavedPosition { name: "desk".into() }),
        };
        assert_eq!(
            refusal_at_step(&program, &missing).map(|e| e.field),
            Some("steps[1].steps[0].name".into())
        );
        // A refusal met while the program runs names the column too; the step is the same.
        let at_run = Said::AtColumn {
            line: 5,
            column: 3,
            said: Box::new(Said::WorkspaceRefused {
                refusal: cablebot_shared::Refusal::BelowFloor {
                    z_m: -3.0,
                    floor_m: 0.0,
                },
            }),
        };
        assert_eq!(
            refusal_at_step(&program, &at_run).map(|e| e.field),
            Some("steps[1].steps[1].target".into())
        );
        assert_eq!(refusal_at_step(&program, &refusal), None, "not about a line");
        let brace = Said::InLine {
            line: 6,
            said: Box::new(refusal),
        };
        assert_eq!(refusal_at_step(&program, &brace), None, "no step on that line");
        let en = step_on_line(crate::i18n::Locale::en, &program, 5);
        assert_eq!(en.as_deref(), Some("step 2.2 (go to (1.500, 1.500, -3.000))"));
        let fr = step_on_line(crate::i18n::Locale::fr, &program, 2);
        assert_eq!(fr.as_deref(), Some("étape 1 (attendre 1 s)"));
    }
}
