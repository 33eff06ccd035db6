//! What the constructiveness analysis accepts and refuses, and what its refusals say.

use super::{analyse, Bound, Outcome, BOUND};
use crate::reactive::ast::Pos;
use crate::reactive::diagnostic::{Code, Cycle, CycleKind, CycleLink, Diagnostic, ExampleEvent, ExampleInstant};
use crate::reactive::{compile, parse, Builtin, Signal};

/// The analysis alone (forced to explore), on a program that parses.
fn explored(source: &str) -> (Outcome, Vec<Diagnostic>) {
    let program = parse(source).unwrap_or_else(|e| panic!("{source}: {e:?}"));
    let mut out = Vec::new();
    let outcome = analyse(&program.body, BOUND, true, &mut out);
    (outcome, out)
}

fn accepted(source: &str) {
    let (outcome, out) = explored(source);
    assert!(
        matches!(outcome, Outcome::Explored { .. }),
        "{source}: {outcome:?} {out:?}"
    );
    // And through the whole checker, with the textual shortcut.
    compile(source).unwrap_or_else(|e| panic!("{source}: {e:?}"));
}

struct Refusal {
    at: (u32, u32),
    signal: String,
    through: Vec<String>,
    kind: CycleKind,
    links: Vec<CycleLink>,
    waiting_at: Vec<Pos>,
    before: Vec<ExampleInstant>,
    instant: ExampleInstant,
}

fn refused(source: &str) -> Refusal {
    let (outcome, out) = explored(source);
    assert_eq!(outcome, Outcome::Refused, "{source}");
    assert_eq!(out.len(), 1, "{source}: {out:?}");
    let errors = compile(source).expect_err(source);
    assert_eq!(errors, out, "{source}: the checker says the same");
    let d = &out[0];
    let Code::CausalityCycle(cycle) = d.code.clone() else {
        panic!("{source}: {d:?}")
    };
    let Cycle {
        signal,
        through,
        kind,
        links,
        waiting_at,
        before,
        instant,
    } = *cycle;
    Refusal {
        at: (d.span.start.line, d.span.start.column),
        signal,
        through,
        kind,
        links,
        waiting_at,
        before,
        instant,
    }
}

/// A link as (tested, its line:column, emitted, its line:column).
type Link = (String, (u32, u32), String, (u32, u32));

fn link(tested: &str, test_at: (u32, u32), emitted: &str, emit_at: (u32, u32)) -> Link {
    (tested.into(), test_at, emitted.into(), emit_at)
}

fn links(r: &Refusal) -> Vec<Link> {
    r.links
        .iter()
        .map(|l| {
            (
                l.tested.clone(),
                (l.test_at.line, l.test_at.column),
                l.emitted.clone(),
                (l.emit_at.line, l.emit_at.column),
            )
        })
        .collect()
}

fn lines(positions: &[Pos]) -> Vec<(u32, u32)> {
    positions.iter().map(|p| (p.line, p.column)).collect()
}

fn nothing() -> ExampleInstant {
    ExampleInstant::default()
}

// ---- what Esterel accepts and the former textual rule refused

#[test]
fn hiphops_causality_test_is_accepted() {
    // HipHop.js test/causality.strl: O is tested at the loop's start and emitted at its end, one instant later.
    let source = "loop {\n  present O { emit I }\n  pause\n  emit O\n}";
    let program = parse(source).expect("parses");
    assert!(
        !super::quick::cyclic_tests(&program.body).is_empty(),
        "the textual rule sees a cycle"
    );
    accepted(source);
}

#[test]
fn berrys_two_branches_restarting_on_each_other_are_accepted() {
    // Berry's OK program (Esterel-in-Racket, esterel-examples/.../ok.rkt): each branch restarts on the other's
    // signal, which it emits one instant later.
    accepted(
        "emit o1\npar {\n  every immediate o1 { pause; emit o2 }\n} and {\n  every immediate o2 { pause; emit o1 }\n}",
    );
    accepted("par { present o1 { emit o2 } } and { pause; present o2 { emit o1 } }");
    accepted("par { loop { present a { pause; emit b }; pause } } and { loop { present b { pause; emit a }; pause } }");
}

#[test]
fn facts_settle_what_the_text_cannot() {
    // The par cannot end (one branch pauses), so `emit s` cannot run: s is absent.
    accepted("par { pause } and { present s { } }\nemit s");
    // s2 is never emitted, so absent; then s1 cannot be emitted.
    accepted("present s1 { }\npresent s2 { emit s1 }");
    accepted("present i { emit tmp }\npresent tmp { emit o1 } else { emit o2 }");
    // The two tests never run in the same instant.
    accepted("loop {\n  present button go { present a { emit b } } else { present b { emit a } }\n  pause\n}");
    // A sustain that a later signal kills: the kill is one instant later.
    accepted("par { abort { sustain s } when t } and { loop { present s { pause; emit t } else { pause } } }");
}

// ---- what Esterel refuses

#[test]
fn present_s_else_emit_s_has_no_answer() {
    let r = refused("present s { } else { emit s }");
    assert_eq!(r.at, (1, 9));
    assert_eq!((r.signal.as_str(), r.through.clone()), ("s", vec!["s".to_string()]));
    assert_eq!(r.kind, CycleKind::NoAnswer);
    assert_eq!(links(&r), [link("s", (1, 9), "s", (1, 22))]);
    assert!(r.waiting_at.is_empty() && r.before.is_empty(), "the first instant");
    assert_eq!(r.instant, nothing());
}

#[test]
fn present_s_then_emit_s_has_two_answers() {
    let r = refused("present s { emit s }");
    assert_eq!(r.kind, CycleKind::SeveralAnswers);
    let r = refused("present s { sustain s }");
    assert_eq!(r.kind, CycleKind::SeveralAnswers);
}

#[test]
fn an_answer_found_only_by_guessing_is_refused_too() {
    // S is emitted either way: one consistent answer, but no fact settles it first.
    assert_eq!(
        refused("present s { emit s } else { emit s }").kind,
        CycleKind::OnlyByGuessing
    );
    // The present's end is unknown until s is: HipHop's causality-error test.
    assert_eq!(refused("present s { }\nemit s").kind, CycleKind::OnlyByGuessing);
    let r = refused("loop {\n  present O { emit I }\n  emit O\n  pause\n}");
    assert_eq!(links(&r), [link("O", (2, 11), "O", (3, 3))]);
}

#[test]
fn a_cycle_through_two_signals_names_both_and_their_lines() {
    let r = refused("par {\n  present a { emit b }\n} and {\n  present b { } else { emit a }\n}");
    assert_eq!(r.kind, CycleKind::NoAnswer);
    assert_eq!(r.at, (2, 11));
    assert_eq!(r.through, ["b", "a"]);
    assert_eq!(
        links(&r),
        [link("a", (2, 11), "b", (2, 15)), link("b", (4, 11), "a", (4, 24))]
    );
}

#[test]
fn the_example_says_how_the_program_gets_there() {
    // Two branches each waiting for the other's signal: both present or both absent, from the second instant.
    let r = refused("par {\n  loop { await a; emit b }\n} and {\n  loop { await b; emit a }\n}");
    assert_eq!(r.kind, CycleKind::SeveralAnswers);
    assert_eq!(r.through, ["b", "a"]);
    assert_eq!(lines(&r.waiting_at), [(2, 10), (4, 10)]);
    assert_eq!(r.before, [nothing()]);
    assert_eq!(r.instant, nothing());

    // After a bump, the abort's body emits x unless y, and y comes with x: only in the instant the wait ends.
    let r = refused("await bump\npar {\n  abort { loop { emit x; wait 1 s } } when y\n} and {\n  await x\n  emit y\n}");
    assert_eq!(r.kind, CycleKind::NoAnswer);
    assert_eq!(lines(&r.waiting_at), [(3, 26), (5, 3)]);
    let bump = ExampleInstant {
        inputs: vec![Signal::Builtin(Builtin::Bump)],
        events: vec![],
    };
    assert_eq!(r.before, [nothing(), bump]);
    assert_eq!(r.instant.events, [ExampleEvent::WaitEnds { at: r.waiting_at[0] }]);

    // The refusal needs a button: the instant has it, and nothing else.
    let r = refused("loop {\n  present button red { present s { } else { emit s } }\n  pause\n}");
    assert_eq!(
        r.instant,
        ExampleInstant {
            inputs: vec![Signal::Button("red".into())],
            events: vec![]
        }
    );
    assert!(r.before.is_empty());
}

#[test]
fn suspend_and_abort_tests_are_tests_like_present() {
    // Esterel-in-Racket's non-constructive.rkt: the suspend tests s, which its body emits when not frozen.
    let r = refused("suspend { pause; emit s } when s");
    assert_eq!(r.kind, CycleKind::NoAnswer);
    assert_eq!(r.before, [nothing()]);
    refused("abort {\n  wait 1 s\n  emit s\n} when s");
    refused("loop { emit s; pause } each s");
    refused("loop {\n  trap t { every s { exit t } }\n  emit s\n}");
    // A weak abort lets its body react: the emit runs whatever s, and s is settled.
    accepted("weak abort { loop { emit s; pause } } when s");
    // A strong one does not: s would be present only if absent.
    assert_eq!(
        refused("abort { loop { emit s; pause } } when s").kind,
        CycleKind::NoAnswer
    );
}

#[test]
fn what_the_former_textual_rule_let_through_is_refused() {
    // Found by the property test below. In the instant of `go`: c present → the await ends, the body with it,
    // and the handler does not run; c absent → the body is killed and the handler emits c. The machine failed
    // at run time on it.
    let r = refused("weak abort { await c } when button go then { emit c }");
    assert_eq!(r.kind, CycleKind::NoAnswer);
    assert_eq!(r.before, [nothing()]);
    assert_eq!(r.instant.inputs, [Signal::Button("go".into())]);
    // The par completes (by the exit) only once every branch is known, and the `loop … each` branch is known
    // only once `done` is (Berry's Must; the Racket calculus and the circuit translation agree).
    let r = refused(
        "trap t {
  par { loop { } each done } and { pause; exit t }
}
sustain done",
    );
    assert_eq!(r.kind, CycleKind::OnlyByGuessing);
    assert_eq!(links(&r), [link("done", (2, 23), "done", (4, 1))]);
}

#[test]
fn the_potop_butucaru_programs_are_refused() {
    // From Esterel-in-Racket's non-constructive.rkt ("all from Dumitru Potop-Butucaru").
    refused(
        "par { present A { emit C; emit B } else { emit C } }\nand { present B { emit C; emit A } else { emit C } }\nand { present C { emit A; emit B } }",
    );
    refused("present S { par { emit V } and { present U { emit S } } } else { par { emit U } and { present V { emit S } } }");
    refused("present S { emit U } else { emit U }\npresent U { emit S }");
}

#[test]
fn counts_and_waits_are_free_choices_so_the_host_tick_does_not_matter() {
    // Whatever the count, the instant the third bump comes is one where s is tested and emitted.
    let r = refused("await 3 bump\npresent s { } else { emit s }");
    assert_eq!(
        r.instant,
        ExampleInstant {
            inputs: vec![Signal::Builtin(Builtin::Bump)],
            events: vec![ExampleEvent::CountReached {
                at: Pos {
                    line: 1,
                    column: 7,
                    offset: 6
                }
            }]
        }
    );
    let r = refused("repeat 3 { pause }\npresent s { } else { emit s }");
    assert_eq!(r.instant.events.len(), 1, "{:?}", r.instant);
    assert!(matches!(r.instant.events[0], ExampleEvent::LastRound { .. }));
    accepted("repeat 3 { present s { emit t }; pause }\nemit s");
    let r = refused("await bump within 2 s else { present s { } else { emit s } }");
    assert!(matches!(r.instant.events[..], [ExampleEvent::TimesOut { .. }]));
}

#[test]
fn the_bound_refuses_a_program_too_large_to_check_and_says_so() {
    // Eight branches of eight awaits of their own buttons: 8^8 states, and a textual cycle to settle.
    let mut source = String::from("par { loop { present o { emit i }; pause; emit o } }");
    for b in 0..8 {
        source.push_str("\nand { loop {");
        for k in 0..8 {
            source.push_str(&format!(" await button b{b}; emit e{b}_{k};"));
        }
        source.push_str(" } }");
    }
    let program = parse(&source).expect("parses");
    let mut out = Vec::new();
    let small = Bound {
        states: 2_000,
        work: 2_000_000,
    };
    assert_eq!(analyse(&program.body, small, false, &mut out), Outcome::Refused);
    assert_eq!(out.len(), 1);
    let Code::CausalityTooLarge { states, signals } = &out[0].code else {
        panic!("{out:?}")
    };
    assert!(*states <= 2_000, "{states}");
    assert_eq!(signals, &["o".to_string()]);
    assert_eq!((out[0].span.start.line, out[0].span.start.column), (1, 22));
}

/// Nested local signals double the lowered program at each level (fresh and resumed incarnations): thirty of
/// them around a cycle are refused as too large before the lowering spends any memory, not lowered 2^30 times.
#[test]
fn deeply_nested_local_signals_are_too_large_not_a_memory_blow_up() {
    let depth = 30;
    let mut source = String::new();
    for k in 0..depth {
        source.push_str(&format!("signal s{k} {{ "));
    }
    source.push_str("loop { present o { emit i }; pause; emit o }");
    source.push_str(&" }".repeat(depth));
    let program = parse(&source).expect("parses");
    let mut out = Vec::new();
    assert_eq!(analyse(&program.body, BOUND, false, &mut out), Outcome::Refused);
    let Code::CausalityTooLarge { states, signals } = &out[0].code else {
        panic!("{out:?}")
    };
    assert_eq!(*states, 0);
    assert_eq!(signals, &["o".to_string()]);
    // Ten levels lower to about 2^10 copies: still checked, and accepted.
    let shallow = format!(
        "{}loop {{ present o {{ emit i }}; pause; emit o }}{}",
        (0..10).map(|k| format!("signal s{k} {{ ")).collect::<String>(),
        " }".repeat(10)
    );
    let program = parse(&shallow).expect("parses");
    let mut out = Vec::new();
    assert!(
        matches!(analyse(&program.body, BOUND, false, &mut out), Outcome::Explored { .. }),
        "{out:?}"
    );
}

/// The new statements: a value read waits for its signal's emits only where it decides something (`if`); a
/// value computed from itself is refused before anything runs; a local signal has its own slots.
#[test]
fn values_and_local_signals() {
    // `?S` seen in its instant, emitted after the read (the machine settles on it).
    accepted("pause\nemit x(?h + 1)\nemit h(1)");
    accepted("par { emit h(0.8) } and { emit copy(?h * 2) }");
    // Data tests and `pre` are free: both ways explored.
    accepted("loop { if pre(S) { emit O }; emit S; pause }");
    accepted("var n = 0\nloop { n = n + 1; if n > 3 { emit big }; pause }");
    // Esterel's reincarnation example: the starting round's S is its own.
    accepted("loop { signal S { present S { emit O }; pause; emit S } }");
    accepted("loop { present S { emit O }; pause; emit S }");
    for (source, signal, through) in [
        ("emit S(?S + 1)", "S", vec!["S"]),
        ("var x = ?S\nemit S(x)", "S", vec!["S"]),
        ("par { emit a(?b) } and { emit b(?a) }", "b", vec!["a", "b"]),
    ] {
        let (outcome, out) = explored(source);
        assert_eq!(outcome, Outcome::Refused, "{source}");
        assert_eq!(
            out.iter().map(|d| d.code.clone()).collect::<Vec<_>>(),
            [Code::ValueCycle {
                signal: signal.into(),
                through: through.into_iter().map(String::from).collect()
            }],
            "{source}"
        );
        assert!(compile(source).is_err());
    }
    // An `if` on `?h` decides an emit of h: a causality cycle of h (a value cycle if the emit gives a value).
    let r = refused("emit h(1)\nif ?h > 0 { emit h }");
    assert_eq!((r.signal.as_str(), r.through), ("h", vec!["h".to_string()]));
}

/// The analysis against the machine: on random programs, every instant the machine (`step.rs`) reacts is one
/// of the analysis's for the same inputs (same names present, same state left, counts and arrivals aside), so
/// what the analysis settles covers what the machine does; and the textual shortcut never clears a program the
/// exploration refuses.
#[cfg(not(target_arch = "wasm32"))]
mod properties {
    use std::collections::{BTreeMap, BTreeSet};

    use proptest::prelude::*;

    use super::super::eval::{Choices, Key, Out, A};
    use super::super::explore::{instant, Instant as Abstract};
    use super::super::ir;
    use super::*;
    use crate::reactive::arbitrary::{program, BUTTONS};
    use crate::reactive::ast::Program;
    use crate::reactive::command::MotionId;
    use crate::reactive::step::{Emissions, Instant, Memory, Outcome as StepOutcome, St, TICK};

    fn abstracted(st: &St) -> A {
        let b = |st: &St| Box::new(abstracted(st));
        match st {
            St::Motion { .. } => A::Motion,
            St::Wait { .. } => A::Wait,
            St::Seq { index, child, .. } => A::Seq(*index as u32, b(child)),
            St::Local { child, .. } => A::Local(b(child)),
            St::Repeat { child, .. } => A::Repeat(b(child)),
            St::Loop { child } => A::Loop(b(child)),
            St::Par { branches } => A::Par(branches.iter().map(|s| s.as_ref().map(abstracted)).collect()),
            St::Await { .. } => A::Await,
            St::AwaitElse { child } => A::AwaitElse(b(child)),
            St::Abort { body, .. } => A::Abort(b(body)),
            St::AbortHandler { child } => A::AbortHandler(b(child)),
            St::Suspend { child } => A::Suspend(child.as_deref().map(b)),
            St::Every { body, .. } => A::Every(body.as_deref().map(b)),
            St::Present { then, child } => A::Present(*then, b(child)),
            St::Pause => A::Pause,
            St::Sustain => A::Sustain,
            St::Trap { child } => A::Trap(b(child)),
            St::Halted => A::Halted,
        }
    }

    fn no_instantaneous_loop(p: &Program) -> bool {
        match crate::reactive::check(p.clone()) {
            Ok(_) => true,
            Err(errors) => !errors.iter().any(|d| matches!(d.code, Code::InstantaneousLoop { .. })),
        }
    }

    /// The machine's reaction, as `Machine::react` finds it (iterating on the assumed names).
    fn machine_instant(
        p: &Program,
        st: Option<St>,
        present: &BTreeSet<crate::reactive::Signal>,
        finished: BTreeSet<MotionId>,
        next_id: &mut u32,
        incarnations: &mut BTreeMap<usize, u32>,
    ) -> Option<(BTreeSet<String>, StepOutcome, bool)> {
        let mut assumed = Emissions::default();
        let memory = Memory::default();
        for _ in 0..64 {
            let mut now = Instant {
                inputs: present,
                assumed: &assumed,
                memory: &memory,
                emitted: Emissions::default(),
                commands: Vec::new(),
                finished: finished.clone(),
                next_id: *next_id,
                tick_s: 0.02,
                reverse_par: false,
                traps: Vec::new(),
                scopes: Vec::new(),
                frames: Vec::new(),
                incarnations: incarnations.clone(),
                errors: Vec::new(),
                ended_vars: Vec::new(),
            };
            let outcome = match st.clone() {
                None => now.start_seq(&p.body, 0),
                Some(st) => now.resume_seq(&p.body, st),
            };
            if now.emitted != assumed {
                assumed = now.emitted;
                continue;
            }
            *next_id = now.next_id;
            *incarnations = now.incarnations;
            let names = now.emitted.present.iter().map(|k| k.name().to_string()).collect();
            // A run-time error (a value missing, two values) ends the program: not a stuck instant.
            return Some((names, outcome, !now.errors.is_empty()));
        }
        None
    }

    /// Every settled instant of the analysis from `from`, the inputs fixed as `present` says.
    fn abstract_instants(
        lowered: &ir::Program,
        from: Option<&A>,
        present: &BTreeSet<crate::reactive::Signal>,
    ) -> Result<Vec<(BTreeSet<String>, Out)>, TestCaseError> {
        let mut found = Vec::new();
        let mut pending = vec![Choices::default()];
        let mut work = 0;
        while let Some(choices) = pending.pop() {
            match instant(lowered, from, &choices, &mut work) {
                Abstract::Needs(key @ Key::Input(n)) => {
                    pending.push(choices.with(key, present.contains(&lowered.inputs[n])));
                }
                Abstract::Needs(key) => {
                    pending.push(choices.with(key, true));
                    pending.push(choices.with(key, false));
                }
                Abstract::Settled(out, env) => {
                    let names = (0..env.len())
                        .filter(|&i| env[i] == super::super::eval::T3::Present)
                        .map(|i| lowered.names[i].clone())
                        .collect();
                    found.push((names, out));
                }
                Abstract::Unsettled { .. } => {
                    return Err(TestCaseError::fail("an accepted program has an unsettled instant"));
                }
            }
        }
        Ok(found)
    }

    use crate::reactive::ast::{Signal as Sig, SignalRef, Span, Stmt, StmtKind};

    fn node(kind: StmtKind) -> Stmt {
        Stmt {
            kind,
            span: Span::default(),
        }
    }

    /// Programs made of signals only: three names and a button, tested and emitted every which way (the
    /// shared generator's programs mostly move).
    fn signal_program() -> impl Strategy<Value = Program> {
        let name = proptest::sample::select(vec!["a", "b", "c"]);
        let tested = prop_oneof![
            3 => name.clone().prop_map(|n| Sig::Emitted(n.into())),
            1 => Just(Sig::Button("go".into())),
        ];
        let test = (tested, any::<bool>()).prop_map(|(signal, immediate)| SignalRef {
            signal,
            span: Span::default(),
            immediate,
            count: None,
        });
        let plain = test.clone().prop_map(|mut t| {
            t.immediate = false;
            t
        });
        let leaf = prop_oneof![
            3 => name.clone().prop_map(|n| node(StmtKind::Emit { name: n.into() })),
            2 => Just(node(StmtKind::Pause)),
            1 => plain.clone().prop_map(|signal| node(StmtKind::Await { signal, within: None })),
            1 => name.prop_map(|n| node(StmtKind::Sustain { name: n.into() })),
            1 => Just(node(StmtKind::Exit { name: "t".into() })),
        ];
        let statement = leaf.prop_recursive(4, 32, 3, move |inner| {
            let body = proptest::collection::vec(inner, 0..3);
            let paused = body.clone().prop_map(|mut b| {
                b.push(node(StmtKind::Pause));
                b
            });
            prop_oneof![
                (plain.clone(), body.clone(), proptest::option::of(body.clone())).prop_map(
                    |(signal, then, otherwise)| node(StmtKind::Present {
                        signal,
                        then,
                        otherwise
                    })
                ),
                proptest::collection::vec(body.clone(), 2..4).prop_map(|branches| node(StmtKind::Par { branches })),
                paused.clone().prop_map(|body| node(StmtKind::Loop { body })),
                (
                    body.clone(),
                    test.clone(),
                    proptest::option::of(body.clone()),
                    any::<bool>()
                )
                    .prop_map(|(body, signal, handler, weak)| node(StmtKind::Abort {
                        body,
                        signal,
                        handler,
                        weak
                    })),
                (body.clone(), test.clone()).prop_map(|(body, signal)| node(StmtKind::Suspend { body, signal })),
                (test.clone(), body.clone()).prop_map(|(signal, body)| node(StmtKind::Every { signal, body })),
                (body.clone(), plain.clone()).prop_map(|(body, signal)| node(StmtKind::LoopEach { body, signal })),
                body.prop_map(|body| node(StmtKind::Trap { name: "t".into(), body })),
            ]
        });
        proptest::collection::vec(statement, 1..4).prop_map(|body| Program { body })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]
        #[test]
        fn the_machine_does_what_the_analysis_settled(
            p in prop_oneof![program(), signal_program()],
            steps in proptest::collection::vec((0u8..14, any::<bool>()), 1..40),
        ) {
            if !no_instantaneous_loop(&p) {
                return Ok(());
            }
            let mut out = Vec::new();
            let outcome = analyse(&p.body, BOUND, true, &mut out);
            if outcome == Outcome::Refused {
                // A value cycle is refused before the shortcut is looked at (`data.rs`).
                if out.iter().any(|d| matches!(d.code, Code::ValueCycle { .. })) {
                    return Ok(());
                }
                prop_assert!(
                    !super::super::quick::cyclic_tests(&p.body).is_empty(),
                    "the textual shortcut clears a program the exploration refuses: {:?}", out
                );
                return Ok(());
            }
            let lowered = ir::Program::lower(&p.body);
            let mut st: Option<St> = None;
            let mut next_id = 0;
            let mut incarnations = BTreeMap::new();
            for (k, &(what, arrive)) in steps.iter().enumerate() {
                let mut present: BTreeSet<crate::reactive::Signal> = BTreeSet::from([TICK]);
                match what {
                    0..=5 => {
                        present.insert(crate::reactive::Signal::Builtin(Builtin::ALL[usize::from(what) + 1]));
                    }
                    6..=9 => {
                        present.insert(crate::reactive::Signal::Button(BUTTONS[usize::from(what) - 6].into()));
                    }
                    10 | 11 => {
                        present.insert(crate::reactive::Signal::Button("go".into()));
                    }
                    _ => {}
                }
                let mut finished = BTreeSet::new();
                if arrive {
                    let mut running = Vec::new();
                    if let Some(st) = &st {
                        st.motions(&mut running);
                    }
                    finished.extend(running.into_iter().map(|(id, _)| id));
                    if !finished.is_empty() {
                        present.insert(crate::reactive::Signal::Builtin(Builtin::Arrived));
                    }
                }
                let from = st.as_ref().map(abstracted);
                let Some((emitted, outcome, errored)) = machine_instant(&p, st.take(), &present, finished, &mut next_id, &mut incarnations) else {
                    return Err(TestCaseError::fail(format!("the machine did not settle at instant {k}")));
                };
                if errored {
                    break;
                }
                let next = match &outcome {
                    StepOutcome::Paused(s) => Some(abstracted(s)),
                    _ => None,
                };
                let options = abstract_instants(&lowered, from.as_ref(), &present)?;
                let matched = options.iter().any(|(names, out)| {
                    *names == emitted
                        && match (out, &next) {
                            (Out::Paused(a), Some(b)) => a == b,
                            (Out::Paused(_), None) | (_, Some(_)) => false,
                            _ => true,
                        }
                });
                prop_assert!(matched, "instant {}: the machine emitted {:?} and left {:?}; the analysis: {:?}",
                    k, emitted, next, options);
                match outcome {
                    StepOutcome::Paused(s) => st = Some(s),
                    _ => break,
                }
            }
        }
    }
}
