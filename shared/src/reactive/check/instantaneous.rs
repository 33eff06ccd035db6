//! Instantaneous loops: a `loop` or `repeat` whose body can end in the instant it starts would restart at
//! once, again and again, and the instant would never end. Refused at compile time.

use crate::reactive::ast::{Stmt, StmtKind};
use crate::reactive::diagnostic::{Code, Diagnostic, LoopKind};

/// True when `body` may end in the instant it starts (Berry's "surface" may terminate).
///
/// Motions and `wait` always take at least one instant (a motion ends only when the host reports it arrived,
/// which it can only do in a later instant); `await S` and `every` look at their signal from the next
/// instant on, unless `immediate`.
pub(crate) fn can_end_at_once(body: &[Stmt]) -> bool {
    body.iter().all(stmt_can_end_at_once)
}

fn stmt_can_end_at_once(stmt: &Stmt) -> bool {
    match &stmt.kind {
        StmtKind::Motion { .. } | StmtKind::Wait { .. } | StmtKind::Loop { .. } | StmtKind::Every { .. } => false,
        StmtKind::Emit { .. } => true,
        StmtKind::Block { body } | StmtKind::Suspend { body, .. } => can_end_at_once(body),
        StmtKind::Repeat { count, body } => *count == 0 || can_end_at_once(body),
        StmtKind::Par { branches } => branches.iter().all(|b| can_end_at_once(b)),
        StmtKind::Await { signal, .. } => signal.immediate,
        StmtKind::Abort { body, signal, handler } => {
            can_end_at_once(body) || signal.immediate && handler.as_deref().is_none_or(can_end_at_once)
        }
    }
}

/// One error per `loop` or `repeat` whose body can end at once, at the statement.
pub(crate) fn check(program: &[Stmt], out: &mut Vec<Diagnostic>) {
    crate::reactive::ast::walk(program, &mut |stmt| {
        let kind = match &stmt.kind {
            StmtKind::Loop { body } if can_end_at_once(body) => LoopKind::Loop,
            StmtKind::Repeat { count, body } if *count > 0 && can_end_at_once(body) => LoopKind::Repeat,
            _ => return,
        };
        out.push(Diagnostic::error(stmt.span, Code::InstantaneousLoop { kind }));
    });
}
