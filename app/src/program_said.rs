//! What the reactive-program checker says (a [`Diagnostic`]: a code with its arguments), in the page's language:
//! the same words on the server's refusals and under the editor while a student types.

use crate::i18n::*;
use cablebot_shared::reactive::{Code, Diagnostic, Expected, Found, Lang, LoopKind, RuntimeError};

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
        Code::CausalityCycle { signal, through } => td_string!(
            l,
            program_said.causality_cycle,
            signal = signal.clone(),
            through = through.join(" → ")
        )
        .to_string(),
        Code::NeverEmitted { name } => td_string!(l, program_said.never_emitted, name = name.clone()).to_string(),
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
