//! The machine's traces against Berry's definitions of each construct. Every trace is computed twice, with
//! the `par` branches evaluated first to last and last to first, and must be the same.

use super::{
    compile, Builtin, Command, Inputs, Machine, MachineError, Motion, MotionId, Reaction, Signal, DEFAULT_TICK_S,
};

pub(super) fn machine(source: &str) -> Machine {
    let program = compile(source).unwrap_or_else(|e| panic!("{source}: {e:?}"));
    Machine::new(&program, DEFAULT_TICK_S).expect("tick")
}

pub(super) fn run_machine(mut m: Machine, instants: u64, script: &dyn Fn(u64) -> Inputs) -> Vec<Reaction> {
    let mut trace = Vec::new();
    for k in 0..instants {
        let r = m.react(&script(k));
        let ended = r.ended;
        trace.push(r);
        if ended {
            break;
        }
    }
    trace
}

/// Runs `source` for at most `instants` instants (stopping at its end), inputs from `script`.
pub(super) fn run(source: &str, instants: u64, script: impl Fn(u64) -> Inputs) -> Vec<Reaction> {
    let forward = run_machine(machine(source), instants, &script);
    let backward = run_machine(machine(source).reversed(), instants, &script);
    assert_eq!(forward, backward, "par branch order changed the trace of {source}");
    forward
}

pub(super) fn button(name: &str) -> Signal {
    Signal::Button(name.to_string())
}

/// `signal` at the instants listed.
pub(super) fn at(signal: Signal, instants: &'static [u64]) -> impl Fn(u64) -> Inputs {
    move |k| {
        if instants.contains(&k) {
            Inputs::signals([signal.clone()])
        } else {
            Inputs::none()
        }
    }
}

/// The instants in which the emitted name was present.
pub(super) fn when(trace: &[Reaction], name: &str) -> Vec<u64> {
    let signal = Signal::Emitted(name.to_string());
    trace
        .iter()
        .filter(|r| r.present.contains(&signal))
        .map(|r| r.instant)
        .collect()
}

pub(super) fn end(trace: &[Reaction]) -> Option<u64> {
    trace.iter().find(|r| r.ended).map(|r| r.instant)
}

pub(super) fn commands(trace: &[Reaction]) -> Vec<(u64, String)> {
    trace
        .iter()
        .flat_map(|r| {
            r.commands.iter().map(move |c| {
                let text = match c {
                    Command::Start { id, .. } => format!("start {}", id.0),
                    Command::Brake { id } => format!("brake {}", id.0),
                    Command::Pause { id } => format!("pause {}", id.0),
                    Command::Resume { id } => format!("resume {}", id.0),
                };
                (r.instant, text)
            })
        })
        .collect()
}

#[test]
fn abort_does_not_fire_in_its_first_instant() {
    let source = "abort { wait 100 ms; emit done } when button red";
    let trace = run(source, 20, at(button("red"), &[0]));
    assert_eq!(when(&trace, "done"), [5]);
    assert_eq!(end(&trace), Some(5));
    let trace = run(source, 20, at(button("red"), &[0, 2]));
    assert_eq!(when(&trace, "done"), Vec::<u64>::new());
    assert_eq!(end(&trace), Some(2));
    let immediate = run(
        "abort { wait 100 ms; emit done } when immediate button red",
        20,
        at(button("red"), &[0]),
    );
    assert_eq!(end(&immediate), Some(0));
}

#[test]
fn strong_abort_kills_the_body_before_it_reacts() {
    let source = "abort { loop { emit ping; await tick } } when button red then { emit handled }";
    let trace = run(source, 20, at(button("red"), &[3]));
    assert_eq!(
        when(&trace, "ping"),
        [0, 1, 2],
        "the body emits nothing in the abort instant"
    );
    assert_eq!(when(&trace, "handled"), [3], "the handler starts in the abort instant");
    assert_eq!(end(&trace), Some(3));

    let motion = run(
        "abort { move to (1, 1, 1) } when bump",
        20,
        at(Signal::Builtin(Builtin::Bump), &[2]),
    );
    assert_eq!(
        commands(&motion),
        [(0, "start 0".to_string()), (2, "brake 0".to_string())]
    );
    assert_eq!(end(&motion), Some(2));
}

#[test]
fn an_abort_by_a_signal_of_another_branch_is_strong_too() {
    let source = "par { abort { loop { emit ping; await tick } } when stop } and { wait 60 ms; emit stop }";
    let trace = run(source, 20, |_| Inputs::none());
    assert_eq!(when(&trace, "stop"), [3]);
    assert_eq!(when(&trace, "ping"), [0, 1, 2]);
    assert_eq!(end(&trace), Some(3));
}

#[test]
fn an_abort_whose_body_ends_skips_its_handler() {
    let trace = run("abort { wait 20 ms } when bump then { emit handled }", 20, |_| {
        Inputs::none()
    });
    assert_eq!(end(&trace), Some(1));
    assert!(when(&trace, "handled").is_empty());
}

#[test]
fn suspend_freezes_a_wait() {
    let source = "suspend { wait 100 ms; emit done } when button hold";
    assert_eq!(when(&run(source, 20, |_| Inputs::none()), "done"), [5]);
    // Frozen for three instants: the wait does not count them.
    assert_eq!(when(&run(source, 20, at(button("hold"), &[2, 3, 4])), "done"), [8]);
    // Not in its first instant (it is not `immediate`).
    assert_eq!(when(&run(source, 20, at(button("hold"), &[0])), "done"), [5]);
    // `immediate`: frozen before it starts.
    let immediate = "suspend { wait 100 ms; emit done } when immediate button hold";
    assert_eq!(when(&run(immediate, 20, at(button("hold"), &[0, 1])), "done"), [7]);
}

#[test]
fn suspend_pauses_a_motion_and_resumes_it_along_its_line() {
    let source = "suspend { move to (1, 1, 1); emit there } when button hold";
    let script = |k| match k {
        2 | 3 => Inputs::signals([button("hold")]),
        6 => Inputs::arrived(MotionId(0)),
        _ => Inputs::none(),
    };
    let trace = run(source, 20, script);
    assert_eq!(
        commands(&trace),
        [
            (0, "start 0".to_string()),
            (2, "pause 0".to_string()),
            (4, "resume 0".to_string())
        ]
    );
    assert_eq!(when(&trace, "there"), [6]);
    assert_eq!(end(&trace), Some(6));
}

#[test]
fn every_restarts_its_body_and_kills_the_previous_one() {
    let bump = Signal::Builtin(Builtin::Bump);
    let source = "every bump { move by (0.1, 0, 0); emit moved }";
    let script = move |k| match k {
        1 | 3 => Inputs::signals([bump.clone()]),
        5 => Inputs::arrived(MotionId(1)),
        _ => Inputs::none(),
    };
    let trace = run(source, 10, script);
    assert_eq!(
        commands(&trace),
        [
            (1, "start 0".to_string()),
            (3, "brake 0".to_string()),
            (3, "start 1".to_string())
        ]
    );
    assert_eq!(when(&trace, "moved"), [5]);
    assert_eq!(end(&trace), None, "every never ends");

    let waits = run(
        "every bump { wait 60 ms; emit done }",
        12,
        at(Signal::Builtin(Builtin::Bump), &[1, 2]),
    );
    assert_eq!(
        when(&waits, "done"),
        [5],
        "the first round was killed by the second bump"
    );
}

#[test]
fn every_waits_for_a_later_instant_unless_immediate() {
    let bump = || at(Signal::Builtin(Builtin::Bump), &[0]);
    assert!(when(&run("every bump { emit round }", 5, bump()), "round").is_empty());
    assert_eq!(
        when(&run("every immediate bump { emit round }", 5, bump()), "round"),
        [0]
    );
}

#[test]
fn par_ends_when_its_last_branch_ends() {
    let trace = run(
        "par { wait 40 ms; emit a } and { wait 100 ms; emit b }\nemit joined",
        20,
        |_| Inputs::none(),
    );
    assert_eq!(when(&trace, "a"), [2]);
    assert_eq!(when(&trace, "b"), [5]);
    assert_eq!(when(&trace, "joined"), [5]);
    assert_eq!(end(&trace), Some(5));
}

#[test]
fn repeat_runs_its_body_count_times() {
    let trace = run("repeat 3 { emit x; wait 20 ms }\nemit after", 20, |_| Inputs::none());
    assert_eq!(when(&trace, "x"), [0, 1, 2]);
    assert_eq!(when(&trace, "after"), [3]);
    assert_eq!(end(&trace), Some(3));
}

#[test]
fn await_within_times_out_into_its_else_branch() {
    let source = "await button go within 100 ms else { emit late }";
    let none = run(source, 20, |_| Inputs::none());
    assert_eq!(when(&none, "late"), [5]);
    assert_eq!(end(&none), Some(5));
    let early = run(source, 20, at(button("go"), &[2]));
    assert!(when(&early, "late").is_empty());
    assert_eq!(end(&early), Some(2));
    // In the timeout's instant the timeout wins (a strong abort of the await); the first instant is not looked at.
    assert_eq!(when(&run(source, 20, at(button("go"), &[5])), "late"), [5]);
    assert_eq!(when(&run(source, 20, at(button("go"), &[0])), "late"), [5]);
    let plain = run("await button go within 100 ms\nemit next", 20, |_| Inputs::none());
    assert_eq!(when(&plain, "next"), [5]);
}

#[test]
fn a_motion_ends_when_the_host_reports_its_own_id() {
    let script = |k| match k {
        2 => Inputs::arrived(MotionId(7)),
        3 => Inputs::arrived(MotionId(0)),
        _ => Inputs::none(),
    };
    let trace = run("move to (1, 1, 1)\nemit done", 10, script);
    assert_eq!(when(&trace, "done"), [3]);
    let arrived = Signal::Builtin(Builtin::Arrived);
    assert!(trace[2].present.contains(&arrived) && trace[3].present.contains(&arrived));
    let Command::Start { motion, line, .. } = &trace[0].commands[0] else {
        panic!("a start")
    };
    assert_eq!(
        (motion, *line),
        (
            &Motion::MoveTo {
                target: [1.0, 1.0, 1.0]
            },
            1
        )
    );
}

#[test]
fn an_emitted_signal_is_seen_by_the_other_branches_in_the_same_instant() {
    let source = "par { loop { await a; emit b } } and { loop { wait 20 ms; emit a } }";
    let trace = run(source, 5, |_| Inputs::none());
    assert_eq!(when(&trace, "a"), [1, 2, 3, 4]);
    assert_eq!(when(&trace, "b"), [1, 2, 3, 4]);
}

#[test]
fn durations_count_instants_of_the_hosts_tick() {
    let program = compile("wait 1 s\nemit done").expect("valid");
    let trace = run_machine(Machine::new(&program, 0.1).expect("tick"), 30, &|_| Inputs::none());
    assert_eq!(when(&trace, "done"), [10]);
    assert_eq!(Machine::new(&program, 0.0).err(), Some(MachineError::Tick(0.0)));
    assert!(Machine::new(&program, f64::NAN).is_err());
}

#[test]
fn await_tick_is_one_instant_and_tick_is_always_present() {
    let trace = run("await tick\nemit x", 5, |_| Inputs::none());
    assert_eq!(when(&trace, "x"), [1]);
    assert!(trace
        .iter()
        .all(|r| r.present.contains(&Signal::Builtin(Builtin::Tick))));
}

#[test]
fn the_active_statements_are_where_the_program_is_paused() {
    let source = "par {\n  wait 1 s\n} and {\n  await bump\n}";
    let trace = run(source, 1, |_| Inputs::none());
    let lines: Vec<(u32, u32)> = trace[0].active.iter().map(|s| (s.start.line, s.start.column)).collect();
    assert_eq!(lines, [(2, 3), (4, 3)]);
}

#[test]
fn killing_a_machine_brakes_its_motions_and_ends_it() {
    let mut m = machine("par { move to (1, 1, 1) } and { wait 1 s }");
    m.react(&Inputs::none());
    assert_eq!(m.running_motions(), [(MotionId(0), false)]);
    assert_eq!(m.kill(), [Command::Brake { id: MotionId(0) }]);
    assert!(m.ended());
    let after = m.react(&Inputs::none());
    assert!(after.ended && after.commands.is_empty());
}

#[test]
fn english_and_french_versions_give_the_same_trace() {
    let en = "par {\n  abort {\n    loop { move by (0.1, 0, 0); emit moved }\n  } when button rouge then { go \"porte\" }\n} and {\n  every choc { wait 40 ms; emit ouch }\n} and {\n  await bump within 1 s else { emit late }\n}";
    let fr = "en parallèle {\n  interrompre {\n    boucle { déplacer de (0.1, 0, 0); émettre moved }\n  } quand bouton rouge puis { aller \"porte\" }\n} et {\n  chaque choc { attendre 40 ms; émettre ouch }\n} et {\n  attendre choc dans 1 s sinon { émettre late }\n}";
    let script = |k: u64| {
        let mut inputs = Inputs::none();
        if k % 7 == 3 {
            inputs.signals.push(Signal::Builtin(Builtin::Bump));
        }
        if k == 30 {
            inputs.signals.push(button("rouge"));
        }
        if k > 0 && k.is_multiple_of(4) {
            inputs.arrived.push(MotionId((k / 4 - 1) as u32));
        }
        inputs
    };
    let a = run(en, 80, script);
    let b = run(fr, 80, script);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.present, y.present, "instant {}", x.instant);
        assert_eq!(commands(std::slice::from_ref(x)), commands(std::slice::from_ref(y)));
    }
    assert!(!when(&a, "ouch").is_empty() && !when(&a, "moved").is_empty());
}

pub(super) fn bump_at(instants: &'static [u64]) -> impl Fn(u64) -> Inputs {
    at(Signal::Builtin(Builtin::Bump), instants)
}

pub(super) const NEVER: [u64; 0] = [];

#[test]
fn present_tests_its_signal_in_this_instant() {
    let source = "present button go { emit yes } else { emit no }\nemit after";
    let with = run(source, 5, at(button("go"), &[0]));
    assert_eq!((when(&with, "yes"), when(&with, "no")), (vec![0], NEVER.to_vec()));
    assert_eq!(
        (when(&with, "after"), end(&with)),
        (vec![0], Some(0)),
        "present takes no time"
    );
    let without = run(source, 5, |_| Inputs::none());
    assert_eq!((when(&without, "yes"), when(&without, "no")), (NEVER.to_vec(), vec![0]));
    // No `else`: nothing happens when S is absent.
    assert_eq!(
        end(&run("present button go { wait 1 s }", 5, |_| Inputs::none())),
        Some(0)
    );
    // A signal emitted by another branch in the same instant is seen, in either order of the branches.
    let seen = run(
        "par { wait 40 ms; emit s } and { wait 40 ms; present s { emit seen } }",
        5,
        |_| Inputs::none(),
    );
    assert_eq!(when(&seen, "seen"), [2]);
    // In a loop, it looks at each instant afresh; its branch may pause.
    let looped = run(
        "loop { present button go { emit yes; pause; emit later } else { pause } }",
        6,
        at(button("go"), &[2, 3]),
    );
    // Instant 3 ends the branch's pause (`later`), the loop restarts in it and tests go afresh.
    assert_eq!(when(&looped, "yes"), [2, 3]);
    assert_eq!(when(&looped, "later"), [3, 4]);
}

#[test]
fn pause_lasts_exactly_one_instant() {
    let trace = run("emit a\npause\nemit b\npause\npause\nemit c", 10, |_| Inputs::none());
    assert_eq!(
        (when(&trace, "a"), when(&trace, "b"), when(&trace, "c")),
        (vec![0], vec![1], vec![3])
    );
    assert_eq!(end(&trace), Some(3));
    assert_eq!(
        when(&run("loop { emit t; pause }", 4, |_| Inputs::none()), "t"),
        [0, 1, 2, 3]
    );
}

#[test]
fn halt_never_ends_until_an_abort_kills_it() {
    let halted = run("par { halt } and { emit x }", 10, |_| Inputs::none());
    assert_eq!((when(&halted, "x"), end(&halted)), (vec![0], None));
    let source = "abort { halt } when button red\nemit after";
    // Not in its first instant (the abort is not immediate).
    let trace = run(source, 10, at(button("red"), &[0, 3]));
    assert_eq!((when(&trace, "after"), end(&trace)), (vec![3], Some(3)));
}

#[test]
fn sustain_emits_in_every_instant_until_killed_or_frozen() {
    let trace = run("abort { sustain s } when button stop", 10, at(button("stop"), &[3]));
    assert_eq!(when(&trace, "s"), [0, 1, 2], "strong abort: not in the killing instant");
    assert_eq!(end(&trace), Some(3));
    let frozen = run("suspend { sustain s } when button hold", 5, at(button("hold"), &[2]));
    assert_eq!(when(&frozen, "s"), [0, 1, 3, 4]);
    // Another branch sees it in the same instant.
    let seen = run("par { sustain s } and { await s; emit seen }", 3, |_| Inputs::none());
    assert_eq!(when(&seen, "seen"), [1]);
}

#[test]
fn loop_each_starts_at_once_and_restarts_at_each_later_signal() {
    let source = "loop { emit start; wait 60 ms; emit done } each bump";
    let quiet = run(source, 10, bump_at(&[0]));
    assert_eq!(
        when(&quiet, "start"),
        [0],
        "a bump in the first instant does not restart it"
    );
    assert_eq!(when(&quiet, "done"), [3]);
    assert_eq!(end(&quiet), None, "it waits for the next bump for ever");
    let bumped = run(source, 12, bump_at(&[2, 7]));
    assert_eq!(
        when(&bumped, "start"),
        [0, 2, 7],
        "restarted in the bump's instant, also after it ended"
    );
    assert_eq!(when(&bumped, "done"), [5, 10]);
    let motion = run("loop { move by (0.1, 0, 0) } each bump", 5, bump_at(&[2]));
    assert_eq!(
        commands(&motion),
        [(0, "start 0".into()), (2, "brake 0".into()), (2, "start 1".into())]
    );
}

#[test]
fn an_exit_kills_every_par_branch_after_they_reacted_in_its_instant() {
    let source = "trap t {\n  par { loop { emit a; pause } } and { loop { emit b; pause } } and { await button x; exit t }\n}\nemit after";
    let trace = run(source, 10, at(button("x"), &[2]));
    // Weak preemption: the other branches still emit in the exit's instant.
    assert_eq!(when(&trace, "a"), [0, 1, 2]);
    assert_eq!(when(&trace, "b"), [0, 1, 2]);
    assert_eq!(
        when(&trace, "after"),
        [2],
        "what follows the trap starts in the same instant"
    );
    assert_eq!(end(&trace), Some(2));
    // An exit in the first instant: the trap ends at once.
    let at_once = run("trap t { par { sustain a } and { exit t } }\nemit after", 5, |_| {
        Inputs::none()
    });
    assert_eq!(
        (when(&at_once, "a"), when(&at_once, "after"), end(&at_once)),
        (vec![0], vec![0], Some(0))
    );
}

#[test]
fn an_exit_brakes_the_motions_of_the_killed_branches() {
    let source = "trap t { par { move to (1, 1, 1) } and { await bump; exit t } }";
    let trace = run(source, 5, bump_at(&[2]));
    assert_eq!(commands(&trace), [(0, "start 0".into()), (2, "brake 0".into())]);
    // A motion the killed branch would start in the exit's instant is never started.
    let never = run(
        "trap t { par { await bump; move to (1, 1, 1) } and { await bump; exit t } }\nemit after",
        5,
        bump_at(&[1]),
    );
    assert_eq!(commands(&never), Vec::<(u64, String)>::new());
    assert_eq!(end(&never), Some(1));
}

#[test]
fn of_two_exits_in_one_instant_the_outermost_wins() {
    let source = "trap outer {\n  trap inner {\n    par { exit inner } and { exit outer }\n  }\n  emit inner_done\n}\nemit outer_done";
    let trace = run(source, 3, |_| Inputs::none());
    assert_eq!(when(&trace, "inner_done"), NEVER);
    assert_eq!(when(&trace, "outer_done"), [0]);
    let inner = run(
        "trap outer { trap inner { exit inner }\nemit inner_done; pause }\nemit outer_done",
        3,
        |_| Inputs::none(),
    );
    assert_eq!(
        (when(&inner, "inner_done"), when(&inner, "outer_done")),
        (vec![0], vec![1])
    );
    // An exit leaves the loops and aborts it is in; the abort's handler does not run.
    let out = run(
        "trap t { loop { abort { await bump; exit t } when button red then { emit handled } } }\nemit after",
        5,
        bump_at(&[2]),
    );
    assert_eq!((when(&out, "after"), when(&out, "handled")), (vec![2], NEVER.to_vec()));
}

#[test]
fn weak_abort_lets_its_body_react_one_last_time() {
    let weak = "weak abort { loop { emit ping; pause } } when button red then { emit handled }";
    let trace = run(weak, 10, at(button("red"), &[0, 3]));
    assert_eq!(
        when(&trace, "ping"),
        [0, 1, 2, 3],
        "the body reacts in the killing instant"
    );
    assert_eq!((when(&trace, "handled"), end(&trace)), (vec![3], Some(3)));
    let strong = run(&weak["weak ".len()..], 10, at(button("red"), &[0, 3]));
    assert_eq!(when(&strong, "ping"), [0, 1, 2]);
    // `immediate`: the first instant of the body, then killed.
    let immediate = run(
        "weak abort { emit first; pause; emit never } when immediate button red",
        5,
        at(button("red"), &[0]),
    );
    assert_eq!(
        (when(&immediate, "first"), when(&immediate, "never")),
        (vec![0], NEVER.to_vec())
    );
    assert_eq!(end(&immediate), Some(0));
    // If the body ends in the killing instant, its end wins: the handler does not run.
    let ends = run(
        "weak abort { wait 40 ms; emit done } when button red then { emit handled }",
        5,
        at(button("red"), &[2]),
    );
    assert_eq!((when(&ends, "done"), when(&ends, "handled")), (vec![2], NEVER.to_vec()));
    // By a signal of another branch.
    let other = run(
        "par { weak abort { loop { emit ping; pause } } when stop } and { wait 60 ms; emit stop }",
        10,
        |_| Inputs::none(),
    );
    assert_eq!((when(&other, "ping"), end(&other)), (vec![0, 1, 2, 3], Some(3)));
    // A motion started in the last reaction is not started; one running is braked.
    let motion = run(
        "weak abort { move to (1, 1, 1); move to (2, 2, 1) } when bump",
        5,
        move |k| match k {
            2 => Inputs {
                signals: vec![Signal::Builtin(Builtin::Bump)],
                arrived: vec![MotionId(0)],
            },
            _ => Inputs::none(),
        },
    );
    assert_eq!(commands(&motion), [(0, "start 0".to_string())]);
    assert_eq!(end(&motion), Some(2));
}

#[test]
fn counted_awaits_and_aborts_count_later_instants_only() {
    let trace = run("await 3 bump\nemit got", 10, bump_at(&[0, 1, 2, 4, 5]));
    assert_eq!(when(&trace, "got"), [4], "the first instant does not count");
    let abort = run(
        "abort { loop { emit ping; pause } } when 2 button red",
        10,
        at(button("red"), &[0, 2, 4]),
    );
    assert_eq!((when(&abort, "ping"), end(&abort)), (vec![0, 1, 2, 3], Some(4)));
    let late = run("await 2 bump within 100 ms else { emit late }", 10, bump_at(&[1]));
    assert_eq!(when(&late, "late"), [5]);
    let tick = run("every 4 tick { emit beat }", 13, |_| Inputs::none());
    assert_eq!(when(&tick, "beat"), [4, 8, 12]);
    let rounds = run("every 2 bump { emit round }", 8, bump_at(&[1, 2, 3, 4, 5]));
    assert_eq!(when(&rounds, "round"), [2, 4], "each round counts afresh");
}

#[test]
fn counters_restart_with_the_abort_around_them() {
    let source = "loop {\n  abort { await 3 bump; emit got } when button red\n}";
    let script = |k| match k {
        1 | 2 | 4 | 5 | 6 => Inputs::signals([Signal::Builtin(Builtin::Bump)]),
        3 => Inputs::signals([button("red")]),
        _ => Inputs::none(),
    };
    assert_eq!(
        when(&run(source, 10, script), "got"),
        [6],
        "the bumps before the red button are forgotten"
    );
    // Without the red button, the third bump.
    assert_eq!(when(&run(source, 10, bump_at(&[1, 2, 4])), "got"), [4]);
}

#[test]
fn time_is_an_event_counted_in_instants() {
    let program = compile("every 2 s { emit beat }").expect("valid");
    let m = Machine::new(&program, 0.5).expect("tick");
    let trace = run_machine(m.clone(), 10, &|_| Inputs::none());
    assert_eq!(when(&trace, "beat"), [4, 8]);
    let backward = run_machine(m.reversed(), 10, &|_| Inputs::none());
    assert_eq!(trace, backward);
    let abort = run("abort { sustain s } when 100 ms\nemit after", 10, |_| Inputs::none());
    assert_eq!(
        (when(&abort, "s"), when(&abort, "after")),
        (vec![0, 1, 2, 3, 4], vec![5])
    );
    // `await 2 s` is `wait 2 s`.
    let wait = run("await 60 ms\nemit after", 10, |_| Inputs::none());
    assert_eq!(when(&wait, "after"), [3]);
}

#[test]
fn the_new_statements_read_the_same_in_french() {
    let en = "trap t { par { loop { present button go { emit yes } else { emit no }; pause } each bump } and { weak abort { sustain s } when 2 button red then { exit t } } and { every 3 tick { await 2 tick; emit c } } }\npause\nhalt";
    let fr = "piège t { en parallèle { boucle { si bouton go { émettre yes } sinon { émettre no }; pause } chaque choc } et { faible interrompre { maintenir s } quand 2 bouton red puis { sortir t } } et { chaque 3 top { attendre 2 top; émettre c } } }\npause\narrêt";
    let script = |k: u64| {
        let mut inputs = Inputs::none();
        if k % 3 == 1 {
            inputs.signals.push(Signal::Builtin(Builtin::Bump));
        }
        if k.is_multiple_of(4) {
            inputs.signals.push(button("go"));
        }
        if k == 5 || k == 9 {
            inputs.signals.push(button("red"));
        }
        inputs
    };
    let (a, b) = (run(en, 30, script), run(fr, 30, script));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((&x.present, x.ended), (&y.present, y.ended), "instant {}", x.instant);
    }
    assert_eq!(
        when(&a, "s"),
        (0..=9).collect::<Vec<_>>(),
        "weak: s in the killing instant too"
    );
    assert_eq!(when(&a, "c"), [5, 8]);
    assert!(!when(&a, "yes").is_empty() && !when(&a, "no").is_empty());
    assert_eq!(end(&a), None, "halt");
    assert!(
        compile("Piege t { sortir t }\narret").is_ok(),
        "without accents, in capitals"
    );
}

#[cfg(not(target_arch = "wasm32"))]
mod properties {
    use std::collections::BTreeSet;

    use proptest::prelude::*;

    use super::*;
    use crate::reactive::arbitrary::{program, BUTTONS};
    use crate::reactive::check;

    /// Runs `m` with a host that reports every moving motion arrived when `step.1` says so, and checks the
    /// host's view at every instant: commands name motions the program started and did not finish, at most
    /// one motion exists at a time, none is left when the program ends.
    fn hosted(mut m: Machine, steps: &[(u8, bool)]) -> Result<Vec<Reaction>, TestCaseError> {
        let mut live: BTreeSet<MotionId> = BTreeSet::new();
        let mut paused: BTreeSet<MotionId> = BTreeSet::new();
        let mut trace = Vec::new();
        for &(what, arrive) in steps {
            let mut inputs = Inputs::none();
            match what {
                0..=5 => inputs
                    .signals
                    .push(Signal::Builtin(Builtin::ALL[usize::from(what) + 1])),
                6..=9 => inputs.signals.push(button(BUTTONS[usize::from(what) - 6])),
                _ => {}
            }
            if arrive {
                inputs.arrived = live.difference(&paused).copied().collect();
                live.retain(|id| !inputs.arrived.contains(id));
            }
            let r = m.react(&inputs);
            // A computation may fail (a division by zero, a value read before any): it ends the program, the
            // same way in any order. A checked program always settles: the causality rule looks at values too.
            prop_assert!(
                r.error != Some(crate::reactive::RuntimeError::NotConstructive),
                "{:?}",
                r.error
            );
            for c in &r.commands {
                match c {
                    Command::Start { id, .. } => prop_assert!(live.insert(*id)),
                    Command::Brake { id } => {
                        prop_assert!(live.remove(id), "brake of {:?}", id);
                        paused.remove(id);
                    }
                    Command::Pause { id } => prop_assert!(live.contains(id) && paused.insert(*id)),
                    Command::Resume { id } => prop_assert!(live.contains(id) && paused.remove(id)),
                }
            }
            prop_assert!(live.len() <= 1, "two motions at once: {:?}", live);
            let running: BTreeSet<MotionId> = m.running_motions().into_iter().map(|(id, _)| id).collect();
            prop_assert_eq!(&running, &live);
            let ended = r.ended;
            trace.push(r);
            if ended {
                prop_assert!(live.is_empty());
                break;
            }
        }
        let brakes: BTreeSet<MotionId> = m
            .kill()
            .into_iter()
            .filter_map(|c| if let Command::Brake { id } = c { Some(id) } else { None })
            .collect();
        prop_assert_eq!(brakes, live);
        prop_assert!(m.running_motions().is_empty() && m.ended());
        Ok(trace)
    }

    const PROGRAM: &str = "par {\n  suspend {\n    abort { loop { move by (0.1, 0, 0); emit moved } } when button red then { move to (1, 1, 1) }\n  } when button hold\n} and {\n  every bump { await tilt within 100 ms else { emit late }; emit checked }\n} and {\n  loop { await moved; emit counted }\n}";

    fn inputs() -> impl Strategy<Value = Vec<(u8, u8)>> {
        proptest::collection::vec((0u8..8, 0u8..6), 1..120)
    }

    fn script(steps: &[(u8, u8)]) -> impl Fn(u64) -> Inputs + '_ {
        move |k| {
            let (what, id) = steps.get(k as usize).copied().unwrap_or((0, 0));
            let mut inputs = Inputs::none();
            match what {
                1 => inputs.signals.push(button("red")),
                2 => inputs.signals.push(button("hold")),
                3 => inputs.signals.push(Signal::Builtin(Builtin::Bump)),
                4 => inputs.signals.push(Signal::Builtin(Builtin::Tilt)),
                5 | 6 => inputs.arrived.push(MotionId(u32::from(id))),
                _ => {}
            }
            inputs
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]
        #[test]
        fn checked_random_programs_are_deterministic_and_move_one_line_at_a_time(
            p in program(),
            steps in proptest::collection::vec((0u8..14, any::<bool>()), 1..60),
        ) {
            // Most random programs are refused (instantaneous loops, motions in two branches, cycles).
            let Ok(checked) = check(p) else { return Ok(()) };
            let machine = Machine::new(&checked, DEFAULT_TICK_S).expect("tick");
            let forward = hosted(machine.clone(), &steps)?;
            let backward = hosted(machine.reversed(), &steps)?;
            prop_assert_eq!(forward, backward);
        }

        #[test]
        fn same_inputs_give_the_same_trace_in_any_branch_order(steps in inputs()) {
            let a = run(PROGRAM, steps.len() as u64, script(&steps));
            let b = run(PROGRAM, steps.len() as u64, script(&steps));
            prop_assert_eq!(&a, &b);
            // At most one motion is ever running and unpaused-or-paused: one robot, one line.
            let mut m = machine(PROGRAM);
            for k in 0..steps.len() as u64 {
                m.react(&script(&steps)(k));
                prop_assert!(m.running_motions().len() <= 1);
            }
        }
    }
}
