//! The words of the language: tokens (words, numbers, quoted names, punctuation) read with winnow from the
//! source, byte offsets turned into line:column, and the parser's error, which carries a [`Code`] rather
//! than a sentence.

use winnow::ascii::digit0;
use winnow::combinator::opt;
use winnow::error::{ErrMode, ParserError};
use winnow::stream::{Location, Stream};
use winnow::token::{one_of, take_till, take_while};
use winnow::{LocatingSlice, Parser, Stateful};

use super::ast::{Pos, Span};
use super::diagnostic::{Code, Diagnostic, Expected, Found};
use super::lang::{is_word, Keyword, Lang};
use super::limits::MAX_SOURCE_BYTES;

/// Runs `grammar` on the whole of `source`; the first error comes back with its line:column.
pub(crate) fn run<T>(source: &str, grammar: impl FnOnce(&mut In<'_>) -> PResult<T>) -> Result<T, Diagnostic> {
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
    grammar(&mut input).map_err(|e| {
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
        Diagnostic::error(lines.span(e.start, e.end), code)
    })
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

pub(crate) type In<'a> = Stateful<LocatingSlice<&'a str>, &'a LineIndex<'a>>;
pub(crate) type PResult<T> = Result<T, ErrMode<SyntaxError>>;

/// The parser's error: byte offsets and the code (none only for winnow's own backtracking, which the
/// grammar always turns into a code before it leaves a statement).
#[derive(Debug, Clone)]
pub(crate) struct SyntaxError {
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

pub(crate) fn fail<T>(start: usize, end: usize, code: Code) -> PResult<T> {
    Err(ErrMode::Cut(SyntaxError {
        start,
        end,
        code: Some(code),
    }))
}

/// One lexical token.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Tok<'a> {
    Word(&'a str),
    Number(&'a str),
    Quoted(&'a str),
    Punct(char),
    End,
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct Token<'a> {
    pub tok: Tok<'a>,
    pub start: usize,
    pub end: usize,
}

impl Token<'_> {
    pub(crate) fn found(&self) -> Found {
        match self.tok {
            Tok::End => Found::EndOfProgram,
            Tok::Word(t) | Tok::Number(t) => Found::Text(t.to_string()),
            Tok::Quoted(t) => Found::Text(format!("\"{t}\"")),
            Tok::Punct(c) => Found::Text(c.to_string()),
        }
    }

    pub(crate) fn unexpected<T>(&self, expected: Expected) -> PResult<T> {
        fail(
            self.start,
            self.end,
            Code::Expected {
                expected,
                found: self.found(),
            },
        )
    }

    pub(crate) fn is_word(&self, words: &[&str]) -> bool {
        matches!(self.tok, Tok::Word(w) if is_word(w, words))
    }
}

/// Skips spaces, tabs, comments and (when `newlines`) line ends.
pub(crate) fn skip(i: &mut In<'_>, newlines: bool) -> PResult<()> {
    loop {
        take_while(0.., [' ', '\t', '\r']).parse_next(i)?;
        match i.peek_token() {
            Some('#') => {
                take_till(0.., '\n').parse_next(i)?;
            }
            Some('\n') if newlines => {
                i.next_token();
            }
            _ => return Ok(()),
        }
    }
}

/// True when the next character ends the line.
pub(crate) fn at_line_end(i: &In<'_>) -> bool {
    i.peek_token() == Some('\n')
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
pub(crate) fn token<'a>(i: &mut In<'a>) -> PResult<Token<'a>> {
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

pub(crate) fn peek<'a>(i: &mut In<'a>) -> PResult<Token<'a>> {
    let checkpoint = i.checkpoint();
    let t = token(i);
    i.reset(&checkpoint);
    t
}

/// Consumes the next word if it is one of `words` (possibly after new lines); otherwise consumes nothing.
pub(crate) fn optional_word(i: &mut In<'_>, words: &[&str]) -> PResult<bool> {
    let checkpoint = i.checkpoint();
    match token(i) {
        Ok(t) if t.is_word(words) => Ok(true),
        _ => {
            i.reset(&checkpoint);
            Ok(false)
        }
    }
}

pub(crate) fn keyword_words(k: Keyword) -> [&'static str; 2] {
    [k.word(Lang::En), k.word(Lang::Fr)]
}

pub(crate) fn expect_word(i: &mut In<'_>, words: &[&str], expected: Expected) -> PResult<()> {
    let t = token(i)?;
    if t.is_word(words) {
        Ok(())
    } else {
        t.unexpected(expected)
    }
}

pub(crate) fn expect_punct(i: &mut In<'_>, c: char, expected: Expected) -> PResult<usize> {
    let t = token(i)?;
    if t.tok == Tok::Punct(c) {
        Ok(t.start)
    } else {
        t.unexpected(expected)
    }
}
