//! Every example the editor offers parses, checks without a warning and does what its comment says, in both
//! keyword sets, run through the machine by the dry run (each move takes half a second).

use cablebot_shared::reactive::{
    compile, dry_run, examples::EXAMPLES, DryRun, DryRunOptions, Lang, Motion, MoveOutcome, Signal, TimedSignal,
};

fn button(name: &str, at_s: f64) -> TimedSignal {
    TimedSignal {
        at_s,
        signal: Signal::Button(name.into()),
    }
}

fn bump(at_s: f64) -> TimedSignal {
    TimedSignal {
        at_s,
        signal: Signal::Builtin(cablebot_shared::reactive::Builtin::Bump),
    }
}

fn run(id: &str, lang: Lang, inputs: &[TimedSignal], horizon_s: f64) -> DryRun {
    let example = EXAMPLES.iter().find(|e| e.id == id).expect("example");
    let program = compile(example.source(lang)).unwrap_or_else(|e| panic!("{id} {lang:?}: {e:?}"));
    let options = DryRunOptions {
        tick_s: 0.02,
        horizon_s,
    };
    dry_run(&program, inputs, &options, |_| 0.5).expect("dry run")
}

/// The times (seconds) at which the signal was present.
fn times(run: &DryRun, name: &str) -> Vec<f64> {
    let signal = Signal::Emitted(name.into());
    run.instants
        .iter()
        .filter(|i| i.present.contains(&signal))
        .map(|i| (i.time_s * 100.0).round() / 100.0)
        .collect()
}

fn values(run: &DryRun, name: &str) -> Vec<(f64, f64)> {
    run.instants
        .iter()
        .flat_map(|i| {
            i.values
                .iter()
                .filter(|v| v.name == name)
                .map(move |v| ((i.time_s * 100.0).round() / 100.0, v.value))
        })
        .collect()
}

/// Both languages: the same moves, the same number of instants, the same signals renamed.
fn both(id: &str, inputs: &[TimedSignal], horizon_s: f64, names: &[(&str, &str)]) -> DryRun {
    let en = run(id, Lang::En, inputs, horizon_s);
    let fr_inputs: Vec<TimedSignal> = inputs
        .iter()
        .map(|t| match &t.signal {
            Signal::Button(b) => button(names.iter().find(|(e, _)| e == b).map_or(b, |(_, f)| f), t.at_s),
            _ => t.clone(),
        })
        .collect();
    let fr = run(id, Lang::Fr, &fr_inputs, horizon_s);
    assert_eq!(en.instants.len(), fr.instants.len(), "{id}");
    assert_eq!(
        en.moves
            .iter()
            .map(|m| (&m.motion, m.start_s, m.outcome))
            .collect::<Vec<_>>(),
        fr.moves
            .iter()
            .map(|m| (&m.motion, m.start_s, m.outcome))
            .collect::<Vec<_>>(),
        "{id}"
    );
    for (e, f) in names {
        assert_eq!(times(&en, e), times(&fr, f), "{id}: {e} / {f}");
        assert_eq!(values(&en, e).len(), values(&fr, f).len(), "{id}: {e} / {f}");
    }
    assert_eq!(en.error, None);
    en
}

#[test]
fn every_example_compiles_without_warnings_in_both_languages() {
    assert_eq!(EXAMPLES.len(), 8);
    for example in EXAMPLES {
        for lang in [Lang::En, Lang::Fr] {
            let checked = compile(example.source(lang)).unwrap_or_else(|e| panic!("{} {lang:?}: {e:?}", example.id));
            assert!(
                checked.warnings().is_empty(),
                "{} {lang:?}: {:?}",
                example.id,
                checked.warnings()
            );
            // Every point is inside the default robot's square, below its 2 m coils.
            for (_, motion) in checked.motions() {
                if let Motion::MoveTo { target: [x, y, z] } = motion {
                    assert!((0.5..=2.5).contains(x) && (0.5..=2.5).contains(y) && (0.3..=1.5).contains(z));
                }
            }
        }
    }
}

#[test]
fn abro_waits_for_a_and_b_in_any_order_and_r_starts_again() {
    let names = [("o", "o"), ("a", "a"), ("b", "b"), ("r", "r")];
    let run = both(
        "abro",
        &[
            button("b", 1.0),
            button("a", 2.0),
            button("r", 4.0),
            button("a", 5.0),
            button("b", 6.0),
        ],
        8.0,
        &names,
    );
    assert_eq!(times(&run, "o"), [2.0, 6.0], "after both, again after r and both");
    assert_eq!(run.moves[0].start_s, 2.0);
    // r at 4 s: the second move (2.5 s – 3 s) is over; nothing to brake, it waits for a and b again.
    assert!(run.moves.iter().all(|m| m.outcome != MoveOutcome::Braked));
    let only_a = both("abro", &[button("a", 1.0), button("a", 2.0)], 4.0, &names);
    assert!(times(&only_a, "o").is_empty() && only_a.moves.is_empty());
}

#[test]
fn the_seat_belt_sounds_the_alarm_5_s_after_the_key_for_10_s_at_most() {
    let names = [
        ("alarm", "alarme"),
        ("key_on", "contact"),
        ("belt", "ceinture"),
        ("key_off", "coupé"),
    ];
    let alarm = both("seat_belt", &[button("key_on", 1.0)], 20.0, &names);
    let t = times(&alarm, "alarm");
    assert_eq!((t.first(), t.last()), (Some(&6.0), Some(&15.98)), "from 6 s, for 10 s");
    let belt = both("seat_belt", &[button("key_on", 1.0), button("belt", 3.0)], 20.0, &names);
    assert!(times(&belt, "alarm").is_empty());
    let off = both(
        "seat_belt",
        &[button("key_on", 1.0), button("key_off", 8.0)],
        20.0,
        &names,
    );
    assert_eq!(times(&off, "alarm").last(), Some(&7.98));
}

#[test]
fn the_runner_counts_three_laps_then_goes_home_to_rest() {
    let names = [
        ("lap", "tour"),
        ("rest", "repos"),
        ("step", "pas"),
        ("morning", "matin"),
    ];
    let run = both("runner", &[button("morning", 0.5), bump(1.0)], 12.0, &names);
    // Four moves of 0.5 s a lap, from 0.5 s: laps at 2.5, 4.5 and 6.5 s.
    assert_eq!(values(&run, "lap"), [(2.5, 1.0), (4.5, 2.0), (6.5, 3.0)]);
    assert_eq!(times(&run, "step"), [1.0]);
    let home = run.moves.last().expect("moves");
    assert_eq!(
        home.motion,
        Motion::MoveTo {
            target: [1.5, 1.5, 1.0]
        }
    );
    assert_eq!(home.start_s, 6.5, "home at once after the third lap");
    assert_eq!(times(&run, "rest"), [7.0]);
    assert_eq!(
        run.moves.len(),
        13,
        "the move the last lap would start is never started"
    );
}

#[test]
fn the_stopwatch_shows_the_time_as_a_valued_signal() {
    let names = [
        ("time", "temps"),
        ("lap_time", "temps_tour"),
        ("start", "départ"),
        ("stop", "stop"),
        ("lap", "intermédiaire"),
    ];
    let run = both(
        "stopwatch",
        &[
            button("start", 1.0),
            button("lap", 2.0),
            button("stop", 3.0),
            button("lap", 4.0),
        ],
        5.0,
        &names,
    );
    let time = values(&run, "time");
    assert_eq!(time.first(), Some(&(0.0, 0.0)));
    assert_eq!(time.last().map(|t| t.1), Some(1.9), "stopped after 1.9 s of tenths");
    let laps = values(&run, "lap_time");
    assert_eq!(laps.len(), 2);
    assert!(
        (laps[0].1 - 1.0).abs() < 1e-9 && (laps[1].1 - 1.9).abs() < 1e-9,
        "{laps:?}"
    );
}

#[test]
fn three_bumps_then_home() {
    let names = [("count", "compte")];
    let run = both("three_bumps", &[bump(1.0), bump(2.0), bump(3.2)], 10.0, &names);
    assert_eq!(values(&run, "count"), [(1.0, 1.0), (2.0, 2.0), (3.2, 3.0)]);
    let home = run.moves.last().expect("moves");
    assert_eq!(
        (home.motion.clone(), home.start_s),
        (
            Motion::MoveTo {
                target: [1.5, 1.5, 1.0]
            },
            3.2
        )
    );
    assert!(run.ended, "the program ends at home");
}
