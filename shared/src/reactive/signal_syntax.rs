//! How a signal is written (`bump`, `button red`, `done`): shared by the statements' grammar and the
//! expressions' (`pre(S)`).

use winnow::stream::Location;

use super::ast::{Signal, SignalRef};
use super::diagnostic::Expected;
use super::lang::{classify, Keyword, Word};
use super::lexer::{token, In, PResult, Tok};

/// A signal, without `immediate` or a count.
pub(crate) fn plain_signal(i: &mut In<'_>) -> PResult<SignalRef> {
    let t = token(i)?;
    let signal = match t.tok {
        Tok::Word(w) => match classify(w) {
            Word::Builtin(b) => Signal::Builtin(b),
            Word::Keyword(Keyword::Button) => Signal::Button(button_name(i)?),
            Word::Name => Signal::Emitted(w.to_string()),
            _ => return t.unexpected(Expected::Signal),
        },
        _ => return t.unexpected(Expected::Signal),
    };
    Ok(SignalRef {
        signal,
        span: i.state.span(t.start, i.current_token_start()),
        immediate: false,
        count: None,
    })
}

/// A button's name: any word, reserved or not (`button go`), since nothing else can stand there.
pub(crate) fn button_name(i: &mut In<'_>) -> PResult<String> {
    let t = token(i)?;
    match t.tok {
        Tok::Word(w) => Ok(w.to_string()),
        _ => t.unexpected(Expected::Name),
    }
}
