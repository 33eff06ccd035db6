//! Source text → [`Program`]: the grammar, over the tokens of the lexer. The first syntax error stops the
//! parse and comes back as a [`Diagnostic`] with its line:column and a [`Code`].
//!
//! Inside a statement, spaces, new lines and comments may stand between any two words, so `} when S` may
//! start a new line; between two statements there must be a new line or a `;`.

use winnow::stream::{Location, Stream};

use super::ast::{CoilTurn, Count, Expr, Motion, Program, Signal, SignalRef, Stmt, StmtKind, Within};
use super::diagnostic::{Code, Diagnostic, Expected};
use super::expr::{condition_or_signal, constant_value, expression, is_constant};
use super::lang::{classify, same_word, Builtin, Keyword, Lang, Word};
use super::lexer::{
    at_line_end, expect_punct, expect_word, fail, keyword_words, optional_word, peek, run, skip, token, In, PResult,
    Tok,
};
use super::limits::{MAX_COORD_M, MAX_DEPTH, MAX_REPEAT, MAX_SECONDS, MAX_TURNS};
use super::signal_syntax::{button_name, plain_signal};
use crate::point::MAX_COILS;

/// Parses a whole program. Does not check it: see [`check`](super::check::check).
pub fn parse(source: &str) -> Result<Program, Diagnostic> {
    run(source, |i| sequence(i, 0, None)).map(|body| Program { body })
}

/// Statements until the end of the source (`open` none) or the `}` matching the `{` at `open`.
fn sequence(i: &mut In<'_>, depth: usize, open: Option<usize>) -> PResult<Vec<Stmt>> {
    let mut body = Vec::new();
    loop {
        let t = peek(i)?;
        match (t.tok, open) {
            (Tok::End, None) => return Ok(body),
            (Tok::End, Some(at)) => return fail(at, at + 1, Code::UnclosedBrace),
            (Tok::Punct('}'), Some(_)) => {
                token(i)?;
                return Ok(body);
            }
            (Tok::Punct(';'), _) => {
                token(i)?;
                continue;
            }
            _ => {}
        }
        body.push(statement(i, depth)?);
        skip(i, false)?;
        let after = peek(i)?;
        let ends = at_line_end(i)
            || matches!(after.tok, Tok::End | Tok::Punct(';'))
            || (after.tok == Tok::Punct('}') && open.is_some());
        if !ends {
            return after.unexpected(Expected::StatementEnd);
        }
    }
}

fn block(i: &mut In<'_>, depth: usize) -> PResult<Vec<Stmt>> {
    let at = expect_punct(i, '{', Expected::OpenBrace)?;
    if depth + 1 > MAX_DEPTH {
        return fail(at, at + 1, Code::TooDeep { max: MAX_DEPTH });
    }
    sequence(i, depth + 1, Some(at))
}

fn statement(i: &mut In<'_>, depth: usize) -> PResult<Stmt> {
    let first = peek(i)?;
    if first.tok == Tok::Punct('{') {
        let body = block(i, depth)?;
        return Ok(Stmt {
            kind: StmtKind::Block { body },
            span: i.state.span(first.start, i.current_token_start()),
        });
    }
    token(i)?;
    let Tok::Word(word) = first.tok else {
        return first.unexpected(Expected::Statement);
    };
    let kind = match classify(word) {
        Word::Move => {
            let t = token(i)?;
            if t.is_word(&["to"]) {
                move_statement(i, false)?
            } else if t.is_word(&["by"]) {
                move_statement(i, true)?
            } else {
                return t.unexpected(Expected::ToOrBy);
            }
        }
        Word::Aller => {
            let t = peek(i)?;
            if t.is_word(&["à"]) {
                token(i)?;
                move_statement(i, false)?
            } else if let Tok::Quoted(_) = t.tok {
                StmtKind::Motion {
                    motion: Motion::Go { name: quoted(i)? },
                }
            } else {
                return t.unexpected(Expected::QuotedName);
            }
        }
        Word::Deplacer => {
            expect_word(i, &["de"], Expected::Keyword(Keyword::MoveBy))?;
            move_statement(i, true)?
        }
        Word::En => {
            expect_word(i, &["parallèle"], Expected::Keyword(Keyword::Par))?;
            par(i, depth)?
        }
        // `attendre 2 s` and `await 2 s` wait; `attendre 3 choc`, `await 3 bump` count.
        Word::Attendre | Word::Keyword(Keyword::Await) => {
            if number_then_unit(i)? {
                StmtKind::Wait { seconds: duration(i)? }
            } else {
                await_rest(i, depth)?
            }
        }
        Word::Keyword(Keyword::Go) => StmtKind::Motion {
            motion: Motion::Go { name: quoted(i)? },
        },
        Word::Keyword(Keyword::Coil) => StmtKind::Motion { motion: coil(i)? },
        Word::Keyword(Keyword::Wait) => StmtKind::Wait { seconds: duration(i)? },
        Word::Keyword(Keyword::Repeat) => {
            let count = whole_number(i)?;
            StmtKind::Repeat {
                count,
                body: block(i, depth)?,
            }
        }
        Word::Keyword(Keyword::Loop) => {
            let body = block(i, depth)?;
            // `each` may start a new line; `chaque` only on the `}`'s line (on a line of its own it starts an
            // `every`, `chaque S { … }`, as before).
            skip(i, false)?;
            let each = if !at_line_end(i) && peek(i)?.is_word(&keyword_words(Keyword::Each)) {
                token(i)?;
                true
            } else {
                optional_word(i, &[Keyword::Each.word(Lang::En)])?
            };
            if each {
                // `loop … each immediate S` would restart at once, again and again.
                let t = peek(i)?;
                if t.is_word(&keyword_words(Keyword::Immediate)) {
                    return t.unexpected(Expected::Signal);
                }
                StmtKind::LoopEach {
                    body,
                    signal: counted_ref(i, true)?,
                }
            } else {
                StmtKind::Loop { body }
            }
        }
        // `present S`, `if S`, `si S`: a signal alone is tested in this instant; `if n > 2`, `if pre(S)`, `si n > 2`:
        // a condition (the English `present` takes a signal only).
        Word::Keyword(Keyword::Present | Keyword::If) => {
            let test = if same_word(word, Keyword::Present.word(Lang::En)) {
                Err(plain_signal(i)?)
            } else {
                condition_or_signal(i)?
            };
            let then = block(i, depth)?;
            let otherwise = if optional_word(i, &keyword_words(Keyword::Else))? {
                Some(block(i, depth)?)
            } else {
                None
            };
            match test {
                Err(signal) => StmtKind::Present {
                    signal,
                    then,
                    otherwise,
                },
                Ok(cond) => StmtKind::If { cond, then, otherwise },
            }
        }
        Word::Keyword(Keyword::Signal) => {
            let name = trap_name(i)?;
            StmtKind::Signal {
                name,
                body: block(i, depth)?,
            }
        }
        Word::Keyword(Keyword::Var) => {
            let name = trap_name(i)?;
            expect_punct(i, '=', Expected::Equals)?;
            StmtKind::Var {
                name,
                value: expression(i)?,
            }
        }
        // `n = n + 1` (a single `=`: `n == 1` is no statement).
        Word::Name if peek(i)?.tok == Tok::Punct('=') && !equals_twice(i)? => {
            token(i)?;
            StmtKind::Assign {
                name: word.to_string(),
                value: expression(i)?,
            }
        }
        Word::Keyword(Keyword::Pause) => StmtKind::Pause,
        Word::Keyword(Keyword::Halt) => StmtKind::Halt,
        Word::Keyword(Keyword::Sustain) => StmtKind::Sustain {
            name: own_name(i, first.start)?,
        },
        Word::Keyword(Keyword::Trap) => {
            let name = trap_name(i)?;
            StmtKind::Trap {
                name,
                body: block(i, depth)?,
            }
        }
        Word::Keyword(Keyword::Exit) => StmtKind::Exit { name: trap_name(i)? },
        Word::Keyword(Keyword::Weak) => {
            expect_word(i, &keyword_words(Keyword::Abort), Expected::Keyword(Keyword::Abort))?;
            abort_rest(i, depth, true)?
        }
        Word::Keyword(Keyword::Par) => par(i, depth)?,
        Word::Keyword(Keyword::Abort) => abort_rest(i, depth, false)?,
        Word::Keyword(Keyword::Suspend) => {
            let body = block(i, depth)?;
            expect_word(i, &keyword_words(Keyword::When), Expected::Keyword(Keyword::When))?;
            StmtKind::Suspend {
                body,
                signal: signal_ref(i)?,
            }
        }
        Word::Keyword(Keyword::Every) => {
            let signal = counted_ref(i, true)?;
            StmtKind::Every {
                signal,
                body: block(i, depth)?,
            }
        }
        Word::Keyword(Keyword::Emit) => {
            let name = own_name(i, first.start)?;
            if peek(i)?.tok == Tok::Punct('(') {
                token(i)?;
                let value = expression(i)?;
                expect_punct(i, ')', Expected::CloseParen)?;
                StmtKind::EmitValue { name, value }
            } else {
                StmtKind::Emit { name }
            }
        }
        _ => return first.unexpected(Expected::Statement),
    };
    Ok(Stmt {
        kind,
        span: i.state.span(first.start, i.current_token_start()),
    })
}

/// The name after `emit` or `sustain` (at `start`): the program's own, never an input.
fn own_name(i: &mut In<'_>, start: usize) -> PResult<String> {
    let t = token(i)?;
    let signal = match t.tok {
        Tok::Word(w) => match classify(w) {
            Word::Name => return Ok(w.to_string()),
            Word::Builtin(b) => Signal::Builtin(b),
            Word::Keyword(Keyword::Button) => Signal::Button(button_name(i)?),
            _ => return t.unexpected(Expected::Name),
        },
        _ => return t.unexpected(Expected::Name),
    };
    fail(start, i.current_token_start(), Code::EmitInput { signal })
}

/// A trap's name: any word that is not reserved.
fn trap_name(i: &mut In<'_>) -> PResult<String> {
    let t = token(i)?;
    match t.tok {
        Tok::Word(w) if classify(w) == Word::Name => Ok(w.to_string()),
        _ => t.unexpected(Expected::Name),
    }
}

/// `abort` (or `weak abort`) has been read: `{ P } when S [then { Q }]`.
fn abort_rest(i: &mut In<'_>, depth: usize, weak: bool) -> PResult<StmtKind> {
    let body = block(i, depth)?;
    expect_word(i, &keyword_words(Keyword::When), Expected::Keyword(Keyword::When))?;
    let signal = counted_ref(i, true)?;
    let handler = if optional_word(i, &keyword_words(Keyword::Then))? {
        Some(block(i, depth)?)
    } else {
        None
    };
    Ok(StmtKind::Abort {
        body,
        signal,
        handler,
        weak,
    })
}

/// True when a number and `s` or `ms` come next (consumes nothing).
fn number_then_unit(i: &mut In<'_>) -> PResult<bool> {
    let checkpoint = i.checkpoint();
    let first = token(i)?;
    let yes = matches!(first.tok, Tok::Number(_)) && token(i)?.is_word(&["s", "ms"]);
    i.reset(&checkpoint);
    Ok(yes)
}

fn par(i: &mut In<'_>, depth: usize) -> PResult<StmtKind> {
    let mut branches = vec![block(i, depth)?];
    let and = keyword_words(Keyword::And);
    if !optional_word(i, &and)? {
        return peek(i)?.unexpected(Expected::Keyword(Keyword::And));
    }
    branches.push(block(i, depth)?);
    while optional_word(i, &and)? {
        branches.push(block(i, depth)?);
    }
    Ok(StmtKind::Par { branches })
}

/// `await` (or `attendre`) has been read: `[immediate] S [within T [else { … }]]`.
fn await_rest(i: &mut In<'_>, depth: usize) -> PResult<StmtKind> {
    let signal = counted_ref(i, false)?;
    let within = if optional_word(i, &keyword_words(Keyword::Within))? {
        let seconds = duration(i)?;
        let handler = if optional_word(i, &keyword_words(Keyword::Else))? {
            Some(block(i, depth)?)
        } else {
            None
        };
        Some(Within { seconds, handler })
    } else {
        None
    };
    Ok(StmtKind::Await { signal, within })
}

pub(crate) fn signal_ref(i: &mut In<'_>) -> PResult<SignalRef> {
    let immediate = optional_word(i, &keyword_words(Keyword::Immediate))?;
    let mut signal = plain_signal(i)?;
    signal.immediate = immediate;
    Ok(signal)
}

/// `[immediate] S`, `N S` or (when `time`) `T s` / `T ms`: a test that may count. `immediate` does not go
/// with a count (as in Esterel: `await immediate 3 S` means nothing).
fn counted_ref(i: &mut In<'_>, time: bool) -> PResult<SignalRef> {
    let immediate = optional_word(i, &keyword_words(Keyword::Immediate))?;
    let t = peek(i)?;
    if !matches!(t.tok, Tok::Number(_)) {
        let mut signal = plain_signal(i)?;
        signal.immediate = immediate;
        return Ok(signal);
    }
    if immediate {
        return t.unexpected(Expected::Signal);
    }
    if number_then_unit(i)? {
        if !time {
            return t.unexpected(Expected::Signal);
        }
        let seconds = duration(i)?;
        return Ok(SignalRef {
            signal: Signal::Builtin(Builtin::Tick),
            span: i.state.span(t.start, i.current_token_start()),
            immediate: false,
            count: Some(Count::Seconds(seconds)),
        });
    }
    let times = whole_number(i)?;
    if times == 0 {
        return fail(t.start, t.end, Code::CountZero);
    }
    let mut signal = plain_signal(i)?;
    signal.span.start = i.state.pos(t.start);
    signal.count = Some(Count::Times(times));
    Ok(signal)
}

fn quoted(i: &mut In<'_>) -> PResult<String> {
    let t = token(i)?;
    match t.tok {
        Tok::Quoted(text) if text.trim().is_empty() => fail(t.start, t.end, Code::EmptyName),
        Tok::Quoted(text) => Ok(text.trim().to_string()),
        _ => t.unexpected(Expected::QuotedName),
    }
}

/// A finite number; `(value, start, end)`.
fn number(i: &mut In<'_>) -> PResult<(f64, usize, usize)> {
    let t = token(i)?;
    let Tok::Number(text) = t.tok else {
        return t.unexpected(Expected::Number);
    };
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok((v, t.start, t.end)),
        _ => fail(t.start, t.end, Code::NumberNotFinite),
    }
}

fn bounded(i: &mut In<'_>, min: f64, max: f64) -> PResult<f64> {
    let (v, start, end) = number(i)?;
    if v < min {
        return fail(start, end, Code::Negative);
    }
    if v.abs() > max {
        return fail(start, end, Code::NumberTooLarge { max });
    }
    Ok(v)
}

fn whole_number(i: &mut In<'_>) -> PResult<u32> {
    let (v, start, end) = number(i)?;
    if v < 0.0 {
        return fail(start, end, Code::Negative);
    }
    if v.fract() != 0.0 {
        return fail(start, end, Code::NotAWholeNumber);
    }
    if v > f64::from(MAX_REPEAT) {
        return fail(
            start,
            end,
            Code::NumberTooLarge {
                max: f64::from(MAX_REPEAT),
            },
        );
    }
    Ok(v as u32)
}

/// `2 s`, `500 ms` → seconds.
pub(crate) fn duration(i: &mut In<'_>) -> PResult<f64> {
    let (v, start, end) = number(i)?;
    if v < 0.0 {
        return fail(start, end, Code::Negative);
    }
    let unit = token(i)?;
    let seconds = if unit.is_word(&["s"]) {
        v
    } else if unit.is_word(&["ms"]) {
        v / 1000.0
    } else {
        return unit.unexpected(Expected::TimeUnit);
    };
    if seconds > MAX_SECONDS {
        return fail(start, unit.end, Code::NumberTooLarge { max: MAX_SECONDS });
    }
    Ok(seconds)
}

/// True when the `=` that comes next is followed at once by another (`==`, a comparison).
fn equals_twice(i: &mut In<'_>) -> PResult<bool> {
    let checkpoint = i.checkpoint();
    token(i)?;
    let twice = i.peek_token() == Some('=');
    i.reset(&checkpoint);
    Ok(twice)
}

/// `(x, y, z)` of a `move to` (`relative`: `move by`): numbers only make a [`Motion`], checked against
/// ±[`MAX_COORD_M`] here; expressions that read variables or signals make a [`StmtKind::ComputedMove`],
/// computed when it starts.
fn move_statement(i: &mut In<'_>, relative: bool) -> PResult<StmtKind> {
    expect_punct(i, '(', Expected::OpenParen)?;
    let x = expression(i)?;
    expect_punct(i, ',', Expected::Comma)?;
    let y = expression(i)?;
    expect_punct(i, ',', Expected::Comma)?;
    let z = expression(i)?;
    expect_punct(i, ')', Expected::CloseParen)?;
    let point = [x, y, z];
    if !point.iter().all(is_constant) {
        return Ok(StmtKind::ComputedMove { relative, point });
    }
    let mut numbers = [0.0; 3];
    for (n, e) in numbers.iter_mut().zip(&point) {
        *n = coordinate(e)?;
    }
    let motion = if relative {
        Motion::MoveBy { delta: numbers }
    } else {
        Motion::MoveTo { target: numbers }
    };
    Ok(StmtKind::Motion { motion })
}

fn coordinate(e: &Expr) -> PResult<f64> {
    let v = constant_value(e)?;
    if v.abs() > MAX_COORD_M {
        return fail(
            e.span.start.offset,
            e.span.end.offset,
            Code::NumberTooLarge { max: MAX_COORD_M },
        );
    }
    Ok(v)
}

/// `coil` has been read: `A wind 0.5` / `A unwind 0.5`.
fn coil(i: &mut In<'_>) -> PResult<Motion> {
    let t = token(i)?;
    let Tok::Word(letter) = t.tok else {
        return t.unexpected(Expected::CoilLetter);
    };
    let mut chars = letter.chars();
    let coil = match (chars.next(), chars.next()) {
        (Some(c), None) if c.is_ascii_alphabetic() => (c.to_ascii_uppercase() as u8 - b'A') as usize,
        _ => return t.unexpected(Expected::CoilLetter),
    };
    if coil >= MAX_COILS {
        return fail(
            t.start,
            t.end,
            Code::UnknownCoil {
                name: letter.to_string(),
            },
        );
    }
    let way = token(i)?;
    let turn = if way.is_word(&keyword_words(Keyword::Wind)) {
        CoilTurn::Wind
    } else if way.is_word(&keyword_words(Keyword::Unwind)) {
        CoilTurn::Unwind
    } else {
        return way.unexpected(Expected::WindOrUnwind);
    };
    let turns = bounded(i, 0.0, MAX_TURNS)?;
    let turns = match turn {
        CoilTurn::Wind => turns,
        CoilTurn::Unwind => -turns,
    };
    Ok(Motion::Coil { coil, turns })
}
