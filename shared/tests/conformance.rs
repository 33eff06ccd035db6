//! The conformance suite: Esterel programs with published reference traces (HipHop.js's test suite, Berry's
//! examples, Esterel-in-Racket's non-constructive tests), translated into cablebot's language, each in
//! `tests/conformance/*.case` with where it comes from and how it was translated. Every program the reference
//! accepts is accepted and reacts, instant by instant, as its trace says (the outputs it lists, nothing more,
//! nothing less); every one it refuses as non-constructive is refused with a causality error.
//!
//! A case: `#` comment lines (source, translation), `expect accepted|refused`, `outputs NAMES` (the names the
//! trace shows), `program` then its lines, `trace` then one line per instant, `inputs -> outputs` (inputs
//! comma-separated as the program writes them: `button A`, `bump`; outputs space-separated).

// It reads its cases from the repository's folder: native only (the WASM runner has no files).
#![cfg(not(target_arch = "wasm32"))]

use std::collections::BTreeSet;

use cablebot_shared::reactive::{compile, Builtin, Code, Inputs, Lang, Machine, Signal, DEFAULT_TICK_S};

struct Case {
    name: String,
    accepted: bool,
    outputs: Vec<String>,
    program: String,
    trace: Vec<(Vec<Signal>, BTreeSet<String>)>,
}

fn input(text: &str) -> Signal {
    if let Some(name) = text.strip_prefix("button ") {
        return Signal::Button(name.trim().to_string());
    }
    Builtin::ALL
        .into_iter()
        .find(|b| b.word(Lang::En) == text)
        .map(Signal::Builtin)
        .unwrap_or_else(|| panic!("not an input: {text}"))
}

fn parse_case(name: &str, text: &str) -> Case {
    let mut case = Case {
        name: name.to_string(),
        accepted: true,
        outputs: Vec::new(),
        program: String::new(),
        trace: Vec::new(),
    };
    let mut section = "";
    for line in text.lines() {
        if line.starts_with('#') {
            continue;
        }
        match line.trim() {
            "program" | "trace" => {
                section = if line.trim() == "program" { "program" } else { "trace" };
                continue;
            }
            "expect accepted" if section.is_empty() => case.accepted = true,
            "expect refused" if section.is_empty() => case.accepted = false,
            l if section.is_empty() && l.starts_with("outputs") => {
                case.outputs = l["outputs".len()..].split_whitespace().map(String::from).collect();
            }
            _ if section == "program" => {
                case.program.push_str(line);
                case.program.push('\n');
            }
            _ if section == "trace" && line.contains("->") => {
                let (ins, outs) = line.split_once("->").unwrap_or_else(|| panic!("{name}: {line}"));
                let ins = ins
                    .split(',')
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .map(input)
                    .collect();
                let outs = outs.split_whitespace().map(String::from).collect();
                case.trace.push((ins, outs));
            }
            "" => {}
            other => panic!("{name}: cannot read {other:?}"),
        }
    }
    case
}

fn cases() -> Vec<Case> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/conformance");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("the conformance folder")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "case"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let name = p.file_stem().unwrap_or_default().to_string_lossy().to_string();
            parse_case(&name, &std::fs::read_to_string(p).expect("readable"))
        })
        .collect()
}

#[test]
fn every_reference_program_reacts_as_its_trace_says_or_is_refused_as_its_reference_is() {
    let cases = cases();
    assert!(cases.len() >= 30, "only {} cases", cases.len());
    for case in &cases {
        let compiled = compile(&case.program);
        if !case.accepted {
            let errors = compiled.expect_err(&case.name);
            assert!(
                errors.iter().any(|d| matches!(d.code, Code::CausalityCycle(_))),
                "{}: refused, but not for causality: {errors:?}",
                case.name
            );
            continue;
        }
        let program = compiled.unwrap_or_else(|e| panic!("{}: {e:?}", case.name));
        assert!(!case.trace.is_empty(), "{}: no trace", case.name);
        let mut machine = Machine::new(&program, DEFAULT_TICK_S).expect("tick");
        let watched: BTreeSet<&str> = case.outputs.iter().map(String::as_str).collect();
        for (k, (ins, outs)) in case.trace.iter().enumerate() {
            let r = machine.react(&Inputs::signals(ins.iter().cloned()));
            assert_eq!(r.error, None, "{} instant {k}", case.name);
            let got: BTreeSet<String> = r
                .present
                .iter()
                .filter_map(|s| match s {
                    Signal::Emitted(n) if watched.contains(n.as_str()) => Some(n.clone()),
                    _ => None,
                })
                .collect();
            assert_eq!(&got, outs, "{} instant {k}", case.name);
        }
    }
}
