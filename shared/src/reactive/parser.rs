//! Source text → [`Program`], with winnow. The first syntax error stops the parse and comes back as a
//! [`Diagnostic`] with its line:column and a [`Code`].
//!
//! Inside a statement, spaces, new lines and comments may stand between any two words, so `} when S` may
//! start a new line; between two statements there must be a new line or a `;`.

use winnow::ascii::digit0;
use winnow::combinator::opt;
use winnow::error::{ErrMode, ParserError};
use winnow::stream::{Location, Stream};
use winnow::token::{one_of, take_till, take_while};
use winnow::{LocatingSlice, Parser, Stateful};

use super::ast::{CoilTurn, Motion, Pos, Program, Signal, SignalRef, Span, Stmt, StmtKind, Within};
use super::diagnostic::{Code, Diagnostic, Expected, Found};
use super::lang::{classify, is_word, Keyword, Word};
use super::limits::{MAX_COORD_M, MAX_DEPTH, MAX_REPEAT, MAX_SECONDS, MAX_SOURCE_BYTES, MAX_TURNS};
use crate::point::MAX_COILS;

/// Parses a whole program. Does not check it: see [`check`](super::check::check).
pub fn parse(source: &str) -> Result<Program, Diagnostic> {
    let lines = LineIndex::new(source);
    if source.len() > MAX_SOURCE_BYTES {
        let at = lines.span(MAX_SOURCE_BYTES, MAX_SOURCE_BYTES);
        return Err(Diagnostic::error(
            at,
            Code::SourceTooLong {
                max_bytes: MAX_SOURCE_BYTES,
            },
        ));
    }
    let mut input = In {
        input: LocatingSlice::new(source),
        state: &lines,
    };
    match sequence(&mut input, 0, None) {
        Ok(body) => Ok(Program { body }),
        Err(e) => {
            let e = match e {
                ErrMode::Backtrack(e) | ErrMode::Cut(e) => e,
                ErrMode::Incomplete(_) => SyntaxError {
                    start: source.len(),
                    end: source.len(),
                    code: None,
                },
            };
            let code = e.code.unwrap_or(Code::Expected {
                expected: Expected::Statement,
                found: Found::EndOfProgram,
            });
            Err(Diagnostic::error(lines.span(e.start, e.end), code))
        }
    }
}

/// Byte offsets → line:column.
#[derive(Debug)]
pub(crate) struct LineIndex<'s> {
    source: &'s str,
    line_starts: Vec<usize>,
}

impl<'s> LineIndex<'s> {
    pub(crate) fn new(source: &'s str) -> Self {
        let line_starts = std::iter::once(0)
            .chain(source.match_indices('\n').map(|(at, _)| at + 1))
            .collect::<Vec<_>>();
        LineIndex { source, line_starts }
    }

    pub(crate) fn pos(&self, offset: usize) -> Pos {
        let offset = offset.min(self.source.len());
        let line = self.line_starts.partition_point(|&start| start <= offset).max(1);
        let start = self.line_starts[line - 1];
        let column = self.source.get(start..offset).map_or(0, |s| s.chars().count()) + 1;
        Pos {
            line: line as u32,
            column: column as u32,
            offset,
        }
    }

    pub(crate) fn span(&self, start: usize, end: usize) -> Span {
        Span {
            start: self.pos(start),
            end: self.pos(end),
        }
    }
}

type In<'a> = Stateful<LocatingSlice<&'a str>, &'a LineIndex<'a>>;
type PResult<T> = Result<T, ErrMode<SyntaxError>>;

/// The parser's error: byte offsets and the code (none only for winnow's own backtracking, which the
/// grammar always turns into a code before it leaves a statement).
#[derive(Debug, Clone)]
struct SyntaxError {
    start: usize,
    end: usize,
    code: Option<Code>,
}

impl<'a> ParserError<In<'a>> for SyntaxError {
    type Inner = Self;

    fn from_input(input: &In<'a>) -> Self {
        let at = input.current_token_start();
        SyntaxError {
            start: at,
            end: at,
            code: None,
        }
    }

    fn into_inner(self) -> Result<Self::Inner, Self> {
        Ok(self)
    }
}

fn fail<T>(start: usize, end: usize, code: Code) -> PResult<T> {
    Err(ErrMode::Cut(SyntaxError {
        start,
        end,
        code: Some(code),
    }))
}

/// One lexical token.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok<'a> {
    Word(&'a str),
    Number(&'a str),
    Quoted(&'a str),
    Punct(char),
    End,
}

#[derive(Debug, Clone, Copy)]
struct Token<'a> {
    tok: Tok<'a>,
    start: usize,
    end: usize,
}

impl Token<'_> {
    fn found(&self) -> Found {
        match self.tok {
            Tok::End => Found::EndOfProgram,
            Tok::Word(t) | Tok::Number(t) => Found::Text(t.to_string()),
            Tok::Quoted(t) => Found::Text(format!("\"{t}\"")),
            Tok::Punct(c) => Found::Text(c.to_string()),
        }
    }

    fn unexpected<T>(&self, expected: Expected) -> PResult<T> {
        fail(
            self.start,
            self.end,
            Code::Expected {
                expected,
                found: self.found(),
            },
        )
    }

    fn is_word(&self, words: &[&str]) -> bool {
        matches!(self.tok, Tok::Word(w) if is_word(w, words))
    }
}

/// Skips spaces, tabs, comments and (when `newlines`) line ends; says whether a line end was crossed.
fn skip(i: &mut In<'_>, newlines: bool) -> PResult<bool> {
    let mut crossed = false;
    loop {
        take_while(0.., [' ', '\t', '\r']).parse_next(i)?;
        match i.peek_token() {
            Some('#') => {
                take_till(0.., '\n').parse_next(i)?;
            }
            Some('\n') if newlines => {
                i.next_token();
                crossed = true;
            }
            _ => return Ok(crossed),
        }
    }
}

fn number_text<'a>(i: &mut In<'a>) -> PResult<&'a str> {
    let sign = opt(one_of(['+', '-']));
    let fraction = opt(('.', digit0));
    let exponent = opt((
        one_of(['e', 'E']),
        opt(one_of(['+', '-'])),
        take_while(1.., |c: char| c.is_ascii_digit()),
    ));
    (sign, digit0, fraction, exponent).take().parse_next(i)
}

fn word_text<'a>(i: &mut In<'a>) -> PResult<&'a str> {
    (
        one_of(|c: char| c.is_alphabetic() || c == '_'),
        take_while(0.., |c: char| c.is_alphanumeric() || c == '_'),
    )
        .take()
        .parse_next(i)
}

/// Skips what may stand between words, then reads one token.
fn token<'a>(i: &mut In<'a>) -> PResult<Token<'a>> {
    skip(i, true)?;
    let start = i.current_token_start();
    let rest: &str = &i.input;
    let mut chars = rest.chars();
    let tok = match (chars.next(), chars.next()) {
        (None, _) => Tok::End,
        (Some('"'), _) => {
            i.next_token();
            let text = take_till(0.., ['"', '\n']).parse_next(i)?;
            if i.peek_token() != Some('"') {
                return fail(start, start + 1, Code::UnclosedString);
            }
            i.next_token();
            Tok::Quoted(text)
        }
        (Some(c), next)
            if c.is_ascii_digit() || ("+-.".contains(c) && next.is_some_and(|n| n.is_ascii_digit() || n == '.')) =>
        {
            let text = number_text(i)?;
            if !text.chars().any(|c| c.is_ascii_digit()) {
                i.next_token();
                Tok::Punct(c)
            } else {
                Tok::Number(text)
            }
        }
        (Some(c), _) if c.is_alphabetic() || c == '_' => Tok::Word(word_text(i)?),
        (Some(c), _) => {
            i.next_token();
            Tok::Punct(c)
        }
    };
    Ok(Token {
        tok,
        start,
        end: i.current_token_start(),
    })
}

fn peek<'a>(i: &mut In<'a>) -> PResult<Token<'a>> {
    let checkpoint = i.checkpoint();
    let t = token(i);
    i.reset(&checkpoint);
    t
}

/// Consumes the next word if it is one of `words` (possibly after new lines); otherwise consumes nothing.
fn optional_word(i: &mut In<'_>, words: &[&str]) -> PResult<bool> {
    let checkpoint = i.checkpoint();
    match token(i) {
        Ok(t) if t.is_word(words) => Ok(true),
        _ => {
            i.reset(&checkpoint);
            Ok(false)
        }
    }
}

fn keyword_words(k: Keyword) -> [&'static str; 2] {
    [k.word(super::lang::Lang::En), k.word(super::lang::Lang::Fr)]
}

fn expect_word(i: &mut In<'_>, words: &[&str], expected: Expected) -> PResult<()> {
    let t = token(i)?;
    if t.is_word(words) {
        Ok(())
    } else {
        t.unexpected(expected)
    }
}

fn expect_punct(i: &mut In<'_>, c: char, expected: Expected) -> PResult<usize> {
    let t = token(i)?;
    if t.tok == Tok::Punct(c) {
        Ok(t.start)
    } else {
        t.unexpected(expected)
    }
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
        let crossed = skip(i, false)?;
        let after = peek(i)?;
        let ends = crossed
            || i.peek_token() == Some('\n')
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
                StmtKind::Motion {
                    motion: Motion::MoveTo { target: triple(i)? },
                }
            } else if t.is_word(&["by"]) {
                StmtKind::Motion {
                    motion: Motion::MoveBy { delta: triple(i)? },
                }
            } else {
                return t.unexpected(Expected::ToOrBy);
            }
        }
        Word::Aller => {
            let t = peek(i)?;
            if t.is_word(&["à"]) {
                token(i)?;
                StmtKind::Motion {
                    motion: Motion::MoveTo { target: triple(i)? },
                }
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
            StmtKind::Motion {
                motion: Motion::MoveBy { delta: triple(i)? },
            }
        }
        Word::En => {
            expect_word(i, &["parallèle"], Expected::Keyword(Keyword::Par))?;
            par(i, depth)?
        }
        Word::Attendre => {
            if matches!(peek(i)?.tok, Tok::Number(_)) {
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
        Word::Keyword(Keyword::Await) => await_rest(i, depth)?,
        Word::Keyword(Keyword::Repeat) => {
            let count = whole_number(i)?;
            StmtKind::Repeat {
                count,
                body: block(i, depth)?,
            }
        }
        Word::Keyword(Keyword::Loop) => StmtKind::Loop { body: block(i, depth)? },
        Word::Keyword(Keyword::Par) => par(i, depth)?,
        Word::Keyword(Keyword::Abort) => {
            let body = block(i, depth)?;
            expect_word(i, &keyword_words(Keyword::When), Expected::Keyword(Keyword::When))?;
            let signal = signal_ref(i)?;
            let handler = if optional_word(i, &keyword_words(Keyword::Then))? {
                Some(block(i, depth)?)
            } else {
                None
            };
            StmtKind::Abort { body, signal, handler }
        }
        Word::Keyword(Keyword::Suspend) => {
            let body = block(i, depth)?;
            expect_word(i, &keyword_words(Keyword::When), Expected::Keyword(Keyword::When))?;
            StmtKind::Suspend {
                body,
                signal: signal_ref(i)?,
            }
        }
        Word::Keyword(Keyword::Every) => {
            let signal = signal_ref(i)?;
            StmtKind::Every {
                signal,
                body: block(i, depth)?,
            }
        }
        Word::Keyword(Keyword::Emit) => {
            let t = token(i)?;
            let signal = match t.tok {
                Tok::Word(w) => match classify(w) {
                    Word::Name => {
                        let span = i.state.span(first.start, t.end);
                        return Ok(Stmt {
                            kind: StmtKind::Emit { name: w.to_string() },
                            span,
                        });
                    }
                    Word::Builtin(b) => Signal::Builtin(b),
                    Word::Keyword(Keyword::Button) => Signal::Button(button_name(i)?),
                    _ => return t.unexpected(Expected::Name),
                },
                _ => return t.unexpected(Expected::Name),
            };
            return fail(first.start, i.current_token_start(), Code::EmitInput { signal });
        }
        _ => return first.unexpected(Expected::Statement),
    };
    Ok(Stmt {
        kind,
        span: i.state.span(first.start, i.current_token_start()),
    })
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
    let signal = signal_ref(i)?;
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

fn signal_ref(i: &mut In<'_>) -> PResult<SignalRef> {
    let immediate = optional_word(i, &keyword_words(Keyword::Immediate))?;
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
        immediate,
    })
}

/// A button's name: any word, reserved or not (`button go`), since nothing else can stand there.
fn button_name(i: &mut In<'_>) -> PResult<String> {
    let t = token(i)?;
    match t.tok {
        Tok::Word(w) => Ok(w.to_string()),
        _ => t.unexpected(Expected::Name),
    }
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
fn duration(i: &mut In<'_>) -> PResult<f64> {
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

/// `(x, y, z)`.
fn triple(i: &mut In<'_>) -> PResult<[f64; 3]> {
    expect_punct(i, '(', Expected::OpenParen)?;
    let x = bounded(i, -MAX_COORD_M, MAX_COORD_M)?;
    expect_punct(i, ',', Expected::Comma)?;
    let y = bounded(i, -MAX_COORD_M, MAX_COORD_M)?;
    expect_punct(i, ',', Expected::Comma)?;
    let z = bounded(i, -MAX_COORD_M, MAX_COORD_M)?;
    expect_punct(i, ')', Expected::CloseParen)?;
    Ok([x, y, z])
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
