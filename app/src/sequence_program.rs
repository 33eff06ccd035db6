//! A stored sequence written as a reactive program (docs/REACTIVE.md): the same steps in the same order, so a
//! class that built sequences can take them into the Programs editor and add what only programs can say
//! (`abort … when button red`). The sequences themselves keep working as they are.

use crate::wire::{Sequence, SequenceStep};
use cablebot_shared::reactive::{Keyword, Lang};

/// The program text, in `lang`'s keywords.
pub fn program_source(sequence: &Sequence, lang: Lang) -> String {
    let mut out = format!("# {}\n", sequence.name.replace('\n', " "));
    write_steps(&sequence.steps, lang, 0, &mut out);
    out
}

fn write_steps(steps: &[SequenceStep], lang: Lang, depth: usize, out: &mut String) {
    let indent = "  ".repeat(depth);
    for step in steps {
        out.push_str(&indent);
        match step {
            SequenceStep::GoTo { target: [x, y, z] } => {
                out.push_str(&format!("{} ({x}, {y}, {z})\n", Keyword::MoveTo.word(lang)));
            }
            SequenceStep::MoveBy { delta: [x, y, z] } => {
                out.push_str(&format!("{} ({x}, {y}, {z})\n", Keyword::MoveBy.word(lang)));
            }
            SequenceStep::GoToPosition { name } => {
                out.push_str(&format!("{} \"{name}\"\n", Keyword::Go.word(lang)));
            }
            SequenceStep::Wait { seconds } => {
                out.push_str(&format!("{} {seconds} s\n", Keyword::Wait.word(lang)));
            }
            SequenceStep::Repeat { times, steps } => {
                out.push_str(&format!("{} {times} {{\n", Keyword::Repeat.word(lang)));
                write_steps(steps, lang, depth + 1, out);
                out.push_str(&indent);
                out.push_str("}\n");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cablebot_shared::reactive::{compile, dry_run, DryRunOptions, Motion};

    fn sequence() -> Sequence {
        Sequence {
            name: "square".into(),
            steps: vec![
                SequenceStep::GoToPosition {
                    name: "above the desk".into(),
                },
                SequenceStep::Repeat {
                    times: 2,
                    steps: vec![
                        SequenceStep::GoTo {
                            target: [1.2, 1.25, 0.9],
                        },
                        SequenceStep::Wait { seconds: 0.5 },
                        SequenceStep::MoveBy {
                            delta: [0.1, 0.0, -0.05],
                        },
                    ],
                },
                SequenceStep::Wait { seconds: 2.0 },
            ],
        }
    }

    /// The motions a sequence makes, repetitions unrolled, as the program's motions.
    fn motions_of(steps: &[SequenceStep], out: &mut Vec<Motion>) {
        for step in steps {
            match step {
                SequenceStep::GoTo { target } => out.push(Motion::MoveTo { target: *target }),
                SequenceStep::MoveBy { delta } => out.push(Motion::MoveBy { delta: *delta }),
                SequenceStep::GoToPosition { name } => out.push(Motion::Go { name: name.clone() }),
                SequenceStep::Wait { .. } => {}
                SequenceStep::Repeat { times, steps } => {
                    for _ in 0..*times {
                        motions_of(steps, out);
                    }
                }
            }
        }
    }

    #[test]
    fn a_sequence_becomes_a_program_that_makes_the_same_moves_and_waits_in_both_languages() {
        let sequence = sequence();
        let mut expected = Vec::new();
        motions_of(&sequence.steps, &mut expected);
        let mut durations = Vec::new();
        for lang in [Lang::En, Lang::Fr] {
            let source = program_source(&sequence, lang);
            let program = compile(&source).unwrap_or_else(|e| panic!("{source}\n{e:?}"));
            // Each move takes one second in this dry run; the waits add 2 × 0.5 s and 2 s.
            let run = dry_run(&program, &[], &DryRunOptions::default(), |_| 1.0).expect("a dry run");
            assert!(run.ended, "{source}");
            let moves: Vec<Motion> = run.moves.iter().map(|m| m.motion.clone()).collect();
            assert_eq!(moves, expected, "{source}");
            durations.push(run.instants.len());
        }
        let expected_s = expected.len() as f64 + 3.0;
        let seconds = durations[0] as f64 * DryRunOptions::default().tick_s;
        assert!((seconds - expected_s).abs() < 0.2, "{seconds} s for {expected_s} s");
        assert_eq!(durations[0], durations[1], "French and English take the same time");
        assert!(program_source(&sequence, Lang::Fr).contains("répéter 2 {"));
    }
}
