//! The dry run's list of input signals as a student types it: one per line, `bump at 1.2 s`,
//! `button red at 3 s`, or in French `choc à 1.2 s`, `bouton rouge à 3 s` (`#` comments, `;` separators).

use super::ast::Signal;
use super::diagnostic::{Code, Diagnostic, Expected};
use super::dry_run::TimedSignal;
use super::lexer::{at_line_end, fail, peek, run, skip, token, In, PResult, Tok};
use super::parser::{duration, signal_ref};

/// Parses the list; the first mistake comes back with its line:column.
pub fn parse_timed_signals(source: &str) -> Result<Vec<TimedSignal>, Diagnostic> {
    run(source, entries)
}

fn entries(i: &mut In<'_>) -> PResult<Vec<TimedSignal>> {
    let mut out = Vec::new();
    loop {
        let t = peek(i)?;
        match t.tok {
            Tok::End => return Ok(out),
            Tok::Punct(';') => {
                token(i)?;
                continue;
            }
            _ => {}
        }
        let signal = signal_ref(i)?;
        if let Signal::Emitted(name) = &signal.signal {
            return fail(
                signal.span.start.offset,
                signal.span.end.offset,
                Code::NotAnInput { name: name.clone() },
            );
        }
        let at = token(i)?;
        if !at.is_word(&["at", "à"]) {
            return at.unexpected(Expected::At);
        }
        out.push(TimedSignal {
            at_s: duration(i)?,
            signal: signal.signal,
        });
        skip(i, false)?;
        let after = peek(i)?;
        if !(at_line_end(i) || matches!(after.tok, Tok::End | Tok::Punct(';'))) {
            return after.unexpected(Expected::StatementEnd);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reactive::{Builtin, Found};

    #[test]
    fn english_and_french_lines_give_the_same_list() {
        let en = parse_timed_signals("bump at 1.2 s\n# the red card\nbutton red at 3 s; shake at 500 ms").expect("en");
        let fr = parse_timed_signals("choc à 1.2 s\nbouton red a 3 s\nsecousse à 500 ms").expect("fr");
        assert_eq!(en, fr);
        assert_eq!(
            en,
            [
                TimedSignal {
                    at_s: 1.2,
                    signal: Signal::Builtin(Builtin::Bump)
                },
                TimedSignal {
                    at_s: 3.0,
                    signal: Signal::Button("red".into())
                },
                TimedSignal {
                    at_s: 0.5,
                    signal: Signal::Builtin(Builtin::Shake)
                },
            ]
        );
        assert_eq!(parse_timed_signals("  # nothing\n").expect("empty"), []);
    }

    #[test]
    fn mistakes_name_their_place() {
        let e = parse_timed_signals("bump at 1 s\nbump 2 s").expect_err("no at");
        assert_eq!((e.span.start.line, e.span.start.column), (2, 6));
        assert_eq!(
            e.code,
            Code::Expected {
                expected: Expected::At,
                found: Found::Text("2".into())
            }
        );
        let e = parse_timed_signals("done at 1 s").expect_err("emitted");
        assert_eq!(e.code, Code::NotAnInput { name: "done".into() });
        let e = parse_timed_signals("bump at 1 s bump at 2 s").expect_err("two on a line");
        assert_eq!(e.span.start.column, 13);
    }
}
