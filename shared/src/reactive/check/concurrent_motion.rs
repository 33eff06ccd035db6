//! One robot moves one way at a time: two `par` branches that both hold a motion could both be moving in
//! one instant. The rule is kept simple and sound: a `par` may have motions in one branch only (a motion
//! started after another branch's motion ended, through a signal, is refused too).

use crate::reactive::ast::{walk, Span, Stmt, StmtKind};
use crate::reactive::diagnostic::{Code, Diagnostic};

fn first_motion(body: &[Stmt]) -> Option<Span> {
    let mut found = None;
    walk(body, &mut |stmt| {
        if found.is_none() && stmt.is_motion() {
            found = Some(stmt.span);
        }
    });
    found
}

/// For every `par`, an error at the first motion of each branch after the first branch that moves, naming
/// that one's line:column.
pub(crate) fn check(program: &[Stmt], out: &mut Vec<Diagnostic>) {
    walk(program, &mut |stmt| {
        let StmtKind::Par { branches } = &stmt.kind else {
            return;
        };
        let motions: Vec<Span> = branches.iter().filter_map(|b| first_motion(b)).collect();
        if let Some((first, others)) = motions.split_first() {
            for other in others {
                out.push(Diagnostic::error(
                    *other,
                    Code::ConcurrentMotions { other: first.start },
                ));
            }
        }
    });
}
