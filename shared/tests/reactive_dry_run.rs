//! The dry run (a simulated host) on the six example programs, and its refusals.

use cablebot_shared::reactive::examples::{Example, BUMP_AND_GO_ON, COUNTDOWN, EXAMPLES, SQUARE_TOUR};
use cablebot_shared::reactive::{
    compile, dry_run, Builtin, Command, DryRun, DryRunError, DryRunOptions, Lang, Motion, MoveOutcome, Signal,
    TimedSignal,
};

/// Every motion takes `seconds`.
fn run(example: &Example, lang: Lang, inputs: &[TimedSignal], seconds: f64, horizon_s: f64) -> DryRun {
    let program = compile(example.source(lang)).unwrap_or_else(|e| panic!("{} {lang:?}: {e:?}", example.id));
    let options = DryRunOptions {
        horizon_s,
        ..DryRunOptions::default()
    };
    dry_run(&program, inputs, &options, |_| seconds).expect("valid options")
}

fn targets(run: &DryRun) -> Vec<([f64; 3], MoveOutcome)> {
    run.moves
        .iter()
        .map(|m| match &m.motion {
            Motion::MoveTo { target } => (*target, m.outcome),
            other => panic!("unexpected motion {other:?}"),
        })
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn every_example_compiles_without_warnings_in_both_languages() {
    for example in EXAMPLES {
        for lang in [Lang::En, Lang::Fr] {
            let program = compile(example.source(lang)).unwrap_or_else(|e| panic!("{} {lang:?}: {e:?}", example.id));
            assert!(
                program.warnings().is_empty(),
                "{} {lang:?}: {:?}",
                example.id,
                program.warnings()
            );
        }
    }
}

#[test]
fn the_square_tour_brakes_at_the_red_button_and_goes_home() {
    for (lang, button) in [(Lang::En, "red"), (Lang::Fr, "rouge")] {
        let press = [TimedSignal {
            at_s: 5.0,
            signal: Signal::Button(button.into()),
        }];
        let run = run(&SQUARE_TOUR, lang, &press, 2.0, 60.0);
        assert!(run.ended, "{lang:?}");
        let moves = targets(&run);
        // 2 s a side: sides 1 and 2 done by 4 s, the third braked at 5 s, then home.
        assert_eq!(
            moves,
            [
                ([1.2, 1.2, 1.0], MoveOutcome::Arrived),
                ([1.8, 1.2, 1.0], MoveOutcome::Arrived),
                ([1.8, 1.8, 1.0], MoveOutcome::Braked),
                ([1.5, 1.5, 1.0], MoveOutcome::Arrived),
            ],
            "{lang:?}"
        );
        assert!(close(run.moves[2].end_s.unwrap_or_default(), 5.0));
        assert!(close(run.moves[3].start_s, 5.0), "home starts in the abort instant");
        let last = run.instants.last().expect("instants");
        assert!(close(last.time_s, 7.0));
        // The abort instant: the brake comes before the start of the way home.
        let abort = &run.instants[250];
        assert!(matches!(
            abort.commands.as_slice(),
            [Command::Brake { .. }, Command::Start { .. }]
        ));
    }
}

#[test]
fn the_square_tour_goes_round_until_the_horizon_without_a_press() {
    let run = run(&SQUARE_TOUR, Lang::En, &[], 1.0, 10.0);
    assert!(!run.ended);
    assert_eq!(run.instants.len(), 501);
    assert_eq!(run.moves.len(), 11, "one a second, the last one starting at 10 s");
    assert_eq!(run.moves.last().map(|m| m.outcome), Some(MoveOutcome::Unfinished));
}

#[test]
fn a_bump_stops_the_platform_for_two_seconds() {
    for lang in [Lang::En, Lang::Fr] {
        let bump = [TimedSignal {
            at_s: 1.2,
            signal: Signal::Builtin(Builtin::Bump),
        }];
        let run = run(&BUMP_AND_GO_ON, lang, &bump, 1.0, 6.0);
        let moves = targets(&run);
        assert_eq!(moves[0], ([1.2, 1.5, 1.0], MoveOutcome::Arrived));
        assert_eq!(moves[1], ([1.8, 1.5, 1.0], MoveOutcome::Braked));
        assert!(close(run.moves[1].end_s.unwrap_or_default(), 1.2));
        // It goes on 2 s later, from the start of the round.
        assert_eq!(moves[2].0, [1.2, 1.5, 1.0]);
        assert!(close(run.moves[2].start_s, 3.2));
        let rest = if lang == Lang::En { "resting" } else { "repos" };
        let marked: Vec<f64> = run
            .instants
            .iter()
            .filter(|i| i.present.contains(&Signal::Emitted(rest.into())))
            .map(|i| i.time_s)
            .collect();
        assert_eq!(marked.len(), 1);
        assert!(close(marked[0], 1.2));
    }
}

#[test]
fn the_countdown_emits_once_a_second_while_the_platform_moves() {
    for (lang, names) in [
        (Lang::En, ["three", "two", "one", "zero"]),
        (Lang::Fr, ["trois", "deux", "un", "zéro"]),
    ] {
        let run = run(&COUNTDOWN, lang, &[], 4.5, 60.0);
        for (k, name) in names.iter().enumerate() {
            let times: Vec<f64> = run
                .instants
                .iter()
                .filter(|i| i.present.contains(&Signal::Emitted((*name).into())))
                .map(|i| i.time_s)
                .collect();
            assert_eq!(times.len(), 1, "{name}");
            assert!(close(times[0], k as f64), "{name} at {}", times[0]);
        }
        // The par joins when the slower branch, the 4.5 s move, ends.
        assert!(run.ended);
        assert!(close(run.instants.last().map_or(0.0, |i| i.time_s), 4.5));
        assert_eq!(targets(&run), [([1.5, 1.5, 0.6], MoveOutcome::Arrived)]);
        // While both branches run, two statements are active.
        assert_eq!(run.instants[10].active.len(), 2);
    }
}

#[test]
fn the_caller_chooses_each_motions_duration() {
    let program = compile("move to (1, 1, 1)\nmove by (0.5, 0, 0)\ngo \"desk\"").expect("valid");
    let run = dry_run(&program, &[], &DryRunOptions::default(), |m| match m {
        Motion::MoveTo { .. } => 1.0,
        Motion::MoveBy { .. } => 0.5,
        _ => f64::NAN, // not a duration: one instant
    })
    .expect("valid");
    let starts: Vec<f64> = run.moves.iter().map(|m| m.start_s).collect();
    assert!(close(starts[0], 0.0) && close(starts[1], 1.0) && close(starts[2], 1.5));
    assert!(run.ended);
    assert!(close(run.instants.last().map_or(0.0, |i| i.time_s), 1.52));
}

#[test]
fn bad_options_are_refused_naming_the_field() {
    let program = compile("wait 1 s").expect("valid");
    let bad = |options: DryRunOptions, inputs: &[TimedSignal]| dry_run(&program, inputs, &options, |_| 1.0).err();
    assert_eq!(
        bad(
            DryRunOptions {
                tick_s: 0.0,
                horizon_s: 1.0
            },
            &[]
        ),
        Some(DryRunError::Tick(0.0))
    );
    assert_eq!(
        bad(
            DryRunOptions {
                tick_s: 0.02,
                horizon_s: 1e9
            },
            &[]
        ),
        Some(DryRunError::Horizon(1e9))
    );
    let late = [TimedSignal {
        at_s: 5.0,
        signal: Signal::Builtin(Builtin::Bump),
    }];
    assert_eq!(
        bad(
            DryRunOptions {
                tick_s: 0.02,
                horizon_s: 1.0
            },
            &late
        ),
        Some(DryRunError::InputTime { index: 0, at_s: 5.0 })
    );
    assert_eq!(
        DryRunError::InputTime { index: 0, at_s: 5.0 }.to_string(),
        "inputs[0].at_s must be between 0 and the horizon (got 5)"
    );
}

#[test]
fn a_trap_brakes_the_move_of_the_branch_it_kills_and_a_weak_abort_starts_nothing_it_kills() {
    let program =
        compile("trap done {\n  par { move to (1, 1, 1) } and { await bump; exit done }\n}\nmove to (2, 2, 1)")
            .expect("valid");
    let bump = [TimedSignal {
        at_s: 1.0,
        signal: Signal::Builtin(Builtin::Bump),
    }];
    let run = dry_run(&program, &bump, &DryRunOptions::default(), |_| 3.0).expect("valid options");
    let outcomes: Vec<MoveOutcome> = run.moves.iter().map(|m| m.outcome).collect();
    assert_eq!(outcomes, [MoveOutcome::Braked, MoveOutcome::Arrived]);
    assert!(close(run.moves[0].end_s.unwrap_or_default(), 1.0) && close(run.moves[1].start_s, 1.0));
    // The body's last reaction would start the second move: it is never started, and never planned.
    let weak = compile("weak abort { move to (1, 1, 1); move to (2, 2, 1) } when bump").expect("valid");
    let at_arrival = [TimedSignal {
        at_s: 2.0,
        signal: Signal::Builtin(Builtin::Bump),
    }];
    let run = dry_run(&weak, &at_arrival, &DryRunOptions::default(), |_| 2.0).expect("valid options");
    assert!(run.ended);
    assert_eq!(run.moves.len(), 1);
    assert_eq!(run.moves[0].outcome, MoveOutcome::Arrived);
}
