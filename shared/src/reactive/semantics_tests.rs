//! The machine's traces against Berry's definitions of each construct. Every trace is computed twice, with
//! the `par` branches evaluated first to last and last to first, and must be the same.

use super::{
    compile, Builtin, Command, Inputs, Machine, MachineError, Motion, MotionId, Reaction, Signal, DEFAULT_TICK_S,
};

fn machine(source: &str) -> Machine {
    let program = compile(source).unwrap_or_else(|e| panic!("{source}: {e:?}"));
    Machine::new(&program, DEFAULT_TICK_S).expect("tick")
}

fn run_machine(mut m: Machine, instants: u64, script: &dyn Fn(u64) -> Inputs) -> Vec<Reaction> {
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
fn run(source: &str, instants: u64, script: impl Fn(u64) -> Inputs) -> Vec<Reaction> {
    let forward = run_machine(machine(source), instants, &script);
    let backward = run_machine(machine(source).reversed(), instants, &script);
    assert_eq!(forward, backward, "par branch order changed the trace of {source}");
    forward
}

fn button(name: &str) -> Signal {
    Signal::Button(name.to_string())
}

/// `signal` at the instants listed.
fn at(signal: Signal, instants: &'static [u64]) -> impl Fn(u64) -> Inputs {
    move |k| {
        if instants.contains(&k) {
            Inputs::signals([signal.clone()])
        } else {
            Inputs::none()
        }
    }
}

/// The instants in which the emitted name was present.
fn when(trace: &[Reaction], name: &str) -> Vec<u64> {
    let signal = Signal::Emitted(name.to_string());
    trace
        .iter()
        .filter(|r| r.present.contains(&signal))
        .map(|r| r.instant)
        .collect()
}

fn end(trace: &[Reaction]) -> Option<u64> {
    trace.iter().find(|r| r.ended).map(|r| r.instant)
}

fn commands(trace: &[Reaction]) -> Vec<(u64, String)> {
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
            prop_assert_eq!(&r.error, &None);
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
