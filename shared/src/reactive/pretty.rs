//! A program written back as source, in either keyword set: what a "show in French" button needs, and the
//! other half of the round-trip property (parsing what is printed gives the same program).

use std::fmt::{self, Write};

use super::ast::{BinOp, Cond, CondKind, Count, Expr, ExprKind, Function, Motion, Program, SignalRef, Stmt, StmtKind};
use super::lang::{Keyword, Lang};
use crate::point::coil_name;

/// `program` as source in `lang`, indented by two spaces a level. Numbers are printed so that they read
/// back exactly; comments are not kept (the tree has none).
pub fn pretty(program: &Program, lang: Lang) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = program
        .body
        .iter()
        .try_for_each(|stmt| statement(&mut out, stmt, 0, lang));
    out
}

fn indent(out: &mut String, level: usize) {
    out.extend(std::iter::repeat_n("  ", level));
}

fn block(out: &mut String, body: &[Stmt], level: usize, lang: Lang) -> fmt::Result {
    out.push_str("{\n");
    for stmt in body {
        statement(out, stmt, level + 1, lang)?;
    }
    indent(out, level);
    out.push('}');
    Ok(())
}

fn signal(sig: &SignalRef, lang: Lang) -> String {
    let written = sig.signal.written(lang);
    match sig.count {
        Some(Count::Seconds(seconds)) => return format!("{seconds} s"),
        Some(Count::Times(n)) => return format!("{n} {written}"),
        None => {}
    }
    if sig.immediate {
        format!("{} {written}", Keyword::Immediate.word(lang))
    } else {
        written
    }
}

/// How tightly an expression binds: a sum 1, a product 2, a sign 3, the rest 4.
fn precedence(e: &Expr) -> u8 {
    match &e.kind {
        ExprKind::Binary {
            op: BinOp::Add | BinOp::Sub,
            ..
        } => 1,
        ExprKind::Binary { .. } => 2,
        ExprKind::Neg { .. } => 3,
        _ => 4,
    }
}

/// `e` as source, in parentheses if it binds less tightly than `at_least`. Every tree prints so that it parses
/// back to itself: `a - (b - c)` keeps its parentheses, `-(2)` is the sign of 2 (`-2` is the number).
pub(crate) fn expr(e: &Expr, at_least: u8, lang: Lang) -> String {
    let text = match &e.kind {
        ExprKind::Number { value } => format!("{value}"),
        ExprKind::Var { name } => name.clone(),
        ExprKind::Value { name } => format!("?{name}"),
        ExprKind::PreValue { name } => format!("pre(?{name})"),
        ExprKind::Neg { operand } => match operand.kind {
            ExprKind::Number { .. } => format!("-({})", expr(operand, 0, lang)),
            _ => format!("-{}", expr(operand, 3, lang)),
        },
        ExprKind::Binary { op, left, right } => {
            let p = precedence(e);
            let sign = match op {
                BinOp::Add => "+",
                BinOp::Sub => "-",
                BinOp::Mul => "*",
                BinOp::Div => "/",
            };
            format!("{} {sign} {}", expr(left, p, lang), expr(right, p + 1, lang))
        }
        ExprKind::Call { function, args } => {
            let args: Vec<String> = args.iter().map(|a| expr(a, 0, lang)).collect();
            let name = match function {
                Function::Sqrt | Function::Min | Function::Max => function.word(lang),
            };
            format!("{name}({})", args.join(", "))
        }
    };
    if precedence(e) < at_least {
        format!("({text})")
    } else {
        text
    }
}

fn condition(cond: &Cond, lang: Lang) -> String {
    match &cond.kind {
        CondKind::Compare { op, left, right } => {
            format!("{} {} {}", expr(left, 0, lang), op.sign(), expr(right, 0, lang))
        }
        CondKind::Pre { signal: s } => format!("pre({})", signal(s, lang)),
    }
}

fn statement(out: &mut String, stmt: &Stmt, level: usize, lang: Lang) -> fmt::Result {
    let w = |k: Keyword| k.word(lang);
    indent(out, level);
    match &stmt.kind {
        StmtKind::Motion { motion } => match motion {
            Motion::MoveTo { target: [x, y, z] } => write!(out, "{} ({x}, {y}, {z})", w(Keyword::MoveTo)),
            Motion::MoveBy { delta: [x, y, z] } => write!(out, "{} ({x}, {y}, {z})", w(Keyword::MoveBy)),
            Motion::Go { name } => write!(out, "{} \"{name}\"", w(Keyword::Go)),
            Motion::Coil { coil, turns } => {
                let way = if *turns < 0.0 { Keyword::Unwind } else { Keyword::Wind };
                write!(
                    out,
                    "{} {} {} {}",
                    w(Keyword::Coil),
                    coil_name(*coil),
                    w(way),
                    turns.abs()
                )
            }
        },
        StmtKind::Wait { seconds } => write!(out, "{} {seconds} s", w(Keyword::Wait)),
        StmtKind::Emit { name } => write!(out, "{} {name}", w(Keyword::Emit)),
        StmtKind::Block { body } => block(out, body, level, lang),
        StmtKind::Repeat { count, body } => {
            write!(out, "{} {count} ", w(Keyword::Repeat))?;
            block(out, body, level, lang)
        }
        StmtKind::Loop { body } => {
            write!(out, "{} ", w(Keyword::Loop))?;
            block(out, body, level, lang)
        }
        StmtKind::Par { branches } => {
            write!(out, "{} ", w(Keyword::Par))?;
            for (k, branch) in branches.iter().enumerate() {
                if k > 0 {
                    write!(out, " {} ", w(Keyword::And))?;
                }
                block(out, branch, level, lang)?;
            }
            Ok(())
        }
        StmtKind::Await { signal: s, within } => {
            write!(out, "{} {}", w(Keyword::Await), signal(s, lang))?;
            if let Some(within) = within {
                write!(out, " {} {} s", w(Keyword::Within), within.seconds)?;
                if let Some(handler) = &within.handler {
                    write!(out, " {} ", w(Keyword::Else))?;
                    block(out, handler, level, lang)?;
                }
            }
            Ok(())
        }
        StmtKind::Abort {
            body,
            signal: s,
            handler,
            weak,
        } => {
            if *weak {
                write!(out, "{} ", w(Keyword::Weak))?;
            }
            write!(out, "{} ", w(Keyword::Abort))?;
            block(out, body, level, lang)?;
            write!(out, " {} {}", w(Keyword::When), signal(s, lang))?;
            if let Some(handler) = handler {
                write!(out, " {} ", w(Keyword::Then))?;
                block(out, handler, level, lang)?;
            }
            Ok(())
        }
        StmtKind::Suspend { body, signal: s } => {
            write!(out, "{} ", w(Keyword::Suspend))?;
            block(out, body, level, lang)?;
            write!(out, " {} {}", w(Keyword::When), signal(s, lang))
        }
        StmtKind::Every { signal: s, body } => {
            write!(out, "{} {} ", w(Keyword::Every), signal(s, lang))?;
            block(out, body, level, lang)
        }
        StmtKind::Present {
            signal: s,
            then,
            otherwise,
        } => {
            write!(out, "{} {} ", w(Keyword::Present), signal(s, lang))?;
            block(out, then, level, lang)?;
            if let Some(otherwise) = otherwise {
                write!(out, " {} ", w(Keyword::Else))?;
                block(out, otherwise, level, lang)?;
            }
            Ok(())
        }
        StmtKind::Pause => out.write_str(w(Keyword::Pause)),
        StmtKind::Halt => out.write_str(w(Keyword::Halt)),
        StmtKind::Sustain { name } => write!(out, "{} {name}", w(Keyword::Sustain)),
        StmtKind::LoopEach { body, signal: s } => {
            write!(out, "{} ", w(Keyword::Loop))?;
            block(out, body, level, lang)?;
            write!(out, " {} {}", w(Keyword::Each), signal(s, lang))
        }
        StmtKind::Trap { name, body } => {
            write!(out, "{} {name} ", w(Keyword::Trap))?;
            block(out, body, level, lang)
        }
        StmtKind::Exit { name } => write!(out, "{} {name}", w(Keyword::Exit)),
        StmtKind::Signal { name, body } => {
            write!(out, "{} {name} ", w(Keyword::Signal))?;
            block(out, body, level, lang)
        }
        StmtKind::EmitValue { name, value } => write!(out, "{} {name}({})", w(Keyword::Emit), expr(value, 0, lang)),
        StmtKind::Var { name, value } => write!(out, "{} {name} = {}", w(Keyword::Var), expr(value, 0, lang)),
        StmtKind::Assign { name, value } => write!(out, "{name} = {}", expr(value, 0, lang)),
        StmtKind::If { cond, then, otherwise } => {
            write!(out, "{} {} ", w(Keyword::If), condition(cond, lang))?;
            block(out, then, level, lang)?;
            if let Some(otherwise) = otherwise {
                write!(out, " {} ", w(Keyword::Else))?;
                block(out, otherwise, level, lang)?;
            }
            Ok(())
        }
        StmtKind::ComputedMove { relative, point } => {
            let keyword = if *relative { Keyword::MoveBy } else { Keyword::MoveTo };
            let [x, y, z] = point.each_ref().map(|e| expr(e, 0, lang));
            write!(out, "{} ({x}, {y}, {z})", w(keyword))
        }
    }?;
    out.push('\n');
    Ok(())
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::reactive::arbitrary::program;
    use crate::reactive::parser::parse;

    fn tree(program: &Program) -> serde_json::Value {
        fn strip(value: &mut serde_json::Value) {
            match value {
                serde_json::Value::Object(map) => {
                    map.remove("span");
                    map.values_mut().for_each(strip);
                }
                serde_json::Value::Array(items) => items.iter_mut().for_each(strip),
                _ => {}
            }
        }
        let mut json = serde_json::to_value(program).expect("json");
        strip(&mut json);
        json
    }

    proptest! {
        #[test]
        fn what_is_printed_parses_back_to_the_same_program(p in program()) {
            for lang in [Lang::En, Lang::Fr] {
                let source = pretty(&p, lang);
                let back = parse(&source).map_err(|e| TestCaseError::fail(format!("{e}\n{source}")))?;
                prop_assert_eq!(tree(&back), tree(&p), "{}", source);
            }
        }
    }

    #[test]
    fn a_program_reads_the_same_in_the_other_language() {
        let fr = "interrompre {\n  boucle { aller à (1, 1, 1); attendre 2 s }\n} quand bouton rouge puis {\n  aller \"maison\"\n}\n";
        let en = pretty(&parse(fr).expect("valid"), Lang::En);
        assert_eq!(en, "abort {\n  loop {\n    move to (1, 1, 1)\n    wait 2 s\n  }\n} when button rouge then {\n  go \"maison\"\n}\n");
    }
}
