//! Local signals, `pre`, valued signals, variables and arithmetic, instant by instant. Every trace is computed
//! with the `par` branches evaluated both ways (`run`), and must be the same.

use super::semantics_tests::{at, bump_at, button, commands, end, machine, run, run_machine, when, NEVER};
use super::{compile, Code, Command, Inputs, Machine, Motion, MotionId, Reaction, RuntimeError, DEFAULT_TICK_S};

/// `(instant, value)` of each instant in which `name` carried a value.
fn values(trace: &[Reaction], name: &str) -> Vec<(u64, f64)> {
    trace
        .iter()
        .flat_map(|r| r.values.iter().filter(|v| v.name == name).map(|v| (r.instant, v.value)))
        .collect()
}

/// `(instant, value)` of the variable `name` at the end of each instant.
fn variable(trace: &[Reaction], name: &str) -> Vec<(u64, f64)> {
    trace
        .iter()
        .flat_map(|r| {
            r.variables
                .iter()
                .filter(|v| v.name == name)
                .map(|v| (r.instant, v.value))
        })
        .collect()
}

fn error(trace: &[Reaction]) -> Option<(u64, RuntimeError)> {
    trace.iter().find_map(|r| r.error.clone().map(|e| (r.instant, e)))
}

fn refused(source: &str) -> Vec<(u32, u32, Code)> {
    compile(source)
        .expect_err(source)
        .into_iter()
        .filter(|d| d.is_error())
        .map(|d| (d.span.start.line, d.span.start.column, d.code))
        .collect()
}

/// The same reactions, whatever the source's spans (an English and a French program).
fn same(a: &[Reaction], b: &[Reaction]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(
            (&x.present, &x.values, &x.variables, x.ended, x.active.len()),
            (&y.present, &y.values, &y.variables, y.ended, y.active.len()),
            "instant {}",
            x.instant
        );
        assert_eq!(x.error.is_some(), y.error.is_some());
    }
    assert_eq!(commands(a), commands(b));
}

fn quiet(_: u64) -> Inputs {
    Inputs::none()
}

// --- local signals

#[test]
fn a_local_signal_is_seen_inside_its_block_only() {
    // Inside: another branch of the block hears it in the same instant.
    let inside = run(
        "signal S {\n  par { pause; emit S } and { await S; emit got }\n}",
        5,
        quiet,
    );
    assert_eq!((when(&inside, "got"), end(&inside)), (vec![1], Some(1)));
    // Outside, the same name is another signal: the branch that tests it never hears the local one.
    let outside = run(
        "par { signal S { emit S; pause } } and { present S { emit heard } }",
        5,
        quiet,
    );
    assert_eq!(when(&outside, "heard"), NEVER);
    // And inside, the local signal hides the program's own S, present in the same instant.
    let hidden = run(
        "emit S\nsignal S { present S { emit inner } else { emit fresh } }",
        5,
        quiet,
    );
    assert_eq!(
        (when(&hidden, "inner"), when(&hidden, "fresh")),
        (NEVER.to_vec(), vec![0])
    );
}

#[test]
fn a_local_signal_is_fresh_in_each_loop_round_even_in_the_instant_the_rounds_meet() {
    // Esterel's reincarnation example: the round that ends emits S, the round that starts in that instant
    // tests its own, new S — absent. (Accepted, as by Esterel: the
    // constructiveness analysis gives each incarnation its own status.)
    let local = "loop { signal S { present S { emit O }; pause; emit S } }";
    let m = Machine::new(&compile(local).expect("accepted"), DEFAULT_TICK_S).expect("tick");
    let trace = run_machine(m.clone(), 6, &quiet);
    let backward = run_machine(m.reversed(), 6, &quiet);
    assert_eq!(trace, backward);
    assert_eq!(
        when(&trace, "O"),
        NEVER,
        "a new incarnation does not see the old one's S"
    );
    assert_eq!(when(&trace, "S"), [1, 2, 3, 4, 5]);
    // The same loop with the program's own S: the new round sees the S the old one emitted in that instant.
    let global = "loop { present S { emit O }; pause; emit S }";
    let trace = run_machine(
        Machine::new(&compile(global).expect("accepted"), DEFAULT_TICK_S).expect("tick"),
        6,
        &quiet,
    );
    assert_eq!(when(&trace, "O"), [1, 2, 3, 4, 5]);

    // Accepted by the checker: `pre(S)` of a fresh incarnation is false, even though the last round's S was
    // present in the previous instant.
    let fresh = run("loop { signal S { if pre(S) { emit O }; emit S; pause } }", 6, quiet);
    assert_eq!(when(&fresh, "O"), NEVER);
    let kept = run("loop { if pre(S) { emit O }; emit S; pause }", 6, quiet);
    assert_eq!(when(&kept, "O"), [1, 2, 3, 4, 5]);

    // Nor does its value survive the round: the second round reads a signal that has none yet.
    let value = run(
        "var k = 0\nloop {\n  signal S {\n    if k == 0 { emit S(5) }\n    k = k + 1\n    emit out(?S)\n    pause\n  }\n}",
        5,
        quiet,
    );
    assert_eq!(values(&value, "out"), [(0, 5.0)]);
    let (instant, e) = error(&value).expect("no value");
    assert_eq!(instant, 1);
    assert!(
        matches!(e, RuntimeError::NoValue { ref signal, at } if signal == "S" && at.start.line == 6),
        "{e:?}"
    );
}

#[test]
fn local_signals_read_the_same_in_french() {
    let en = run(
        "signal S { par { pause; emit S(2) } and { await S; emit got(?S) } }",
        5,
        quiet,
    );
    let fr = run(
        "signal S { en parallèle { pause; émettre S(2) } et { attendre S; émettre got(?S) } }",
        5,
        quiet,
    );
    same(&en, &fr);
    assert_eq!(values(&en, "got"), [(1, 2.0)]);
}

// --- pre

#[test]
fn pre_is_false_in_the_first_instant_then_looks_one_instant_back() {
    let tick = run("loop { if pre(tick) { emit a } else { emit b }; pause }", 4, quiet);
    assert_eq!((when(&tick, "b"), when(&tick, "a")), (vec![0], vec![1, 2, 3]));
    let own = run(
        "emit S\npause\nif pre(S) { emit yes }\npause\nif pre(S) { emit again } else { emit gone }",
        5,
        quiet,
    );
    assert_eq!(
        (when(&own, "yes"), when(&own, "again"), when(&own, "gone")),
        (vec![1], NEVER.to_vec(), vec![2])
    );
    let red = run(
        "loop { if pre(button red) { emit was }; pause }",
        6,
        at(button("red"), &[2]),
    );
    assert_eq!(when(&red, "was"), [3]);
    // `si pre(S)` in French, without the accents of `sinon` nothing changes.
    let fr = run(
        "boucle { si pre(top) { émettre a } sinon { émettre b }; pause }",
        4,
        quiet,
    );
    same(&fr, &tick);
    assert_eq!(
        compile("loop { if pre(button go) { emit x }; pause }")
            .expect("ok")
            .buttons(),
        ["go"]
    );
}

// --- valued signals

#[test]
fn a_value_is_seen_in_its_instant_by_every_branch_and_kept_after() {
    let now = run("par { emit h(0.8) } and { emit copy(?h * 2) }", 3, quiet);
    assert_eq!(
        (values(&now, "h"), values(&now, "copy")),
        (vec![(0, 0.8)], vec![(0, 1.6)])
    );
    // `?h` keeps the last value; `pre(?h)` is the value at the end of the previous instant.
    let later = run(
        "emit h(1)\npause\nemit c(?h)\nemit h(2)\nemit p(pre(?h))\nemit n(?h)",
        5,
        quiet,
    );
    assert_eq!(
        values(&later, "c"),
        [(1, 2.0)],
        "?h in an instant h is emitted in: the new value"
    );
    assert_eq!(
        (values(&later, "p"), values(&later, "n")),
        (vec![(1, 1.0)], vec![(1, 2.0)])
    );
    let kept = run("emit h(1)\npause\npause\nemit c(?h)", 5, quiet);
    assert_eq!(values(&kept, "c"), [(2, 1.0)]);
    // A plain `emit` of a valued signal makes it present and keeps its value.
    let plain = run("emit h(3)\npause\nemit h\nemit c(?h)", 5, quiet);
    assert_eq!((when(&plain, "h"), values(&plain, "c")), (vec![0, 1], vec![(1, 3.0)]));
}

#[test]
fn a_value_read_before_any_is_refused_where_it_is_read() {
    let first = run("emit x(pre(?h))\nemit h(1)", 3, quiet);
    let (instant, e) = error(&first).expect("no pre value");
    assert_eq!(instant, 0);
    assert!(
        matches!(e, RuntimeError::NoValue { ref signal, at } if signal == "h" && (at.start.line, at.start.column) == (1, 8)),
        "{e:?}"
    );
    assert!(first[0].ended);
    let none = run("pause\nemit x(?h + 1)\npause\nemit h(1)", 3, quiet);
    assert_eq!(error(&none).map(|(k, _)| k), Some(1));
    // A value emitted later in the same instant is the one read: the instant settles on it.
    let later = run("pause\nemit x(?h + 1)\nemit h(1)", 3, quiet);
    assert_eq!((error(&later), values(&later, "x")), (None, vec![(1, 2.0)]));
}

#[test]
fn two_values_for_one_signal_in_one_instant_are_refused_at_the_first() {
    let trace = run("par { emit h(1) } and { emit h(2) }", 3, quiet);
    let (_, e) = error(&trace).expect("conflict");
    assert!(
        matches!(e, RuntimeError::ValueConflict { ref signal, at } if signal == "h" && at.start.column == 7),
        "{e:?}"
    );
    // The same value twice is one value.
    assert_eq!(
        error(&run("par { emit h(1) } and { emit h(0.5 + 0.5) }", 3, quiet)),
        None
    );
}

// --- variables

#[test]
fn a_variable_counts_and_keeps_its_value_from_instant_to_instant() {
    let trace = run("var n = 0\nrepeat 3 { n = n + 1; pause }\nemit total(n)", 6, quiet);
    assert_eq!(values(&trace, "total"), [(3, 3.0)]);
    assert_eq!(variable(&trace, "n"), [(0, 1.0), (1, 2.0), (2, 3.0), (3, 3.0)]);
    assert_eq!(end(&trace), Some(3));
    // Fresh in each round of a loop: its block starts again.
    let fresh = run("loop { var n = 0; n = n + 1; emit v(n); pause }", 4, quiet);
    assert_eq!(values(&fresh, "v"), [(0, 1.0), (1, 1.0), (2, 1.0), (3, 1.0)]);
    // A `var` reads the outer variable of its name before it hides it, inside its block only.
    let hide = run("var n = 1\n{ var n = n + 1; emit inner(n) }\nemit outer(n)", 2, quiet);
    assert_eq!(
        (values(&hide, "inner"), values(&hide, "outer")),
        (vec![(0, 2.0)], vec![(0, 1.0)])
    );
    // Every bump counts, in every branch's order.
    let bumps = run(
        "var n = 0\nevery bump { n = n + 1; emit count(n) }",
        8,
        bump_at(&[1, 3, 4]),
    );
    assert_eq!(values(&bumps, "count"), [(1, 1.0), (3, 2.0), (4, 3.0)]);
}

#[test]
fn a_variable_is_used_in_its_scope_and_in_one_branch_only() {
    assert_eq!(
        refused("emit x(n)\nvar n = 0"),
        [(1, 8, Code::UnknownVariable { name: "n".into() })]
    );
    assert_eq!(
        refused("{ var n = 0 }\nn = 2"),
        [(2, 1, Code::UnknownVariable { name: "n".into() })]
    );
    let shared = refused("var n = 0\npar { n = 1; pause } and { pause; emit x(n) }");
    assert_eq!(shared.len(), 1);
    assert!(
        matches!(&shared[0], (2, 42, Code::SharedVariable { name, other }) if name == "n" && other.column == 7),
        "{shared:?}"
    );
    // Read in both branches, changed in none, or declared inside a branch: fine.
    assert!(compile("var n = 1\npar { emit a(n) } and { emit b(n + 1) }").is_ok());
    assert!(compile("par { var n = 1; n = 2 } and { var n = 3; n = 4 }").is_ok());
    assert_eq!(
        refused("var n = 1\nif n { emit x }"),
        [(2, 4, Code::VariableNotSignal { name: "n".into() })]
    );
}

// --- arithmetic and conditions

#[test]
fn arithmetic_is_the_lycee_one_in_both_spellings() {
    let cases = [
        ("2 × 3 − 1 ÷ 4", 5.75),
        ("2 * 3 - 1 / 4", 5.75),
        ("1 + 2 * 3", 7.0),
        ("(1 + 2) * 3", 9.0),
        ("-2 * -3", 6.0),
        ("−(1 + 1)", -2.0),
        ("10 - 2 - 3", 5.0),
        ("8 / 2 / 2", 2.0),
        ("√16 + √(4 × 4)", 8.0),
        ("sqrt(16) + racine(9)", 7.0),
        ("min(3, 1, 2) + max(4, 5)", 6.0),
        ("3-1", 2.0),
        ("3 +1", 4.0),
        ("1e-3 * 1000", 1.0),
    ];
    for (text, expected) in cases {
        let trace = run(&format!("emit r({text})"), 1, quiet);
        assert_eq!(values(&trace, "r"), [(0, expected)], "{text}");
    }
    let conditions = [
        ("0.1 + 0.2 = 0.3", true),
        ("0.1 + 0.2 == 0.3", true),
        ("1 < 2", true),
        ("2 < 2", false),
        ("2 <= 2", true),
        ("2 ≤ 2", true),
        ("3 > 2", true),
        ("2 >= 3", false),
        ("2 ≥ 2", true),
        ("1 != 1", false),
        ("1 ≠ 2", true),
    ];
    for (text, holds) in conditions {
        let trace = run(&format!("if {text} {{ emit yes }} else {{ emit no }}"), 1, quiet);
        assert_eq!(when(&trace, "yes") == [0], holds, "{text}");
        let fr = run(&format!("si {text} {{ émettre yes }} sinon {{ émettre no }}"), 1, quiet);
        same(&fr, &trace);
    }
}

#[test]
fn a_condition_is_tested_in_the_instant_it_runs() {
    let source = "var n = 0\nloop {\n  n = n + 1\n  if n > 2 { emit big } else { emit small }\n  pause\n}";
    let trace = run(source, 5, quiet);
    assert_eq!(
        (when(&trace, "small"), when(&trace, "big")),
        (vec![0, 1], vec![2, 3, 4])
    );
    // On a signal's value, from another branch in the same instant.
    let value = run(
        "par { loop { await bump; emit h(1) } } and { loop { await h; if ?h > 0.5 { emit high } } }",
        6,
        bump_at(&[2]),
    );
    assert_eq!(when(&value, "high"), [2]);
}

#[test]
fn what_has_no_number_for_an_answer_ends_the_program_where_it_is_written() {
    let division = run(
        "par { move to (1, 1, 1) } and { var d = 0; pause; emit x(1 / d) }",
        5,
        quiet,
    );
    let (instant, e) = error(&division).expect("division");
    assert_eq!(instant, 1);
    assert!(
        matches!(e, RuntimeError::DivisionByZero { at } if (at.start.line, at.start.column) == (1, 58)),
        "{e:?}"
    );
    assert_eq!(commands(&division), [(0, "start 0".into()), (1, "brake 0".into())]);
    assert!(division[1].ended);
    let root = run("var x = -4\nemit r(√x)", 2, quiet);
    assert!(matches!(
        error(&root),
        Some((0, RuntimeError::SquareRootOfNegative { .. }))
    ));
    let large = run("var x = 1e300\nx = x * 1e300", 2, quiet);
    assert!(matches!(error(&large), Some((0, RuntimeError::TooLarge { .. }))));
    // Numbers written alone are computed by the parser, which names the mistake at once.
    assert_eq!(refused("move to (1 / 0, 1, 1)"), [(1, 10, Code::DivisionByZero)]);
    assert_eq!(
        refused("emit x(1)\nmove by (√-1, 0, 0)"),
        [(2, 10, Code::SquareRootOfNegative)]
    );
    assert_eq!(
        refused("move to (2 × 600, 1, 1)"),
        [(1, 10, Code::NumberTooLarge { max: 1000.0 })]
    );
    assert_eq!(
        refused("emit x(foo(1))"),
        [(1, 8, Code::UnknownFunction { name: "foo".into() })]
    );
    assert!(matches!(
        &refused("emit x(?bump)")[..],
        [(1, 8, Code::InputValue { .. })]
    ));
}

// --- positions built from expressions

#[test]
fn a_position_is_computed_in_the_instant_the_move_starts() {
    let source = "var n = 2\nemit height(0.8)\nmove to (1.5, 1.5, ?height)\nn = n + 2\nmove by (0, 0, -n * 0.05)";
    let script = |k| match k {
        3 => Inputs::arrived(MotionId(0)),
        _ => Inputs::none(),
    };
    let trace = run(source, 6, script);
    let starts: Vec<(u64, Motion)> = trace
        .iter()
        .flat_map(|r| {
            r.commands.iter().filter_map(move |c| match c {
                Command::Start { motion, .. } => Some((r.instant, motion.clone())),
                _ => None,
            })
        })
        .collect();
    assert_eq!(
        starts,
        [
            (
                0,
                Motion::MoveTo {
                    target: [1.5, 1.5, 0.8]
                }
            ),
            (
                3,
                Motion::MoveBy {
                    delta: [0.0, 0.0, -0.2]
                }
            )
        ]
    );
    // The same in French, with the Unicode signs.
    let fr =
        "variable n = 2\némettre height(0.8)\naller à (1.5, 1.5, ?height)\nn = n + 2\ndéplacer de (0, 0, −n × 0.05)";
    same(&run(fr, 6, script), &trace);
    // Numbers only still make a plain motion, checked before the program runs.
    let plain = compile("move to (1.5, 1.5, 2 × 0.4)").expect("ok");
    assert_eq!(
        plain.motions()[0].1,
        &Motion::MoveTo {
            target: [1.5, 1.5, 0.8]
        }
    );
    // A coordinate beyond ±1000 m ends the program when the move would start: nothing is started.
    let far = run("var x = 2000\npause\nmove to (x, 1, 1)", 4, quiet);
    assert!(matches!(error(&far), Some((1, RuntimeError::CoordinateTooLarge { at })) if at.start.column == 10));
    assert_eq!(commands(&far), Vec::<(u64, String)>::new());
}

#[test]
fn the_machine_reports_variables_and_values_for_the_chronogram() {
    let mut m = machine("var n = 0\nloop { n = n + 1; emit h(n * 0.1); pause }");
    let first = m.react(&Inputs::none());
    assert_eq!(
        first
            .variables
            .iter()
            .map(|v| (v.name.as_str(), v.value))
            .collect::<Vec<_>>(),
        [("n", 1.0)]
    );
    assert_eq!(
        first
            .values
            .iter()
            .map(|v| (v.name.as_str(), v.value))
            .collect::<Vec<_>>(),
        [("h", 0.1)]
    );
    let json = serde_json::to_value(&first).expect("json");
    assert_eq!(json["variables"][0]["name"], "n");
    assert_eq!(json["values"][0]["value"], 0.1);
}
