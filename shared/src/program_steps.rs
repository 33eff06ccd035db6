//! The step editor's view of a reactive program (docs/REACTIVE.md): a program made only of the statements a
//! student can pick on a phone without typing — go to a saved position, move to a point, move by a shift,
//! wait, repeat a block of those — is a list of [`Step`]s, and a list of steps is a program's text.
//!
//! Both ways are exact. [`write`] prints the steps as the language's own printer ([`pretty`]) prints that
//! program, in English or French keywords; [`read`] gives the steps of a text only when writing them again
//! gives that very text, byte for byte, so showing a program as steps and saving it untouched never changes a
//! character of it. Comment lines at the top (`# …`) are kept as they are, as the steps' notes. Any other
//! program (a comment between steps, `500 ms`, an `abort`, another layout) is not a list of steps: the page
//! shows it as text. [`read_loose`] is the same reading without the last check, for "edit as steps" on a text
//! whose layout may be rewritten.
//!
//! Pure, no I/O: the server writes the sequences of an older configuration with [`write`], and the page (in
//! WASM) reads and writes the program it edits.

use crate::reactive::{parse, pretty, Lang, Motion, Program, Span, Stmt, StmtKind};
use serde::{Deserialize, Serialize};

/// One step. A `repeat` block holds plain steps (no repeat inside a repeat). As JSON and TOML:
/// `{"kind": "go_to", "target": [1.2, 1.5, 1.0]}` (the older `[[sequences]]` tables' steps).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Step {
    /// Go to a saved position, by name: `go "desk"`.
    GoToPosition {
        /// The saved position's name.
        name: String,
    },
    /// Go to an absolute point, metres: `move to (1.2, 1.5, 1)`.
    GoTo {
        /// `[x, y, z]`.
        target: [f64; 3],
    },
    /// Shift by a vector from where the step starts, metres: `move by (0.1, 0, 0)`.
    MoveBy {
        /// `[dx, dy, dz]`.
        delta: [f64; 3],
    },
    /// Stand still for a while, seconds: `wait 2 s`.
    Wait {
        /// Seconds.
        seconds: f64,
    },
    /// Run `steps` `times` times: `repeat 3 { … }`.
    Repeat {
        /// How many times.
        times: u32,
        /// The block's steps.
        steps: Vec<Step>,
    },
}

/// A program seen as steps: its leading comment lines and its steps.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepProgram {
    /// The comment lines above the first step, each as written (`# Round the desk`), without line ends.
    pub notes: Vec<String>,
    /// The steps, in order.
    pub steps: Vec<Step>,
}

/// Where a step sits: its place among the top-level steps and, inside a repeat block, in the block.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepPlace {
    /// 0-based top-level step.
    pub top: usize,
    /// 0-based step inside the repeat block at `top`; `None` for the top-level step (or the block itself).
    pub inner: Option<usize>,
}

impl StepPlace {
    /// The place as an editor's field path: `steps[2]`, `steps[1].steps[0]`.
    pub fn field(&self) -> String {
        match self.inner {
            Some(inner) => format!("steps[{}].steps[{inner}]", self.top),
            None => format!("steps[{}]", self.top),
        }
    }
}

/// The program's text: the notes, then the steps as [`pretty`] prints them in `lang`'s keywords (two spaces
/// a level, one statement a line, each line ended by `\n`).
pub fn write(program: &StepProgram, lang: Lang) -> String {
    let mut out = String::new();
    for note in &program.notes {
        out.push_str(note);
        out.push('\n');
    }
    out.push_str(&write_steps(&program.steps, lang));
    out
}

/// The steps alone as program text in `lang`.
pub fn write_steps(steps: &[Step], lang: Lang) -> String {
    pretty(
        &Program {
            body: steps.iter().map(statement).collect(),
        },
        lang,
    )
}

/// The steps of `source`, in the language its keywords are in, if writing them back gives exactly `source`.
pub fn read(source: &str) -> Option<(StepProgram, Lang)> {
    let program = read_loose(source)?;
    [Lang::En, Lang::Fr]
        .into_iter()
        .find(|lang| write(&program, *lang) == source)
        .map(|lang| (program, lang))
}

/// The steps of `source` if it says only what steps say, whatever its layout (which [`write`] would change)
/// and whatever comments stand among the steps (which it would drop): `None` for any other program, or one
/// that does not parse.
pub fn read_loose(source: &str) -> Option<StepProgram> {
    let mut notes = Vec::new();
    let mut rest = source;
    while rest.starts_with('#') {
        let (line, after) = rest.split_once('\n').unwrap_or((rest, ""));
        notes.push(line.to_string());
        rest = after;
    }
    let tree = parse(rest).ok()?;
    let steps = tree
        .body
        .iter()
        .map(|stmt| step(stmt, true))
        .collect::<Option<Vec<_>>>()?;
    Some(StepProgram { notes, steps })
}

/// Whether `source` has a comment anywhere but in its leading notes: "edit as steps" would drop it.
pub fn has_inner_comments(source: &str) -> bool {
    source
        .lines()
        .skip_while(|line| line.starts_with('#'))
        .any(|line| line.contains('#'))
}

/// The line (1-based) of every step of `program` as [`write`] prints it, repeat blocks opened: what a running
/// program's active line or a refusal's line is, as a step.
pub fn step_lines(program: &StepProgram) -> Vec<(u32, StepPlace)> {
    let mut out = Vec::new();
    let mut line = program.notes.len() as u32 + 1;
    for (top, step) in program.steps.iter().enumerate() {
        out.push((line, StepPlace { top, inner: None }));
        line += 1;
        if let Step::Repeat { steps, .. } = step {
            for inner in 0..steps.len() {
                out.push((
                    line,
                    StepPlace {
                        top,
                        inner: Some(inner),
                    },
                ));
                line += 1;
            }
            // The block's closing brace.
            line += 1;
        }
    }
    out
}

/// The step written on `line` of `program`'s text, if a step is.
pub fn step_at_line(program: &StepProgram, line: u32) -> Option<StepPlace> {
    step_lines(program)
        .into_iter()
        .find(|(at, _)| *at == line)
        .map(|(_, place)| place)
}

fn statement(step: &Step) -> Stmt {
    let kind = match step {
        Step::GoToPosition { name } => StmtKind::Motion {
            motion: Motion::Go { name: name.clone() },
        },
        Step::GoTo { target } => StmtKind::Motion {
            motion: Motion::MoveTo { target: *target },
        },
        Step::MoveBy { delta } => StmtKind::Motion {
            motion: Motion::MoveBy { delta: *delta },
        },
        Step::Wait { seconds } => StmtKind::Wait { seconds: *seconds },
        Step::Repeat { times, steps } => StmtKind::Repeat {
            count: *times,
            body: steps.iter().map(statement).collect(),
        },
    };
    Stmt {
        kind,
        span: Span::default(),
    }
}

fn step(stmt: &Stmt, top: bool) -> Option<Step> {
    Some(match &stmt.kind {
        StmtKind::Motion { motion } => match motion {
            Motion::Go { name } => Step::GoToPosition { name: name.clone() },
            Motion::MoveTo { target } => Step::GoTo { target: *target },
            Motion::MoveBy { delta } => Step::MoveBy { delta: *delta },
            Motion::Coil { .. } => return None,
        },
        StmtKind::Wait { seconds } => Step::Wait { seconds: *seconds },
        StmtKind::Repeat { count, body } if top => Step::Repeat {
            times: *count,
            steps: body.iter().map(|s| step(s, false)).collect::<Option<Vec<_>>>()?,
        },
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reactive::{compile, dry_run, DryRunOptions};

    fn square() -> StepProgram {
        StepProgram {
            notes: vec!["# Round the desk".into()],
            steps: vec![
                Step::GoToPosition {
                    name: "above the desk".into(),
                },
                Step::Repeat {
                    times: 2,
                    steps: vec![
                        Step::GoTo {
                            target: [1.2, 1.25, 0.9],
                        },
                        Step::Wait { seconds: 0.5 },
                        Step::MoveBy {
                            delta: [0.1, -0.0, -0.05],
                        },
                    ],
                },
                Step::Wait { seconds: 2.0 },
            ],
        }
    }

    #[test]
    fn steps_are_written_in_either_language_and_read_back_exactly() {
        let program = square();
        let en = write(&program, Lang::En);
        assert_eq!(
            en,
            "# Round the desk\ngo \"above the desk\"\nrepeat 2 {\n  move to (1.2, 1.25, 0.9)\n  wait 0.5 s\n  \
             move by (0.1, -0, -0.05)\n}\nwait 2 s\n"
        );
        let fr = write(&program, Lang::Fr);
        assert!(
            fr.contains("répéter 2 {\n  aller à (1.2, 1.25, 0.9)\n  attendre 0.5 s\n"),
            "{fr}"
        );
        assert!(
            fr.contains("aller \"above the desk\"") && fr.contains("déplacer de"),
            "{fr}"
        );
        assert_eq!(read(&en), Some((program.clone(), Lang::En)));
        assert_eq!(read(&fr), Some((program.clone(), Lang::Fr)));
        // The sign of a zero is kept.
        let Some((back, _)) = read(&en) else { unreachable!() };
        let Step::Repeat { steps, .. } = &back.steps[1] else {
            panic!("{back:?}")
        };
        assert_eq!(
            steps[2],
            Step::MoveBy {
                delta: [0.1, -0.0, -0.05]
            }
        );
        assert!(matches!(steps[2], Step::MoveBy { delta: [_, y, _] } if y.is_sign_negative()));
        // No steps, no notes: the empty text.
        assert_eq!(read(""), Some((StepProgram::default(), Lang::En)));
    }

    #[test]
    fn any_other_text_is_not_steps_even_when_it_says_the_same() {
        for source in [
            // Another layout, another unit, another spelling, a comment among the steps, no last line end.
            "move to (1.2,1.25,0.9)\n",
            "wait 500 ms\n",
            "MOVE TO (1, 1, 1)\n",
            "aller a (1, 1, 1)\n",
            "wait 1 s\n# then\nwait 1 s\n",
            "wait 1 s",
            "move to (1, 1, 1); wait 1 s\n",
            // Mixed languages: each line alone is canonical, the whole is neither.
            "wait 1 s\nattendre 1 s\n",
            // What only programs say.
            "emit hello\n",
            "coil A wind 0.5\n",
            "loop {\n  wait 1 s\n}\n",
            "repeat 2 {\n  repeat 2 {\n    wait 1 s\n  }\n}\n",
            "abort {\n  wait 5 s\n} when button red\n",
            // Not a program.
            "move to (1, 1)\n",
        ] {
            assert_eq!(read(source), None, "{source:?}");
        }
        // The loose reading takes what only the layout keeps from being steps.
        assert_eq!(
            read_loose("move to (1.2,1.25,0.9); WAIT 500 ms").map(|p| p.steps),
            Some(vec![
                Step::GoTo {
                    target: [1.2, 1.25, 0.9]
                },
                Step::Wait { seconds: 0.5 }
            ])
        );
        assert_eq!(read_loose("emit hello"), None);
        assert!(has_inner_comments("# note\nwait 1 s # one second\n"));
        assert!(!has_inner_comments("# note\n# more\nwait 1 s\n"));
    }

    #[test]
    fn every_step_has_its_line_and_the_program_makes_the_moves_and_waits_of_its_steps() {
        let program = square();
        let text = write(&program, Lang::En);
        let lines: Vec<&str> = text.lines().collect();
        let places = step_lines(&program);
        assert_eq!(places.len(), 6, "the block's line and each of its steps: {places:?}");
        assert_eq!(lines[places[0].0 as usize - 1], "go \"above the desk\"");
        assert_eq!(places[1], (3, StepPlace { top: 1, inner: None }));
        assert_eq!(places[3], (5, StepPlace { top: 1, inner: Some(1) }));
        assert_eq!(lines[4], "  wait 0.5 s");
        assert_eq!(step_at_line(&program, 8), Some(StepPlace { top: 2, inner: None }));
        assert_eq!(step_at_line(&program, 7), None, "the closing brace");
        assert_eq!(step_at_line(&program, 1), None, "the note");
        assert_eq!(places[3].1.field(), "steps[1].steps[1]");

        // The program's own checker and dry run, in both languages: the moves of the steps in order,
        // repetitions unrolled, and the waits (each move takes one second in this dry run).
        let moves = vec![
            Motion::Go {
                name: "above the desk".into(),
            },
            Motion::MoveTo {
                target: [1.2, 1.25, 0.9],
            },
            Motion::MoveBy {
                delta: [0.1, -0.0, -0.05],
            },
            Motion::MoveTo {
                target: [1.2, 1.25, 0.9],
            },
            Motion::MoveBy {
                delta: [0.1, -0.0, -0.05],
            },
        ];
        let mut instants = Vec::new();
        for lang in [Lang::En, Lang::Fr] {
            let text = write(&program, lang);
            let checked = compile(&text).unwrap_or_else(|e| panic!("{text}\n{e:?}"));
            let run = dry_run(&checked, &[], &DryRunOptions::default(), |_| 1.0).expect("a dry run");
            assert!(run.ended, "{text}");
            let made: Vec<Motion> = run.moves.iter().map(|m| m.motion.clone()).collect();
            assert_eq!(made, moves, "{text}");
            instants.push(run.instants.len());
        }
        let seconds = instants[0] as f64 * DryRunOptions::default().tick_s;
        assert!((seconds - (5.0 + 2.0 * 0.5 + 2.0)).abs() < 0.2, "{seconds} s");
        assert_eq!(instants[0], instants[1], "French and English take the same time");
    }

    #[test]
    fn steps_read_from_json_and_toml_as_the_older_sequences_wrote_them() {
        let json = r#"[{"kind":"go_to","target":[1,1,1]},
            {"kind":"repeat","times":2,"steps":[{"kind":"move_by","delta":[0.1,0,0]},{"kind":"wait","seconds":1}]},
            {"kind":"go_to_position","name":"desk"}]"#;
        let steps: Vec<Step> = serde_json::from_str(json).expect("valid");
        assert_eq!(steps.len(), 3);
        assert_eq!(steps[2], Step::GoToPosition { name: "desk".into() });
        let unknown = r#"[{"kind":"wait","seconds":1,"speed":2}]"#;
        assert!(serde_json::from_str::<Vec<Step>>(unknown).is_err());
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod properties {
    use super::*;
    use crate::reactive::limits::{MAX_COORD_M, MAX_REPEAT, MAX_SECONDS};
    use proptest::prelude::*;

    fn point() -> impl Strategy<Value = [f64; 3]> {
        let coordinate = prop_oneof![-MAX_COORD_M..=MAX_COORD_M, Just(0.0), Just(-0.0), Just(0.1 + 0.2)];
        [coordinate.clone(), coordinate.clone(), coordinate]
    }

    fn plain() -> impl Strategy<Value = Step> {
        prop_oneof![
            // A saved position's name as the server keeps one (trimmed), without what a quoted name cannot hold.
            "[a-zA-Zé0-9]([a-zA-Zéà0-9#{}(), _-]{0,20}[a-zA-Zé0-9])?".prop_map(|name| Step::GoToPosition { name }),
            point().prop_map(|target| Step::GoTo { target }),
            point().prop_map(|delta| Step::MoveBy { delta }),
            (1e-6..=MAX_SECONDS).prop_map(|seconds| Step::Wait { seconds }),
        ]
    }

    fn program() -> impl Strategy<Value = StepProgram> {
        let step = prop_oneof![
            4 => plain(),
            1 => (1..=MAX_REPEAT, prop::collection::vec(plain(), 0..4))
                .prop_map(|(times, steps)| Step::Repeat { times, steps }),
        ];
        (
            prop::collection::vec("# ?[a-zA-Zé #\"{}]{0,12}", 0..3),
            prop::collection::vec(step, 0..8),
        )
            .prop_map(|(notes, steps)| StepProgram { notes, steps })
    }

    proptest! {
        #[test]
        fn steps_written_in_either_language_read_back_the_same(p in program()) {
            for lang in [Lang::En, Lang::Fr] {
                let text = write(&p, lang);
                let read_back = read(&text);
                prop_assert_eq!(read_back.as_ref().map(|(p, _)| p), Some(&p), "{}", text);
                if !p.steps.is_empty() {
                    prop_assert_eq!(read_back.map(|(_, l)| l), Some(lang), "{}", text);
                }
                prop_assert!(crate::reactive::compile(&text).is_ok() || p.steps.iter().any(
                    |s| matches!(s, Step::Repeat { steps, .. } if steps.is_empty())), "{}", text);
            }
        }
    }
}
