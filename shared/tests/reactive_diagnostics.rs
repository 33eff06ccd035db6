//! What the parser and the checker refuse, each at its line:column with its code.

use cablebot_shared::reactive::{
    compile, parse, Builtin, Code, Count, Diagnostic, Expected, Found, Keyword, LoopKind, Motion, Pos, Severity,
    Signal, StmtKind,
};

/// The one error of `source`, as (line, column, code).
fn error(source: &str) -> (u32, u32, Code) {
    let diagnostics = compile(source).expect_err("the program must be refused");
    let errors: Vec<&Diagnostic> = diagnostics.iter().filter(|d| d.is_error()).collect();
    assert_eq!(errors.len(), 1, "{source}: {diagnostics:?}");
    (
        errors[0].span.start.line,
        errors[0].span.start.column,
        errors[0].code.clone(),
    )
}

/// The one causality refusal of `source`: line, column, and "signal: the signals of the cycle after it".
fn cycle(source: &str) -> (u32, u32, String) {
    let (line, column, code) = error(source);
    let Code::CausalityCycle(cycle) = code else {
        panic!("{source}: {code:?}")
    };
    (line, column, format!("{}: {}", cycle.signal, cycle.through.join(" → ")))
}

fn expected(expected: Expected, found: &str) -> Code {
    Code::Expected {
        expected,
        found: Found::Text(found.to_string()),
    }
}

#[test]
fn every_construct_parses_in_english() {
    let source = r#"
# a comment
move to (1, 2.5, -0.5)
move by (0.1, 0, 0); go "above the desk"
coil A wind 0.5
coil b unwind 1.5
wait 2 s
wait 500 ms
repeat 3 { wait 1 s }
loop { await tick }
"#;
    let program = parse(source).expect("parses");
    let kinds: Vec<&StmtKind> = program.body.iter().map(|s| &s.kind).collect();
    assert_eq!(kinds.len(), 9);
    assert_eq!(
        kinds[0],
        &StmtKind::Motion {
            motion: Motion::MoveTo {
                target: [1.0, 2.5, -0.5]
            }
        }
    );
    assert_eq!(
        kinds[1],
        &StmtKind::Motion {
            motion: Motion::MoveBy { delta: [0.1, 0.0, 0.0] }
        }
    );
    assert_eq!(
        kinds[2],
        &StmtKind::Motion {
            motion: Motion::Go {
                name: "above the desk".into()
            }
        }
    );
    assert_eq!(
        kinds[3],
        &StmtKind::Motion {
            motion: Motion::Coil { coil: 0, turns: 0.5 }
        }
    );
    assert_eq!(
        kinds[4],
        &StmtKind::Motion {
            motion: Motion::Coil { coil: 1, turns: -1.5 }
        }
    );
    assert_eq!(kinds[5], &StmtKind::Wait { seconds: 2.0 });
    assert_eq!(kinds[6], &StmtKind::Wait { seconds: 0.5 });
    assert!(matches!(kinds[7], StmtKind::Repeat { count: 3, .. }));
    // Lines and columns: `go` is the second statement of line 4, at column 22.
    assert_eq!(
        program.body[2].span.start,
        Pos {
            line: 4,
            column: 22,
            offset: source.find("go ").unwrap()
        }
    );
    assert_eq!(program.body[0].span.start.line, 3);
}

#[test]
fn events_parse_with_new_lines_before_their_continuations() {
    let source = "abort {\n  wait 1 s\n}\nwhen button red\nthen { emit done }\nawait arrived within 5 s\n  else { emit late }\npar { emit a } and { emit b } and { emit c }\nsuspend { wait 1 s } when immediate bump\nevery shake { emit s }\nawait done";
    let program = parse(source).expect("parses");
    assert_eq!(program.body.len(), 6);
    let StmtKind::Abort { signal, handler, .. } = &program.body[0].kind else {
        panic!("abort")
    };
    assert_eq!(signal.signal, Signal::Button("red".into()));
    assert!(handler.is_some());
    let StmtKind::Await { signal, within } = &program.body[1].kind else {
        panic!("await")
    };
    assert_eq!(signal.signal, Signal::Builtin(Builtin::Arrived));
    assert_eq!(within.as_ref().map(|w| w.seconds), Some(5.0));
    let StmtKind::Par { branches } = &program.body[2].kind else {
        panic!("par")
    };
    assert_eq!(branches.len(), 3);
    let StmtKind::Suspend { signal, .. } = &program.body[3].kind else {
        panic!("suspend")
    };
    assert!(signal.immediate);
    assert_eq!(signal.signal, Signal::Builtin(Builtin::Bump));
}

#[test]
fn french_keywords_give_the_same_tree_as_english_ones() {
    let en = parse("move to (1, 1, 1)\nmove by (0, 0, 0.1)\ngo \"porte\"\ncoil C unwind 2\nwait 1 s\nawait button rouge within 3 s else { emit retard }\nrepeat 2 { loop { await tick } }\npar { abort { wait 1 s } when bump then { emit b } } and { suspend { wait 1 s } when tilt }\nevery challenge_done { emit bravo }").expect("en");
    let fr = parse("aller à (1, 1, 1)\ndéplacer de (0, 0, 0.1)\naller \"porte\"\nbobine C dérouler 2\nattendre 1 s\nattendre bouton rouge dans 3 s sinon { émettre retard }\nrépéter 2 { boucle { attendre top } }\nen parallèle { interrompre { attendre 1 s } quand choc puis { émettre b } } et { suspendre { attendre 1 s } quand incliné }\nchaque défi_réussi { émettre bravo }").expect("fr");
    let plain = |p: &cablebot_shared::reactive::Program| {
        let mut json = serde_json::to_value(p).expect("json");
        strip_spans(&mut json);
        json
    };
    assert_eq!(plain(&en), plain(&fr));
    // Without accents and in capitals, as a phone keyboard may type them.
    let bare = parse("Repeter 2 { attendre top }\nEMETTRE fin\naller a (1, 1, 1)").expect("unaccented");
    assert_eq!(bare.body.len(), 3);
}

fn strip_spans(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Object(map) => {
            map.remove("span");
            map.values_mut().for_each(strip_spans);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(strip_spans),
        _ => {}
    }
}

#[test]
fn syntax_errors_name_the_place_and_what_was_expected() {
    assert_eq!(error("move to (1, 2)"), (1, 14, expected(Expected::Comma, ")")));
    assert_eq!(error("wait 2\nemit x"), (2, 1, expected(Expected::TimeUnit, "emit")));
    assert_eq!(
        error("abort { wait 1 s } whne bump"),
        (1, 20, expected(Expected::Keyword(Keyword::When), "whne"))
    );
    assert_eq!(error("emit a emit b"), (1, 8, expected(Expected::StatementEnd, "emit")));
    assert_eq!(error("wait 1 s\n  jump"), (2, 3, expected(Expected::Statement, "jump")));
    assert_eq!(error("move (1, 2, 3)"), (1, 6, expected(Expected::ToOrBy, "(")));
    assert_eq!(
        error("par { wait 1 s }"),
        (
            1,
            17,
            Code::Expected {
                expected: Expected::Keyword(Keyword::And),
                found: Found::EndOfProgram
            }
        )
    );
    assert_eq!(error("loop {\n  wait 1 s\n"), (1, 6, Code::UnclosedBrace));
    assert_eq!(error("go \"home"), (1, 4, Code::UnclosedString));
    assert_eq!(error("go \"  \""), (1, 4, Code::EmptyName));
    assert_eq!(error("move to (1e999, 0, 0)"), (1, 10, Code::NumberNotFinite));
    assert_eq!(error("repeat 2.5 { wait 1 s }"), (1, 8, Code::NotAWholeNumber));
    assert_eq!(error("wait -1 s"), (1, 6, Code::Negative));
    assert_eq!(error("coil A wind -1"), (1, 13, Code::Negative));
    assert_eq!(error("coil Z wind 1"), (1, 6, Code::UnknownCoil { name: "Z".into() }));
    assert_eq!(error("coil A turn 1"), (1, 8, expected(Expected::WindOrUnwind, "turn")));
    assert_eq!(error("wait 2 days"), (1, 8, expected(Expected::TimeUnit, "days")));
    assert_eq!(error("wait 100000 s"), (1, 6, Code::NumberTooLarge { max: 86_400.0 }));
    assert_eq!(
        error("await"),
        (
            1,
            6,
            Code::Expected {
                expected: Expected::Signal,
                found: Found::EndOfProgram
            }
        )
    );
    assert_eq!(error("await loop"), (1, 7, expected(Expected::Signal, "loop")));
    assert_eq!(
        error("await button"),
        (
            1,
            13,
            Code::Expected {
                expected: Expected::Name,
                found: Found::EndOfProgram
            }
        )
    );
    // Columns count characters, not bytes: `é` is one column.
    assert_eq!(
        error("émettre é\nrépéter 12 jours"),
        (2, 12, expected(Expected::OpenBrace, "jours"))
    );
}

#[test]
fn input_signals_cannot_be_emitted() {
    assert_eq!(
        error("emit bump"),
        (
            1,
            1,
            Code::EmitInput {
                signal: Signal::Builtin(Builtin::Bump)
            }
        )
    );
    assert_eq!(
        error("\n  émettre bouton rouge"),
        (
            2,
            3,
            Code::EmitInput {
                signal: Signal::Button("rouge".into())
            }
        )
    );
    assert_eq!(
        error("emit top"),
        (
            1,
            1,
            Code::EmitInput {
                signal: Signal::Builtin(Builtin::Tick)
            }
        )
    );
}

#[test]
fn deep_nesting_and_long_sources_are_refused_without_overflowing() {
    let deep = "{".repeat(10_000);
    let (line, column, code) = error(&deep);
    assert_eq!((line, column, code), (1, 33, Code::TooDeep { max: 32 }));
    let long = "wait 1 s\n".repeat(10_000);
    assert_eq!(error(&long).2, Code::SourceTooLong { max_bytes: 64 * 1024 });
    let many = "emit a; ".repeat(2_100);
    let (line, column, code) = error(&many);
    assert_eq!(
        (line, column, code),
        (1, 2_000 * 8 + 1, Code::TooManyStatements { max: 2_000 })
    );
}

#[test]
fn instantaneous_loops_are_refused() {
    assert_eq!(
        error("loop { emit s }"),
        (1, 1, Code::InstantaneousLoop { kind: LoopKind::Loop })
    );
    assert_eq!(
        error("wait 1 s\nrepeat 3 {\n emit s\n}"),
        (2, 1, Code::InstantaneousLoop { kind: LoopKind::Repeat })
    );
    assert_eq!(
        error("loop { await immediate bump }"),
        (1, 1, Code::InstantaneousLoop { kind: LoopKind::Loop })
    );
    assert_eq!(
        error("loop { par { emit a } and { emit b } }"),
        (1, 1, Code::InstantaneousLoop { kind: LoopKind::Loop })
    );
    assert_eq!(
        error("loop {\n  abort { wait 1 s } when immediate bump\n}"),
        (1, 1, Code::InstantaneousLoop { kind: LoopKind::Loop })
    );
    // A body that takes an instant is fine, as is `every` (it restarts only at a later S), and `repeat 0`.
    for fine in [
        "loop { emit s; wait 20 ms }",
        "loop { await tick }",
        "loop { move by (0.1, 0, 0) }",
        "loop { par { emit a } and { await bump } }",
        "every bump { emit s }",
        "repeat 0 { emit s }",
    ] {
        compile(fine).unwrap_or_else(|e| panic!("{fine}: {e:?}"));
    }
}

#[test]
fn two_motions_in_two_par_branches_are_refused_naming_both() {
    let source = "par {\n  move to (1, 1, 1)\n} and {\n  wait 1 s\n  coil A wind 1\n}";
    assert_eq!(
        error(source),
        (
            5,
            3,
            Code::ConcurrentMotions {
                other: Pos {
                    line: 2,
                    column: 3,
                    offset: 8
                }
            }
        )
    );
    // Motions in one branch only, and motions in sequence after a par, are fine.
    compile("par { move to (1, 1, 1); go \"a\" } and { wait 1 s; emit x }\nmove by (0, 0, 0.1)").expect("fine");
}

#[test]
fn causality_cycles_are_refused_with_the_signal_and_its_path() {
    assert_eq!(
        cycle("abort {\n  wait 1 s\n  emit s\n} when s"),
        (4, 8, "s: s".to_string())
    );
    assert_eq!(
        cycle("par { loop { await a; emit b } } and { loop { await b; emit a } }"),
        (1, 20, "a: b → a".to_string())
    );
    assert_eq!(cycle("loop { await s; emit s }"), (1, 14, "s: s".to_string()));
    // The loop restarts in the instant `await s` ends: the emit before it depends on s too.
    assert_eq!(
        cycle("loop {\n  emit s\n  suspend { await tick } when s\n}"),
        (3, 31, "s: s".to_string())
    );
    // One signal waiting on another, without a way back, is fine.
    compile("par { loop { await a; emit b } } and { loop { wait 1 s; emit a } }").expect("acyclic");
    // The abort's body emits x only while y is absent, and y is emitted as soon as x is present.
    assert_eq!(
        cycle("par { abort { loop { emit x; await tick } } when y } and { await x; emit y }"),
        (1, 50, "y: x → y".to_string())
    );
    compile("par { abort { loop { emit x; await tick } } when button stop } and { await x; emit y }").expect("acyclic");
}

#[test]
fn a_name_nothing_emits_is_a_warning_only() {
    let program = compile("await red\nawait button red").expect("runs anyway");
    let warnings = program.warnings();
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0].severity, Severity::Warning);
    assert_eq!(warnings[0].span.start.column, 7);
    assert_eq!(warnings[0].code, Code::NeverEmitted { name: "red".into() });
    assert_eq!(program.buttons(), ["red".to_string()]);
}

#[test]
fn messages_read_in_english_for_logs() {
    let d = compile("loop { emit s }").expect_err("refused");
    assert_eq!(d[0].to_string(), "1:1: error: the body of this `loop` can end in the instant it starts, so the instant would never end (add a `wait` or an `await`)");
    let d = compile("move to (1, 2)").expect_err("refused");
    assert_eq!(d[0].to_string(), "1:14: error: expected `,`, found `)`");
}

#[test]
fn diagnostics_travel_as_json_codes_with_their_arguments() {
    let d = compile("abort { wait 1 s } whne bump").expect_err("refused");
    let json = serde_json::to_value(&d[0]).expect("json");
    assert_eq!(json["severity"], "error");
    assert_eq!(json["span"]["start"]["line"], 1);
    assert_eq!(json["span"]["start"]["column"], 20);
    assert_eq!(
        json["code"],
        serde_json::json!({"code": "expected", "expected": {"kind": "keyword", "keyword": "when"}, "found": {"kind": "text", "text": "whne"}})
    );
    let d = compile("emit button red").expect_err("refused");
    assert_eq!(
        serde_json::to_value(&d[0].code).expect("json"),
        serde_json::json!({"code": "emit_input", "signal": {"button": "red"}})
    );
    let back: Diagnostic = serde_json::from_value(serde_json::to_value(&d[0]).expect("json")).expect("reads back");
    assert_eq!(back, d[0]);
}

#[test]
fn the_kernel_statements_parse_in_both_languages() {
    let en = parse("present button go { pause } else { halt }\nsustain s\nloop { pause } each 2 bump\ntrap t { exit t }\nweak abort { pause } when 3 s then { emit x }\nevery 4 tick { pause }\nawait 3 bump within 1 s\nabort { halt } when 2 button red").expect("en");
    let fr = parse("si bouton go { pause } sinon { arrêt }\nmaintenir s\nboucle { pause } chaque 2 choc\npiège t { sortir t }\nfaible interrompre { pause } quand 3 s puis { émettre x }\nchaque 4 top { pause }\nattendre 3 choc dans 1 s\ninterrompre { arret } quand 2 bouton red").expect("fr");
    let plain = |p: &cablebot_shared::reactive::Program| {
        let mut json = serde_json::to_value(p).expect("json");
        strip_spans(&mut json);
        json
    };
    assert_eq!(plain(&en), plain(&fr));
    let StmtKind::Abort { signal, weak, .. } = &en.body[4].kind else {
        panic!("weak abort")
    };
    assert!(*weak);
    assert_eq!(signal.count, Some(Count::Seconds(3.0)));
    assert_eq!(signal.signal, Signal::Builtin(Builtin::Tick));
    let StmtKind::LoopEach { signal, .. } = &en.body[2].kind else {
        panic!("loop each")
    };
    assert_eq!(signal.count, Some(Count::Times(2)));
    // `await 2 s` (like `attendre 2 s`) is a wait.
    assert_eq!(
        parse("await 2 s").expect("wait").body[0].kind,
        StmtKind::Wait { seconds: 2.0 }
    );
    // `each` may start a new line; `chaque` on a line of its own starts an `every`, as before.
    assert_eq!(parse("loop { pause }\n  each bump").expect("each").body.len(), 1);
    let two = parse("boucle { pause }\nchaque choc { émettre x }").expect("loop, then every");
    assert!(matches!(two.body[0].kind, StmtKind::Loop { .. }));
    assert!(matches!(two.body[1].kind, StmtKind::Every { .. }));
    // A count names its first character.
    let StmtKind::Await { signal, .. } = &parse("await 3 bump").expect("count").body[0].kind else {
        panic!("await")
    };
    assert_eq!(signal.span.start.column, 7);
}

#[test]
fn the_kernel_statements_are_refused_where_esterel_refuses_them() {
    assert_eq!(error("exit t"), (1, 1, Code::UnknownTrap { name: "t".into() }));
    assert_eq!(
        error("trap t {\n  pause\n}\nexit t"),
        (4, 1, Code::UnknownTrap { name: "t".into() })
    );
    assert_eq!(error("await 0 bump"), (1, 7, Code::CountZero));
    assert_eq!(error("await 1.5 bump"), (1, 7, Code::NotAWholeNumber));
    // No count with `immediate`, in `suspend` or in `present`; no time in `await … within`.
    assert_eq!(
        error("await immediate 3 bump"),
        (1, 17, expected(Expected::Signal, "3"))
    );
    assert_eq!(
        error("suspend { pause } when 2 bump"),
        (1, 24, expected(Expected::Signal, "2"))
    );
    assert_eq!(
        error("present 2 bump { pause }"),
        (1, 9, expected(Expected::Signal, "2"))
    );
    assert_eq!(
        error("present immediate bump { }"),
        (1, 9, expected(Expected::Signal, "immediate"))
    );
    assert_eq!(
        error("loop { pause } each immediate bump"),
        (1, 21, expected(Expected::Signal, "immediate"))
    );
    // The new words are reserved; a sustained name is the program's own.
    assert_eq!(error("emit pause"), (1, 6, expected(Expected::Name, "pause")));
    assert_eq!(error("trap sortir { }"), (1, 6, expected(Expected::Name, "sortir")));
    assert_eq!(
        error("sustain bump"),
        (
            1,
            1,
            Code::EmitInput {
                signal: Signal::Builtin(Builtin::Bump)
            }
        )
    );
    assert_eq!(
        error("weak { pause } when bump"),
        (1, 6, expected(Expected::Keyword(Keyword::Abort), "{"))
    );
}

#[test]
fn instantaneous_loops_through_the_kernel_statements() {
    for refused in [
        "loop { present bump { pause } }",
        "loop { trap t { exit t } }",
        "loop { trap t { par { exit t } and { pause } } }",
        "loop { weak abort { pause } when immediate bump }",
    ] {
        assert_eq!(
            error(refused),
            (1, 1, Code::InstantaneousLoop { kind: LoopKind::Loop }),
            "{refused}"
        );
    }
    for fine in [
        "loop { pause }",
        "loop { present bump { pause } else { halt } }",
        "loop { sustain s }",
        "trap t { loop { emit a; exit t } }",
        "loop { emit a } each bump",
        "every 2 s { emit a }",
        "loop { trap t { pause; exit t } }",
    ] {
        compile(fine).unwrap_or_else(|e| panic!("{fine}: {e:?}"));
    }
}

#[test]
fn causality_through_the_kernel_statements() {
    // Esterel's classic non-constructive program: S present only if absent.
    assert_eq!(cycle("present s { } else { emit s }"), (1, 9, "s: s".to_string()));
    assert_eq!(cycle("present s { sustain s }").2, "s: s");
    assert_eq!(cycle("loop { emit s; pause } each s").2, "s: s");
    // An exit from an `every` leads on to what follows the trap, in the same instant.
    assert_eq!(cycle("loop {\n  trap t { every s { exit t } }\n  emit s\n}").2, "s: s");
    compile("par { sustain s } and { loop { present s { emit t }; pause } }").expect("acyclic");
    compile("trap t { every s { emit u } }\nemit s").expect("no exit: what follows the every never runs");
}
