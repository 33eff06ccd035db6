//! `exit T` must be inside a `trap T { … }`: an error at each exit that has no trap of its name around it.

use crate::reactive::ast::{Stmt, StmtKind};
use crate::reactive::diagnostic::{Code, Diagnostic};

fn visit<'a>(body: &'a [Stmt], scope: &mut Vec<&'a str>, out: &mut Vec<Diagnostic>) {
    for stmt in body {
        match &stmt.kind {
            StmtKind::Exit { name } if !scope.contains(&name.as_str()) => {
                out.push(Diagnostic::error(stmt.span, Code::UnknownTrap { name: name.clone() }))
            }
            StmtKind::Trap { name, body } => {
                scope.push(name);
                visit(body, scope, out);
                scope.pop();
            }
            _ => {
                for child in stmt.children() {
                    visit(child, scope, out);
                }
            }
        }
    }
}

/// One error per `exit` without its trap.
pub(crate) fn check(program: &[Stmt], out: &mut Vec<Diagnostic>) {
    visit(program, &mut Vec::new(), out);
}
