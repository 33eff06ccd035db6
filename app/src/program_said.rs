//! What the reactive-program checker says (a [`Diagnostic`]: a code with its arguments), in the page's language:
//! the same words on the server's refusals and under the editor while a student types.

use crate::i18n::*;
use cablebot_shared::reactive::{
    Code, Cycle, CycleKind, Diagnostic, ExampleEvent, ExampleInstant, Expected, Found, Keyword, Lang, LoopKind, Pos,
    RuntimeError,
};

/// The program's keyword set for a locale (messages quote keywords as the student writes them).
pub fn lang(locale: Locale) -> Lang {
    match locale {
        Locale::en => Lang::En,
        Locale::fr => Lang::Fr,
    }
}

/// `line 3, column 7: expected `when`, found `whne``.
pub fn diagnostic(locale: Locale, d: &Diagnostic) -> String {
    let l = locale;
    td_string!(
        l,
        program_said.at,
        line = d.span.start.line.to_string(),
        column = d.span.start.column.to_string(),
        message = message(locale, &d.code)
    )
    .to_string()
}

/// The message alone.
pub fn message(locale: Locale, code: &Code) -> String {
    let l = locale;
    match code {
        Code::Expected { expected, found } => td_string!(
            l,
            program_said.expected,
            expected = expected_text(locale, expected),
            found = found_text(locale, found)
        )
        .to_string(),
        Code::UnclosedString => td_string!(l, program_said.unclosed_string).to_string(),
        Code::UnclosedBrace => td_string!(l, program_said.unclosed_brace).to_string(),
        Code::NumberNotFinite => td_string!(l, program_said.number_not_finite).to_string(),
        Code::NotAWholeNumber => td_string!(l, program_said.not_a_whole_number).to_string(),
        Code::CountZero => td_string!(l, program_said.count_zero).to_string(),
        Code::NumberTooLarge { max } => td_string!(l, program_said.number_too_large, max = max.to_string()).to_string(),
        Code::Negative => td_string!(l, program_said.negative).to_string(),
        Code::UnknownCoil { name } => td_string!(l, program_said.unknown_coil, name = name.clone()).to_string(),
        Code::EmptyName => td_string!(l, program_said.empty_name).to_string(),
        Code::SourceTooLong { max_bytes } => {
            td_string!(l, program_said.source_too_long, max = max_bytes.to_string()).to_string()
        }
        Code::TooDeep { max } => td_string!(l, program_said.too_deep, max = max.to_string()).to_string(),
        Code::TooManyStatements { max } => {
            td_string!(l, program_said.too_many_statements, max = max.to_string()).to_string()
        }
        Code::NotAnInput { name } => td_string!(l, program_said.not_an_input, name = name.clone()).to_string(),
        Code::EmitInput { signal } => {
            td_string!(l, program_said.emit_input, signal = signal.written(lang(locale))).to_string()
        }
        Code::InstantaneousLoop { kind } => {
            let word = match kind {
                LoopKind::Loop => cablebot_shared::reactive::Keyword::Loop,
                LoopKind::Repeat => cablebot_shared::reactive::Keyword::Repeat,
            };
            td_string!(l, program_said.instantaneous_loop, kind = word.word(lang(locale))).to_string()
        }
        Code::UnknownTrap { name } => td_string!(
            l,
            program_said.unknown_trap,
            name = name.clone(),
            trap = cablebot_shared::reactive::Keyword::Trap.word(lang(locale)),
            exit = cablebot_shared::reactive::Keyword::Exit.word(lang(locale))
        )
        .to_string(),
        Code::ConcurrentMotions { other } => td_string!(
            l,
            program_said.concurrent_motions,
            line = other.line.to_string(),
            column = other.column.to_string()
        )
        .to_string(),
        Code::CausalityCycle(cycle) => causality(locale, cycle),
        Code::CausalityTooLarge { states, signals } => td_string!(
            l,
            program_said.causality_too_large,
            states = states.to_string(),
            signals = and(locale, signals.clone())
        )
        .to_string(),
        Code::NeverEmitted { name } => td_string!(l, program_said.never_emitted, name = name.clone()).to_string(),
        Code::ValueCycle { signal, through } => td_string!(
            l,
            program_said.value_cycle,
            signal = signal.clone(),
            signals = and(locale, through.clone())
        )
        .to_string(),
        Code::UnknownVariable { name } => td_string!(l, program_said.unknown_variable, name = name.clone()).to_string(),
        Code::UnknownFunction { name } => td_string!(l, program_said.unknown_function, name = name.clone()).to_string(),
        Code::InputValue { signal } => {
            td_string!(l, program_said.input_value, signal = signal.written(lang(locale))).to_string()
        }
        Code::DivisionByZero => td_string!(l, program_said.division_by_zero).to_string(),
        Code::SquareRootOfNegative => td_string!(l, program_said.square_root_of_negative).to_string(),
        Code::SharedVariable { name, other } => td_string!(
            l,
            program_said.shared_variable,
            name = name.clone(),
            line = other.line.to_string(),
            column = other.column.to_string()
        )
        .to_string(),
        Code::VariableNotSignal { name } => {
            td_string!(l, program_said.variable_not_signal, name = name.clone()).to_string()
        }
    }
}

/// Why a running program stopped (`line 3, column 7: division by zero`), in the page's language.
pub fn runtime(locale: Locale, error: &RuntimeError) -> String {
    let l = locale;
    let message = match error {
        RuntimeError::NotConstructive => return td_string!(l, program_said.runtime_not_constructive).to_string(),
        RuntimeError::DivisionByZero { .. } => td_string!(l, program_said.division_by_zero).to_string(),
        RuntimeError::SquareRootOfNegative { .. } => td_string!(l, program_said.square_root_of_negative).to_string(),
        RuntimeError::TooLarge { .. } => td_string!(l, program_said.runtime_too_large).to_string(),
        RuntimeError::NoValue { signal, .. } => {
            td_string!(l, program_said.runtime_no_value, signal = signal.clone()).to_string()
        }
        RuntimeError::UnknownVariable { name, .. } => {
            td_string!(l, program_said.runtime_unknown_variable, name = name.clone()).to_string()
        }
        RuntimeError::ValueConflict { signal, .. } => {
            td_string!(l, program_said.runtime_value_conflict, signal = signal.clone()).to_string()
        }
        RuntimeError::CoordinateTooLarge { .. } => td_string!(l, program_said.runtime_coordinate_too_large).to_string(),
    };
    match error.span() {
        Some(at) => td_string!(
            l,
            program_said.at,
            line = at.start.line.to_string(),
            column = at.start.column.to_string(),
            message = message
        )
        .to_string(),
        None => message,
    }
}

/// A causality refusal that explains: the cycle's signals, what goes wrong, the lines that test and emit them,
/// and an instant in which it happens (how the program gets there, the inputs).
fn causality(locale: Locale, cycle: &Cycle) -> String {
    let l = locale;
    let kind = match cycle.kind {
        CycleKind::NoAnswer => td_string!(l, program_said.causality_no_answer).to_string(),
        CycleKind::SeveralAnswers => td_string!(l, program_said.causality_several_answers).to_string(),
        CycleKind::OnlyByGuessing => td_string!(l, program_said.causality_only_by_guessing).to_string(),
        CycleKind::Tangled => td_string!(l, program_said.causality_tangled).to_string(),
    };
    let links = cycle
        .links
        .iter()
        .enumerate()
        .map(|(i, link)| {
            let (tested, line, emitted, emit_line) = (
                link.tested.clone(),
                link.test_at.line.to_string(),
                link.emitted.clone(),
                link.emit_at.line.to_string(),
            );
            if i == 0 {
                td_string!(
                    l,
                    program_said.causality_link,
                    tested = tested,
                    line = line,
                    emitted = emitted,
                    emit_line = emit_line
                )
                .to_string()
            } else {
                td_string!(
                    l,
                    program_said.causality_link_next,
                    tested = tested,
                    line = line,
                    emitted = emitted,
                    emit_line = emit_line
                )
                .to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(", ");
    let inputs = instant_inputs(locale, &cycle.instant);
    let when = if cycle.waiting_at.is_empty() {
        td_string!(l, program_said.causality_first_instant, inputs = inputs).to_string()
    } else {
        td_string!(
            l,
            program_said.causality_later,
            lines = and(locale, lines(locale, &cycle.waiting_at)),
            path = path(locale, &cycle.before),
            inputs = inputs
        )
        .to_string()
    };
    let mut signals: Vec<String> = vec![cycle.signal.clone()];
    signals.extend(cycle.through.iter().filter(|s| **s != cycle.signal).cloned());
    let many = signals.len() > 1;
    let signals = and(locale, signals);
    if many {
        td_string!(
            l,
            program_said.causality_cycle_many,
            signals = signals,
            kind = kind,
            links = links,
            when = when
        )
        .to_string()
    } else {
        td_string!(
            l,
            program_said.causality_cycle,
            signals = signals,
            kind = kind,
            links = links,
            when = when
        )
        .to_string()
    }
}

/// `a`, `a and b`, `a, b and c`.
fn and(locale: Locale, mut items: Vec<String>) -> String {
    let l = locale;
    let Some(last) = items.pop() else {
        return String::new();
    };
    if items.is_empty() {
        return last;
    }
    td_string!(l, program_said.causality_and, first = items.join(", "), second = last).to_string()
}

/// `line 3` for each place, the same line once.
fn lines(locale: Locale, at: &[Pos]) -> Vec<String> {
    let l = locale;
    let mut numbers: Vec<u32> = at.iter().map(|p| p.line).collect();
    numbers.dedup();
    numbers
        .into_iter()
        .map(|n| td_string!(l, program_said.causality_line, line = n.to_string()).to_string())
        .collect()
}

/// The inputs and events of an instant: `bump and the wait of line 3 ending`, or `no input`.
fn instant_inputs(locale: Locale, instant: &ExampleInstant) -> String {
    let l = locale;
    let mut parts: Vec<String> = instant.inputs.iter().map(|s| s.written(lang(locale))).collect();
    parts.extend(instant.events.iter().map(|event| {
        match *event {
            ExampleEvent::Arrives { at } => {
                td_string!(l, program_said.causality_arrives, line = at.line.to_string()).to_string()
            }
            ExampleEvent::WaitEnds { at } => {
                td_string!(l, program_said.causality_wait_ends, line = at.line.to_string()).to_string()
            }
            ExampleEvent::CountReached { at } => {
                td_string!(l, program_said.causality_count_reached, line = at.line.to_string()).to_string()
            }
            ExampleEvent::TimesOut { at } => {
                td_string!(l, program_said.causality_times_out, line = at.line.to_string()).to_string()
            }
            ExampleEvent::LastRound { at } => td_string!(
                l,
                program_said.causality_last_round,
                repeat = Keyword::Repeat.word(lang(locale)),
                line = at.line.to_string()
            )
            .to_string(),
            ExampleEvent::Holds { at } => {
                td_string!(l, program_said.causality_holds, line = at.line.to_string()).to_string()
            }
        }
    }));
    if parts.is_empty() {
        td_string!(l, program_said.causality_no_input).to_string()
    } else {
        and(locale, parts)
    }
}

/// The instants before, from the start: `an instant with no input, then an instant with bump`, runs of quiet
/// instants counted (`3 instants with no input`).
fn path(locale: Locale, before: &[ExampleInstant]) -> String {
    let l = locale;
    let mut steps: Vec<String> = Vec::new();
    let mut quiet = 0;
    let flush = |quiet: &mut usize, steps: &mut Vec<String>| {
        match *quiet {
            0 => {}
            1 => steps.push(td_string!(l, program_said.causality_quiet).to_string()),
            n => steps.push(td_string!(l, program_said.causality_quiet_n, count = n.to_string()).to_string()),
        }
        *quiet = 0;
    };
    for instant in before {
        if instant.inputs.is_empty() && instant.events.is_empty() {
            quiet += 1;
            continue;
        }
        flush(&mut quiet, &mut steps);
        steps.push(td_string!(l, program_said.causality_step, what = instant_inputs(locale, instant)).to_string());
    }
    flush(&mut quiet, &mut steps);
    let Some(first) = steps.first().cloned() else {
        return String::new();
    };
    steps[1..].iter().fold(first, |acc, step| {
        td_string!(l, program_said.causality_then, first = acc, second = step.clone()).to_string()
    })
}

fn quoted(text: &str) -> String {
    format!("\u{201c}{text}\u{201d}")
}

fn expected_text(locale: Locale, expected: &Expected) -> String {
    let l = locale;
    match expected {
        Expected::Statement => td_string!(l, program_said.a_statement).to_string(),
        Expected::Keyword(keyword) => quoted(keyword.word(lang(locale))),
        Expected::Number => td_string!(l, program_said.a_number).to_string(),
        Expected::Signal => td_string!(l, program_said.a_signal).to_string(),
        Expected::Name => td_string!(l, program_said.a_name).to_string(),
        Expected::QuotedName => td_string!(l, program_said.a_quoted_name).to_string(),
        Expected::TimeUnit => quoted("s / ms"),
        Expected::CoilLetter => td_string!(l, program_said.a_coil_letter).to_string(),
        Expected::WindOrUnwind => {
            let (wind, unwind) = (
                cablebot_shared::reactive::Keyword::Wind.word(lang(locale)),
                cablebot_shared::reactive::Keyword::Unwind.word(lang(locale)),
            );
            format!("{} / {}", quoted(wind), quoted(unwind))
        }
        Expected::ToOrBy => match locale {
            Locale::en => format!("{} / {}", quoted("to"), quoted("by")),
            Locale::fr => format!("{} / {}", quoted("à"), quoted("de")),
        },
        Expected::OpenBrace => quoted("{"),
        Expected::CloseBrace => quoted("}"),
        Expected::OpenParen => quoted("("),
        Expected::CloseParen => quoted(")"),
        Expected::Comma => quoted(","),
        Expected::StatementEnd => td_string!(l, program_said.a_statement_end).to_string(),
        Expected::At => match locale {
            Locale::en => quoted("at"),
            Locale::fr => quoted("à"),
        },
        Expected::Expression => td_string!(l, program_said.an_expression).to_string(),
        Expected::Condition => td_string!(l, program_said.a_condition).to_string(),
        Expected::Equals => quoted("="),
    }
}

fn found_text(locale: Locale, found: &Found) -> String {
    let l = locale;
    match found {
        Found::EndOfProgram => td_string!(l, program_said.end_of_program).to_string(),
        Found::Text(text) => quoted(text),
    }
}
