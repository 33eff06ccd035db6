//! Variables and values, before the program runs:
//!
//! - every variable is used or changed where a `var` of its name is in scope (after it, in its block or a
//!   block inside it), else `unknown_variable`;
//! - no variable declared outside a `par` is changed in one of its branches and used in another
//!   (`shared_variable`): which branch reacts first would show in the result, and the same inputs must give the
//!   same trace whatever the order of the branches. Branches share values through signals (`emit S(v)`, `?S`);
//! - a signal test (`if n { }`, `await n`) of a name that is a variable in scope, and that nothing emits, is
//!   `variable_not_signal`: a condition compares a value (`if n > 0`);
//! - `?S`, `pre(?S)` and `pre(S)` of a name nothing emits are warned about as a test of it is
//!   (`never_emitted`).

use std::collections::BTreeSet;

use crate::reactive::ast::{CondKind, ExprKind, Signal, Span, Stmt, StmtKind};
use crate::reactive::diagnostic::{Code, Diagnostic};

use super::signals::emitted;

/// A use of a variable: which declaration, whether it changes it, where.
struct Access {
    decl: usize,
    write: bool,
    at: Span,
}

struct Scopes<'a> {
    /// One frame per statement list around, each with its declarations so far (name, declaration).
    frames: Vec<Vec<(&'a str, usize)>>,
    /// Every declaration's name, by number.
    names: Vec<&'a str>,
    emitted: BTreeSet<String>,
}

impl<'a> Scopes<'a> {
    fn resolve(&self, name: &str) -> Option<usize> {
        self.frames
            .iter()
            .rev()
            .flat_map(|f| f.iter().rev())
            .find(|(n, _)| *n == name)
            .map(|(_, decl)| *decl)
    }
}

fn body<'a>(stmts: &'a [Stmt], scopes: &mut Scopes<'a>, out: &mut Vec<Diagnostic>) -> Vec<Access> {
    scopes.frames.push(Vec::new());
    let mut accesses = Vec::new();
    for stmt in stmts {
        accesses.extend(statement(stmt, scopes, out));
    }
    scopes.frames.pop();
    accesses
}

fn statement<'a>(stmt: &'a Stmt, scopes: &mut Scopes<'a>, out: &mut Vec<Diagnostic>) -> Vec<Access> {
    let mut accesses = Vec::new();
    // What the statement computes is read before a `var` declares its name.
    for e in stmt.exprs() {
        e.walk(&mut |e| match &e.kind {
            ExprKind::Var { name } => match scopes.resolve(name) {
                Some(decl) => accesses.push(Access {
                    decl,
                    write: false,
                    at: e.span,
                }),
                None => out.push(Diagnostic::error(e.span, Code::UnknownVariable { name: name.clone() })),
            },
            ExprKind::Value { name } | ExprKind::PreValue { name } if !scopes.emitted.contains(name) => {
                out.push(Diagnostic::warning(e.span, Code::NeverEmitted { name: name.clone() }))
            }
            _ => {}
        });
    }
    if let StmtKind::If { cond, .. } = &stmt.kind {
        if let CondKind::Pre { signal } = &cond.kind {
            if let Signal::Emitted(name) = &signal.signal {
                if !scopes.emitted.contains(name) {
                    out.push(Diagnostic::warning(
                        signal.span,
                        Code::NeverEmitted { name: name.clone() },
                    ));
                }
            }
        }
    }
    if let Some(Signal::Emitted(name)) = stmt.tested().map(|t| &t.signal) {
        if !scopes.emitted.contains(name) && scopes.resolve(name).is_some() {
            let at = stmt.tested().map_or(stmt.span, |t| t.span);
            out.push(Diagnostic::error(at, Code::VariableNotSignal { name: name.clone() }));
        }
    }
    match &stmt.kind {
        StmtKind::Var { name, .. } => {
            let decl = scopes.names.len();
            scopes.names.push(name);
            if let Some(frame) = scopes.frames.last_mut() {
                frame.push((name, decl));
            }
        }
        StmtKind::Assign { name, .. } => match scopes.resolve(name) {
            Some(decl) => accesses.push(Access {
                decl,
                write: true,
                at: stmt.span,
            }),
            None => out.push(Diagnostic::error(
                stmt.span,
                Code::UnknownVariable { name: name.clone() },
            )),
        },
        StmtKind::Par { branches } => {
            let outer = scopes.names.len();
            let per_branch: Vec<Vec<Access>> = branches.iter().map(|b| body(b, scopes, out)).collect();
            let mut reported = BTreeSet::new();
            for (j, later) in per_branch.iter().enumerate() {
                for a in later.iter().filter(|a| a.decl < outer) {
                    let other = per_branch[..j]
                        .iter()
                        .flatten()
                        .find(|b| b.decl == a.decl && (a.write || b.write));
                    if let Some(b) = other {
                        if reported.insert(a.decl) {
                            out.push(Diagnostic::error(
                                a.at,
                                Code::SharedVariable {
                                    name: scopes.names[a.decl].to_string(),
                                    other: b.at.start,
                                },
                            ));
                        }
                    }
                }
            }
            accesses.extend(per_branch.into_iter().flatten());
        }
        _ => {
            for child in stmt.children() {
                accesses.extend(body(child, scopes, out));
            }
        }
    }
    accesses
}

/// The errors and warnings above, for the whole program.
pub(crate) fn check(program: &[Stmt], out: &mut Vec<Diagnostic>) {
    let mut scopes = Scopes {
        frames: Vec::new(),
        names: Vec::new(),
        emitted: emitted(program),
    };
    body(program, &mut scopes, out);
}
