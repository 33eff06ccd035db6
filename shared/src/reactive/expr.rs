//! Numbers a program computes with: the grammar of expressions and conditions (over the lexer's tokens), and
//! how they are computed against the values of an instant.
//!
//! ```text
//! condition  := pre "(" signal ")" | sum compare sum          compare := < <= ≤ > >= ≥ = == != ≠
//! sum        := term (("+" | "-" | "−") term)*
//! term       := unary (("*" | "×" | "/" | "÷") unary)*
//! unary      := ("-" | "−") unary | "√" unary | atom
//! atom       := number | variable | "?" signal | pre "(" "?" signal ")" | "(" sum ")"
//!             | sqrt "(" sum ")" | racine "(" sum ")" | min "(" sum ("," sum)+ ")" | max "(" … ")"
//! ```
//!
//! A computation that has no number for an answer (a division by zero, the square root of a negative number, a
//! result too large to be a number) is an error naming the expression, never a NaN or an infinity: a position
//! built from it can never be NaN.

use winnow::stream::{Location, Stream};

use super::ast::{BinOp, CmpOp, Cond, CondKind, Expr, ExprKind, Function, Signal, Span};
use super::diagnostic::{Code, Expected};
use super::lang::{classify, same_word, Word};
use super::lexer::{expect_punct, fail, peek, token, In, PResult, Tok};
use super::limits::MAX_EXPR_DEPTH;
use super::runtime_error::RuntimeError;
use super::signal_syntax::{button_name, plain_signal};

/// Where a computation finds the values it reads.
pub(crate) trait Env {
    /// A variable in scope.
    fn var(&self, name: &str) -> Option<f64>;
    /// `?S`: this instant's value, else the last one.
    fn value(&self, name: &str) -> Option<f64>;
    /// `pre(?S)`: the value at the end of the previous instant.
    fn pre_value(&self, name: &str) -> Option<f64>;
}

/// No variables, no signals: what the parser computes numbers written alone with (`2 × 0.4`).
pub(crate) struct NoEnv;

impl Env for NoEnv {
    fn var(&self, _: &str) -> Option<f64> {
        None
    }
    fn value(&self, _: &str) -> Option<f64> {
        None
    }
    fn pre_value(&self, _: &str) -> Option<f64> {
        None
    }
}

/// True when two numbers are equal up to a billionth of the larger (at least of 1): `0.1 + 0.2 = 0.3`.
pub(crate) fn same_number(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * 1f64.max(a.abs()).max(b.abs())
}

fn finite(value: f64, at: Span) -> Result<f64, RuntimeError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RuntimeError::TooLarge { at })
    }
}

/// Computes `e`.
pub(crate) fn eval(e: &Expr, env: &dyn Env) -> Result<f64, RuntimeError> {
    let at = e.span;
    match &e.kind {
        ExprKind::Number { value } => finite(*value, at),
        ExprKind::Var { name } => env
            .var(name)
            .ok_or_else(|| RuntimeError::UnknownVariable { name: name.clone(), at }),
        ExprKind::Value { name } => env.value(name).ok_or_else(|| RuntimeError::NoValue {
            signal: name.clone(),
            at,
        }),
        ExprKind::PreValue { name } => env.pre_value(name).ok_or_else(|| RuntimeError::NoValue {
            signal: name.clone(),
            at,
        }),
        ExprKind::Neg { operand } => Ok(-eval(operand, env)?),
        ExprKind::Binary { op, left, right } => {
            let (a, b) = (eval(left, env)?, eval(right, env)?);
            let value = match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div if b == 0.0 => return Err(RuntimeError::DivisionByZero { at }),
                BinOp::Div => a / b,
            };
            finite(value, at)
        }
        ExprKind::Call { function, args } => {
            let values = args.iter().map(|a| eval(a, env)).collect::<Result<Vec<_>, _>>()?;
            match function {
                Function::Sqrt => {
                    let x = values.first().copied().unwrap_or(0.0);
                    if x < 0.0 {
                        Err(RuntimeError::SquareRootOfNegative { at })
                    } else {
                        Ok(x.sqrt())
                    }
                }
                Function::Min => Ok(values.into_iter().fold(f64::INFINITY, f64::min)),
                Function::Max => Ok(values.into_iter().fold(f64::NEG_INFINITY, f64::max)),
            }
        }
    }
}

/// Decides a comparison (`pre(S)` is the caller's: it needs the previous instant's signals).
pub(crate) fn compare(op: CmpOp, a: f64, b: f64) -> bool {
    let same = same_number(a, b);
    match op {
        CmpOp::Eq => same,
        CmpOp::Ne => !same,
        CmpOp::Lt => a < b && !same,
        CmpOp::Le => a < b || same,
        CmpOp::Gt => a > b && !same,
        CmpOp::Ge => a > b || same,
    }
}

/// True when `e` reads nothing of the program (no variable, no signal): the parser may compute it.
pub(crate) fn is_constant(e: &Expr) -> bool {
    let mut constant = true;
    e.walk(&mut |e| {
        constant &= !matches!(
            e.kind,
            ExprKind::Var { .. } | ExprKind::Value { .. } | ExprKind::PreValue { .. }
        )
    });
    constant
}

/// A constant expression's value, or the parse error that names it.
pub(crate) fn constant_value(e: &Expr) -> PResult<f64> {
    match eval(e, &NoEnv) {
        Ok(v) => Ok(v),
        Err(error) => {
            let at = error.span().unwrap_or(e.span);
            let code = match error {
                RuntimeError::DivisionByZero { .. } => Code::DivisionByZero,
                RuntimeError::SquareRootOfNegative { .. } => Code::SquareRootOfNegative,
                _ => Code::NumberNotFinite,
            };
            fail(at.start.offset, at.end.offset, code)
        }
    }
}

/// An expression and how deep its tree is (bounded, so that nothing computing it runs out of stack).
type Deep = (Expr, usize);

fn node(i: &In<'_>, start: usize, kind: ExprKind, depth: usize) -> PResult<Deep> {
    let span = i.state.span(start, i.current_token_start());
    if depth > MAX_EXPR_DEPTH {
        return fail(
            span.start.offset,
            span.end.offset,
            Code::TooDeep { max: MAX_EXPR_DEPTH },
        );
    }
    Ok((Expr { kind, span }, depth))
}

/// A number expression.
pub(crate) fn expression(i: &mut In<'_>) -> PResult<Expr> {
    sum(i, 0).map(|(e, _)| e)
}

/// One level deeper in the grammar's recursion (a parenthesis, a sign, a function): refused past the limit
/// before it recurses, so that `((((…` cannot exhaust the stack.
fn deeper(i: &mut In<'_>, level: usize) -> PResult<usize> {
    if level >= MAX_EXPR_DEPTH {
        let t = peek(i)?;
        return fail(t.start, t.end, Code::TooDeep { max: MAX_EXPR_DEPTH });
    }
    Ok(level + 1)
}

fn sum(i: &mut In<'_>, level: usize) -> PResult<Deep> {
    let start = peek(i)?.start;
    let (mut left, mut depth) = term(i, level)?;
    loop {
        let t = peek(i)?;
        let (op, right) = match t.tok {
            Tok::Punct('+') => (BinOp::Add, None),
            Tok::Punct('-' | '−') => (BinOp::Sub, None),
            // `n-1`, `n +2`: the lexer reads a signed number; after an operand its sign is the operation.
            Tok::Number(text) if text.starts_with(['+', '-']) => {
                let op = if text.starts_with('+') { BinOp::Add } else { BinOp::Sub };
                token(i)?;
                let value = number_value(&text[1..], t.start, t.end)?;
                let atom = Expr {
                    kind: ExprKind::Number { value },
                    span: i.state.span(t.start + 1, t.end),
                };
                (op, Some((atom, 1)))
            }
            _ => return Ok((left, depth)),
        };
        let (right, right_depth) = match right {
            Some(first) => term_rest(i, level, t.start + 1, first)?,
            None => {
                token(i)?;
                term(i, level)?
            }
        };
        depth = depth.max(right_depth) + 1;
        let kind = ExprKind::Binary {
            op,
            left: Box::new(left),
            right: Box::new(right),
        };
        (left, depth) = node(i, start, kind, depth)?;
    }
}

fn term(i: &mut In<'_>, level: usize) -> PResult<Deep> {
    let start = peek(i)?.start;
    let first = unary(i, level)?;
    term_rest(i, level, start, first)
}

/// The `× b ÷ c …` after a term's first operand.
fn term_rest(i: &mut In<'_>, level: usize, start: usize, (mut left, mut depth): Deep) -> PResult<Deep> {
    loop {
        let op = match peek(i)?.tok {
            Tok::Punct('*' | '×') => BinOp::Mul,
            Tok::Punct('/' | '÷') => BinOp::Div,
            _ => return Ok((left, depth)),
        };
        token(i)?;
        let (right, right_depth) = unary(i, level)?;
        depth = depth.max(right_depth) + 1;
        let kind = ExprKind::Binary {
            op,
            left: Box::new(left),
            right: Box::new(right),
        };
        (left, depth) = node(i, start, kind, depth)?;
    }
}

fn unary(i: &mut In<'_>, level: usize) -> PResult<Deep> {
    let t = peek(i)?;
    match t.tok {
        Tok::Punct('-' | '−') => {
            token(i)?;
            let level = deeper(i, level)?;
            let (operand, depth) = unary(i, level)?;
            let kind = ExprKind::Neg {
                operand: Box::new(operand),
            };
            node(i, t.start, kind, depth + 1)
        }
        Tok::Punct('√') => {
            token(i)?;
            let level = deeper(i, level)?;
            let (operand, depth) = unary(i, level)?;
            let kind = ExprKind::Call {
                function: Function::Sqrt,
                args: vec![operand],
            };
            node(i, t.start, kind, depth + 1)
        }
        _ => atom(i, level),
    }
}

fn number_value(text: &str, start: usize, end: usize) -> PResult<f64> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => fail(start, end, Code::NumberNotFinite),
    }
}

/// The name after the `?` at `start`: the program's own signal (an input carries no value).
fn valued_name(i: &mut In<'_>, start: usize) -> PResult<String> {
    let t = token(i)?;
    let signal = match t.tok {
        Tok::Word(w) => match classify(w) {
            Word::Name => return Ok(w.to_string()),
            Word::Builtin(b) => Signal::Builtin(b),
            Word::Keyword(super::lang::Keyword::Button) => Signal::Button(button_name(i)?),
            _ => return t.unexpected(Expected::Name),
        },
        _ => return t.unexpected(Expected::Name),
    };
    fail(start, i.current_token_start(), Code::InputValue { signal })
}

fn function_of(word: &str) -> Option<Function> {
    Function::ALL.into_iter().find(|f| {
        [super::lang::Lang::En, super::lang::Lang::Fr]
            .iter()
            .any(|l| same_word(word, f.word(*l)))
    })
}

fn atom(i: &mut In<'_>, level: usize) -> PResult<Deep> {
    let t = token(i)?;
    match t.tok {
        Tok::Number(text) => {
            let value = number_value(text, t.start, t.end)?;
            node(i, t.start, ExprKind::Number { value }, 1)
        }
        Tok::Punct('(') => {
            let level = deeper(i, level)?;
            let (inner, depth) = sum(i, level)?;
            expect_punct(i, ')', Expected::CloseParen)?;
            // The parentheses make no node of their own: the expression inside, spanning them.
            node(i, t.start, inner.kind, depth)
        }
        Tok::Punct('?') => {
            let name = valued_name(i, t.start)?;
            node(i, t.start, ExprKind::Value { name }, 1)
        }
        Tok::Word(w) if peek(i)?.tok == Tok::Punct('(') => {
            if same_word(w, "pre") {
                token(i)?;
                let q = token(i)?;
                if q.tok != Tok::Punct('?') {
                    // `pre(S)` is a condition (S was present), not a number.
                    return q.unexpected(Expected::Expression);
                }
                let name = valued_name(i, q.start)?;
                expect_punct(i, ')', Expected::CloseParen)?;
                return node(i, t.start, ExprKind::PreValue { name }, 1);
            }
            let Some(function) = function_of(w) else {
                return fail(t.start, t.end, Code::UnknownFunction { name: w.to_string() });
            };
            token(i)?;
            let level = deeper(i, level)?;
            let mut args = Vec::new();
            let mut depth = 0;
            loop {
                let (arg, d) = sum(i, level)?;
                depth = depth.max(d);
                args.push(arg);
                let next = token(i)?;
                match next.tok {
                    Tok::Punct(',') if function != Function::Sqrt => {}
                    Tok::Punct(')') if function == Function::Sqrt || args.len() >= 2 => break,
                    Tok::Punct(')') => return next.unexpected(Expected::Comma),
                    _ if function == Function::Sqrt => return next.unexpected(Expected::CloseParen),
                    _ => return next.unexpected(Expected::Comma),
                }
            }
            node(i, t.start, ExprKind::Call { function, args }, depth + 1)
        }
        Tok::Word(w) if classify(w) == Word::Name => node(i, t.start, ExprKind::Var { name: w.to_string() }, 1),
        _ => t.unexpected(Expected::Expression),
    }
}

/// `<`, `<=`, `≤`, … (`<` and `=` must touch to make `<=`).
fn compare_op(i: &mut In<'_>) -> PResult<CmpOp> {
    let t = token(i)?;
    let touching = |i: &mut In<'_>| {
        if i.peek_token() == Some('=') {
            i.next_token();
            true
        } else {
            false
        }
    };
    let op = match t.tok {
        Tok::Punct('<') if touching(i) => CmpOp::Le,
        Tok::Punct('<') => CmpOp::Lt,
        Tok::Punct('>') if touching(i) => CmpOp::Ge,
        Tok::Punct('>') => CmpOp::Gt,
        Tok::Punct('=') => {
            touching(i);
            CmpOp::Eq
        }
        Tok::Punct('!') if touching(i) => CmpOp::Ne,
        Tok::Punct('≤') => CmpOp::Le,
        Tok::Punct('≥') => CmpOp::Ge,
        Tok::Punct('≠') => CmpOp::Ne,
        _ => return t.unexpected(Expected::Condition),
    };
    Ok(op)
}

/// What follows `if` (`si`, `present`): a signal alone (`Ok(Err(signal))`: a `present`), or a condition.
pub(crate) fn condition_or_signal(i: &mut In<'_>) -> PResult<Result<Cond, super::ast::SignalRef>> {
    let start = peek(i)?.start;
    // `pre(S)`, not `pre(?S) > 1`.
    let checkpoint = i.checkpoint();
    let first = token(i)?;
    if first.is_word(&["pre"]) && token(i)?.tok == Tok::Punct('(') && peek(i)?.tok != Tok::Punct('?') {
        let signal = plain_signal(i)?;
        expect_punct(i, ')', Expected::CloseParen)?;
        return Ok(Ok(Cond {
            kind: CondKind::Pre { signal },
            span: i.state.span(start, i.current_token_start()),
        }));
    }
    i.reset(&checkpoint);
    // A signal alone, then the block.
    if let Ok(signal) = plain_signal(i) {
        if peek(i)?.tok == Tok::Punct('{') {
            return Ok(Err(signal));
        }
    }
    i.reset(&checkpoint);
    // Neither a signal nor the start of a number: say that a condition was expected.
    let starts_number = match first.tok {
        Tok::Number(_) | Tok::Punct('(' | '?' | '-' | '−' | '√') => true,
        Tok::Word(w) => classify(w) == Word::Name,
        _ => false,
    };
    if !starts_number {
        return first.unexpected(Expected::Condition);
    }
    let left = expression(i)?;
    let op = compare_op(i)?;
    let right = expression(i)?;
    Ok(Ok(Cond {
        kind: CondKind::Compare { op, left, right },
        span: i.state.span(start, i.current_token_start()),
    }))
}
