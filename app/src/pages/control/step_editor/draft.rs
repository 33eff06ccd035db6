//! A program being edited as steps: each step's fields as typed (text), turned into steps (and so into the
//! program's text) whenever they read as numbers. A typed field that is not a number is caught here, named
//! the way the step editor names its fields (`steps[1].seconds`).

use crate::format::parse_number;
use crate::wire::{validate_steps, Step};
use leptos::prelude::*;

/// The kinds of step, as their JSON spells them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    GoToPosition,
    GoTo,
    MoveBy,
    Wait,
    Repeat,
}

impl Kind {
    pub const ALL: [Kind; 5] = [Kind::GoToPosition, Kind::GoTo, Kind::MoveBy, Kind::Wait, Kind::Repeat];

    pub fn as_str(self) -> &'static str {
        match self {
            Kind::GoToPosition => "go_to_position",
            Kind::GoTo => "go_to",
            Kind::MoveBy => "move_by",
            Kind::Wait => "wait",
            Kind::Repeat => "repeat",
        }
    }

    pub fn parse(text: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|kind| kind.as_str() == text)
    }

    /// The field holding the point: `target` for an absolute point, `delta` for a shift.
    pub fn point_field(self) -> &'static str {
        if self == Kind::MoveBy {
            "delta"
        } else {
            "target"
        }
    }
}

/// What is wrong with a field, named like the server names it.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// `name`, `steps[1].seconds`, `steps[0].steps[2].target[1]`.
    pub field: String,
    pub reason: Reason,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Reason {
    /// A typed field is not a number.
    NotANumber,
    /// A repeat count is not a whole number.
    NotAWholeNumber,
    /// The shared validation's or the server's words, shown in the page's language.
    Said(crate::wire::Said),
}

impl FieldError {
    /// The error concerns the step at `prefix` (`steps[1]`) or one of its fields, not a step inside it.
    pub fn is_in_step(&self, prefix: &str) -> bool {
        match self.field.strip_prefix(prefix) {
            Some(rest) => rest.is_empty() || (rest.starts_with('.') && !rest.starts_with(".steps[")),
            None => false,
        }
    }

    /// The error names this field (`steps[0].target[1]`), or the whole point it belongs to (`steps[0].target`).
    pub fn names(&self, field: &str) -> bool {
        self.field == field
            || field
                .strip_prefix(self.field.as_str())
                .is_some_and(|rest| rest.starts_with('['))
    }
}

/// One step's fields as typed. Every field stays when the kind changes, so switching back loses nothing.
#[derive(Debug, Clone, Copy)]
pub struct Draft {
    /// Keeps a row's place in the page when steps are reordered.
    pub id: u64,
    pub kind: RwSignal<Kind>,
    /// A saved position's name.
    pub name: RwSignal<String>,
    /// A point (absolute) or a shift, metres.
    pub xyz: [RwSignal<String>; 3],
    pub seconds: RwSignal<String>,
    pub times: RwSignal<String>,
    /// The steps of a repeat block.
    pub inner: RwSignal<Vec<Draft>>,
}

impl Draft {
    pub fn new(id: u64, kind: Kind) -> Self {
        let default_xyz = if kind == Kind::MoveBy { "0" } else { "" };
        Self {
            id,
            kind: RwSignal::new(kind),
            name: RwSignal::new(String::new()),
            xyz: [0, 1, 2].map(|_| RwSignal::new(default_xyz.to_string())),
            seconds: RwSignal::new("1".into()),
            times: RwSignal::new("2".into()),
            inner: RwSignal::new(Vec::new()),
        }
    }

    /// The draft of a program's step; `next_id` numbers it and the steps inside it. Numbers are shown as
    /// short as they read back exactly (`1.2`, `0.30000000000000004`), so that a program shown as steps and
    /// saved untouched keeps every digit of its text.
    pub fn from_step(step: &Step, next_id: &mut impl FnMut() -> u64) -> Self {
        let kind = match step {
            Step::GoToPosition { .. } => Kind::GoToPosition,
            Step::GoTo { .. } => Kind::GoTo,
            Step::MoveBy { .. } => Kind::MoveBy,
            Step::Wait { .. } => Kind::Wait,
            Step::Repeat { .. } => Kind::Repeat,
        };
        let draft = Draft::new(next_id(), kind);
        match step {
            Step::GoToPosition { name } => draft.name.set(name.clone()),
            Step::GoTo { target: point } | Step::MoveBy { delta: point } => {
                for (field, value) in draft.xyz.iter().zip(point) {
                    field.set(value.to_string());
                }
            }
            Step::Wait { seconds } => draft.seconds.set(seconds.to_string()),
            Step::Repeat { times, steps } => {
                draft.times.set(times.to_string());
                draft
                    .inner
                    .set(steps.iter().map(|inner| Draft::from_step(inner, next_id)).collect());
            }
        }
        draft
    }

    /// Makes the caller (an effect, a memo) follow every field of this step and of the steps inside it.
    pub fn track(self) {
        self.kind.track();
        self.name.track();
        self.xyz.iter().for_each(Track::track);
        self.seconds.track();
        self.times.track();
        self.inner.with(|inner| inner.iter().for_each(|draft| draft.track()));
    }

    /// The step, or the first field that is not a number; `prefix` names this step (`steps[2]`).
    pub fn to_step(self, prefix: &str) -> Result<Step, FieldError> {
        let error = |what: String, reason: Reason| FieldError {
            field: format!("{prefix}.{what}"),
            reason,
        };
        let kind = self.kind.get_untracked();
        Ok(match kind {
            Kind::GoToPosition => Step::GoToPosition {
                name: self.name.get_untracked(),
            },
            Kind::GoTo | Kind::MoveBy => {
                let mut point = [0.0; 3];
                for (k, field) in self.xyz.iter().enumerate() {
                    point[k] = field
                        .with_untracked(|text| parse_number(text))
                        .ok_or_else(|| error(format!("{}[{k}]", kind.point_field()), Reason::NotANumber))?;
                }
                if kind == Kind::GoTo {
                    Step::GoTo { target: point }
                } else {
                    Step::MoveBy { delta: point }
                }
            }
            Kind::Wait => Step::Wait {
                seconds: self
                    .seconds
                    .with_untracked(|text| parse_number(text))
                    .ok_or_else(|| error("seconds".into(), Reason::NotANumber))?,
            },
            Kind::Repeat => Step::Repeat {
                times: self
                    .times
                    .with_untracked(|text| text.trim().parse::<u32>().ok())
                    .ok_or_else(|| error("times".into(), Reason::NotAWholeNumber))?,
                steps: steps_of(&self.inner.get_untracked(), &format!("{prefix}.steps"))?,
            },
        })
    }
}

/// The steps of `drafts`, named from `field` (`steps`, `steps[1].steps`).
pub fn steps_of(drafts: &[Draft], field: &str) -> Result<Vec<Step>, FieldError> {
    drafts
        .iter()
        .enumerate()
        .map(|(i, draft)| draft.to_step(&format!("{field}[{i}]")))
        .collect()
}

/// The steps to save: typed numbers checked here, then the structure by the step editor's rules
/// (`wire::validate_steps`).
pub fn checked_steps(drafts: &[Draft]) -> Result<Vec<Step>, FieldError> {
    let steps = steps_of(drafts, "steps")?;
    validate_steps(&steps).map_err(|error| FieldError {
        field: error.field,
        reason: Reason::Said(error.reason),
    })?;
    Ok(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids() -> impl FnMut() -> u64 {
        let mut next = 0;
        move || {
            next += 1;
            next
        }
    }

    #[test]
    fn a_programs_steps_come_back_the_same_through_their_drafts() {
        // The drafts hold signals: they need a reactive owner (an arena of their own in the test).
        let owner = Owner::new();
        owner.set();
        let stored = vec![
            Step::GoTo {
                target: [1.2, 1.5, 1.0],
            },
            Step::Repeat {
                times: 2,
                steps: vec![
                    Step::MoveBy {
                        delta: [0.1 + 0.2, -0.0, -0.05],
                    },
                    Step::Wait { seconds: 0.5 },
                ],
            },
            Step::GoToPosition { name: "desk".into() },
        ];
        let mut next = ids();
        let drafts: Vec<Draft> = stored.iter().map(|s| Draft::from_step(s, &mut next)).collect();
        let back = checked_steps(&drafts);
        assert_eq!(back, Ok(stored.clone()));
        // Every digit kept, the sign of a zero too: the program's text is the same.
        let text =
            |steps: &[Step]| cablebot_shared::program_steps::write_steps(steps, cablebot_shared::reactive::Lang::En);
        assert_eq!(text(&back.unwrap()), text(&stored));
    }

    #[test]
    fn a_field_that_is_not_a_number_is_named_like_the_server_names_it() {
        // The drafts hold signals: they need a reactive owner (an arena of their own in the test).
        let owner = Owner::new();
        owner.set();
        let mut next = ids();
        let repeat = Draft::new(next(), Kind::Repeat);
        let wait = Draft::new(next(), Kind::Wait);
        wait.seconds.set("soon".into());
        repeat.inner.set(vec![Draft::new(next(), Kind::MoveBy), wait]);
        let go = Draft::new(next(), Kind::GoTo);
        go.xyz[0].set("1".into());
        go.xyz[1].set("1,5".into());
        go.xyz[2].set("x".into());
        let error = checked_steps(&[go, repeat]).map(|_| ());
        assert_eq!(
            error,
            Err(FieldError {
                field: "steps[0].target[2]".into(),
                reason: Reason::NotANumber
            })
        );
        go.xyz[2].set("1".into());
        let error = checked_steps(&[go, repeat]).map(|_| ()).map_err(|e| e.field);
        assert_eq!(error, Err("steps[1].steps[1].seconds".into()));
        wait.seconds.set("-2".into());
        let error = checked_steps(&[go, repeat]).map(|_| ()).map_err(|e| e.field);
        assert_eq!(
            error,
            Err("steps[1].steps[1].seconds".into()),
            "the shared rules: above 0"
        );
        let quoted = Draft::new(next(), Kind::GoToPosition);
        quoted.name.set("the \"desk\"".into());
        assert_eq!(
            checked_steps(&[go, quoted]).map(|_| ()).map_err(|e| e.field),
            Err("steps[1].name".into()),
            "a name a program cannot quote"
        );
        assert_eq!(checked_steps(&[]).map(|_| ()).map_err(|e| e.field), Err("steps".into()));
    }

    #[test]
    fn an_error_belongs_to_its_step_and_field_not_to_the_steps_inside() {
        let error = FieldError {
            field: "steps[1].steps[0].target[2]".into(),
            reason: Reason::NotANumber,
        };
        assert!(!error.is_in_step("steps[1]"));
        assert!(error.is_in_step("steps[1].steps[0]"));
        assert!(!error.is_in_step("steps[11]"));
        assert!(error.names("steps[1].steps[0].target[2]"));
        assert!(!error.names("steps[1].steps[0].target[1]"));
        let whole = FieldError {
            field: "steps[0].target".into(),
            reason: Reason::Said("unreachable".into()),
        };
        assert!(whole.names("steps[0].target[1]"));
        assert!(!whole.names("steps[0].targets"));
    }
}
