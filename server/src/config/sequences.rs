//! The `[[sequences]]` of a configuration an older version wrote: read, and each turned into a program
//! (`[[programs]]`) when the file is opened, so that there is one store. The file itself changes at its next
//! write, which has only `[[programs]]` (a sequence is never written again). Nothing is lost:
//!
//! - a sequence becomes the program of its steps (`cablebot_shared::program_steps`: `move to`, `move by`,
//!   `go "…"`, `wait … s`, `repeat … { … }`) in the configuration's language, under its own name — which the
//!   step editor shows as the same steps;
//! - if a program of that name says the same steps already (a class that took the sequence into the programs
//!   editor and saved it), the sequence adds nothing;
//! - if a program of that name says something else, the sequence's program takes the name
//!   `name (sequence)` (`(séquence)` in French, a number after it if that is taken too), with a first comment
//!   line that says why, and the server's log says it too;
//! - a sequence whose steps cannot be a program (a bad field a hand edit left, a saved position whose name
//!   holds a double quote, more steps than a program may have) becomes a program of comments: why, then its
//!   steps as text, for a person to mend.

use super::{valid_program_name, Config, Language, SavedProgram};
use cablebot_app::i18n::Locale;
use cablebot_app::wire::{validate_steps, Step};
use cablebot_shared::program_steps::{read_loose, write, StepProgram};
use cablebot_shared::reactive::{compile, Lang};
use serde::{Deserialize, Serialize};

/// A named sequence, as older versions kept it in `[[sequences]]`: read, never written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sequence {
    pub name: String,
    pub steps: Vec<Step>,
}

/// What became of one sequence.
#[derive(Debug, Clone, PartialEq)]
pub enum Migrated {
    /// The program `name`, of the same steps.
    Program { name: String },
    /// The program `name` said the same steps already.
    Same { name: String },
    /// A program had the name `name` already: the sequence's program is `renamed`.
    Renamed { name: String, renamed: String },
    /// The steps cannot be a program: the program `program` holds them as comments, and `why`.
    Comments { name: String, program: String, why: String },
}

/// Turns `config.sequences` into programs, after the programs already there, in the sequences' order; returns
/// what became of each. `config.sequences` is empty afterwards.
pub fn migrate(config: &mut Config) -> Vec<Migrated> {
    let lang = match config.language {
        Language::En => Lang::En,
        Language::Fr => Lang::Fr,
    };
    let sequences = std::mem::take(&mut config.sequences);
    sequences
        .into_iter()
        .map(|sequence| migrate_one(&mut config.programs, sequence, lang))
        .collect()
}

fn migrate_one(programs: &mut Vec<SavedProgram>, sequence: Sequence, lang: Lang) -> Migrated {
    let steps = StepProgram {
        notes: Vec::new(),
        steps: sequence.steps.clone(),
    };
    let source = write(&steps, lang);
    let trouble = match validate_steps(&sequence.steps) {
        Err(error) => Some(format!("{}: {}", error.field, said(lang, &error.reason))),
        Ok(()) => compile(&source).err().map(|diagnostics| {
            let first = diagnostics.iter().find(|d| d.is_error()).or(diagnostics.first());
            first.map_or_else(String::new, |d| {
                format!(
                    "line {}: {}",
                    d.span.start.line,
                    cablebot_app::program_said::diagnostic(locale(lang), d)
                )
            })
        }),
    };
    let holder = programs.iter().find(|p| p.name == sequence.name);
    if trouble.is_none() && holder.is_some_and(|p| read_loose(&p.source).is_some_and(|p| p.steps == sequence.steps)) {
        return Migrated::Same { name: sequence.name };
    }
    let taken = |name: &str| programs.iter().any(|p| p.name == name);
    let name = if valid_program_name(&sequence.name) && !taken(&sequence.name) {
        sequence.name.clone()
    } else {
        free_name(&sequence.name, lang, taken)
    };
    let renamed = name != sequence.name;
    let migrated = match trouble {
        Some(why) => {
            let mut text = match lang {
                Lang::En => format!(
                    "# The sequence \"{}\" could not become a program: {why}.\n# Its steps, as a program says \
                     them:\n",
                    sequence.name
                ),
                Lang::Fr => format!(
                    "# La séquence « {} » n'a pas pu devenir un programme : {why}.\n# Ses étapes, comme un \
                     programme les dit :\n",
                    sequence.name
                ),
            };
            for line in source.lines() {
                text.push_str("# ");
                text.push_str(line);
                text.push('\n');
            }
            programs.push(SavedProgram {
                name: name.clone(),
                source: text,
            });
            Migrated::Comments {
                name: sequence.name,
                program: name,
                why,
            }
        }
        None if renamed => {
            let note = match lang {
                Lang::En => format!(
                    "# The sequence \"{}\": a program had that name already.",
                    one_line(&sequence.name)
                ),
                Lang::Fr => format!(
                    "# La séquence « {} » : un programme avait déjà ce nom.",
                    one_line(&sequence.name)
                ),
            };
            programs.push(SavedProgram {
                name: name.clone(),
                source: write(
                    &StepProgram {
                        notes: vec![note],
                        steps: sequence.steps,
                    },
                    lang,
                ),
            });
            Migrated::Renamed {
                name: sequence.name,
                renamed: name,
            }
        }
        None => {
            programs.push(SavedProgram {
                name: name.clone(),
                source,
            });
            Migrated::Program { name }
        }
    };
    migrated
}

/// `name (sequence)`, `name (sequence 2)`, … (in French `(séquence)`): the first that is free, the name cut
/// so that the whole has at most 60 characters.
fn free_name(name: &str, lang: Lang, taken: impl Fn(&str) -> bool) -> String {
    let word = match lang {
        Lang::En => "sequence",
        Lang::Fr => "séquence",
    };
    let name = one_line(name);
    let name = name.trim();
    (1..)
        .map(|n| {
            let suffix = if n == 1 {
                format!(" ({word})")
            } else {
                format!(" ({word} {n})")
            };
            let room = 60 - suffix.chars().count();
            let base: String = name.chars().take(room).collect();
            let base = base.trim_end();
            if base.is_empty() {
                suffix.trim_start().to_string()
            } else {
                format!("{base}{suffix}")
            }
        })
        .find(|candidate| valid_program_name(candidate) && !taken(candidate))
        .unwrap_or_default()
}

fn one_line(text: &str) -> String {
    text.replace(['\n', '\r'], " ")
}

fn locale(lang: Lang) -> Locale {
    match lang {
        Lang::En => Locale::en,
        Lang::Fr => Locale::fr,
    }
}

fn said(lang: Lang, said: &cablebot_app::wire::Said) -> String {
    cablebot_app::said::said(locale(lang), said)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sequence(name: &str, steps: &str) -> Sequence {
        Sequence {
            name: name.into(),
            steps: serde_json::from_str(steps).unwrap(),
        }
    }

    fn program(name: &str, source: &str) -> SavedProgram {
        SavedProgram {
            name: name.into(),
            source: source.into(),
        }
    }

    #[test]
    fn each_sequence_becomes_a_program_and_a_name_taken_by_another_program_is_resolved_visibly() {
        let mut config = Config {
            language: Language::Fr,
            programs: vec![
                program("tour", "emit hello\n"),
                program("tour (séquence)", "wait 1 s\n"),
                // The sequence "same" taken into the programs editor and saved, its name as a comment above it.
                program("same", "# same\nattendre 1 s\n"),
            ],
            sequences: vec![
                sequence("tour", r#"[{"kind":"go_to","target":[1.2,1.5,1]}]"#),
                sequence("same", r#"[{"kind":"wait","seconds":1}]"#),
                sequence(
                    "aller-retour",
                    r#"[{"kind":"repeat","times":2,"steps":[{"kind":"move_by","delta":[0.1,0,0]},{"kind":"wait","seconds":0.5}]}]"#,
                ),
            ],
            ..Config::default()
        };
        let report = migrate(&mut config);
        assert_eq!(
            report,
            vec![
                Migrated::Renamed {
                    name: "tour".into(),
                    renamed: "tour (séquence 2)".into()
                },
                Migrated::Same { name: "same".into() },
                Migrated::Program {
                    name: "aller-retour".into()
                },
            ]
        );
        assert!(config.sequences.is_empty());
        let names: Vec<&str> = config.programs.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            ["tour", "tour (séquence)", "same", "tour (séquence 2)", "aller-retour"]
        );
        assert_eq!(
            config.programs[3].source,
            "# La séquence « tour » : un programme avait déjà ce nom.\naller à (1.2, 1.5, 1)\n"
        );
        assert_eq!(
            config.programs[4].source,
            "répéter 2 {\n  déplacer de (0.1, 0, 0)\n  attendre 0.5 s\n}\n"
        );
        assert_eq!(config.validate().map(|_| ()), Ok(()));
        // The renamed one still shows as its steps, its note above them.
        let (shown, _) = cablebot_shared::program_steps::read(&config.programs[3].source).unwrap();
        assert_eq!(shown.notes.len(), 1);
    }

    #[test]
    fn steps_that_cannot_be_a_program_are_kept_as_comments_saying_why() {
        let mut config = Config {
            sequences: vec![
                sequence("quoted", r#"[{"kind":"go_to_position","name":"the \"desk\""}]"#),
                sequence("zero", r#"[{"kind":"wait","seconds":1},{"kind":"wait","seconds":0}]"#),
                // Twice the same name, which older versions refused; the second is renamed.
                sequence("zero", r#"[{"kind":"wait","seconds":2}]"#),
            ],
            ..Config::default()
        };
        let report = migrate(&mut config);
        let Migrated::Comments { why, .. } = &report[0] else {
            panic!("{report:?}")
        };
        assert!(why.starts_with("steps[0].name"), "{why}");
        let Migrated::Comments { why, .. } = &report[1] else {
            panic!("{report:?}")
        };
        assert!(why.starts_with("steps[1].seconds"), "{why}");
        assert_eq!(
            report[2],
            Migrated::Renamed {
                name: "zero".into(),
                renamed: "zero (sequence)".into()
            }
        );
        assert_eq!(
            config.programs[0].source,
            "# The sequence \"quoted\" could not become a program: steps[0].name: a program cannot name the saved \
             position \"the \"desk\"\": its name holds a double quote, a line end or spaces at either end (save the \
             position again under another name).\n# Its steps, as a program says them:\n# go \"the \"desk\"\"\n"
        );
        assert!(
            config.programs[1].source.ends_with("# wait 1 s\n# wait 0 s\n"),
            "{}",
            config.programs[1].source
        );
        assert_eq!(config.validate().map(|_| ()), Ok(()), "comments compile");
    }

    #[test]
    fn a_renamed_program_keeps_to_sixty_characters() {
        let long = "a".repeat(60);
        let taken = |name: &str| name == long;
        let free = free_name(&long, Lang::En, taken);
        assert_eq!(free.chars().count(), 60);
        assert!(free.ends_with("a (sequence)"), "{free}");
        let second = free_name("x", Lang::En, |name| name == "x (sequence)");
        assert_eq!(second, "x (sequence 2)");
    }
}
