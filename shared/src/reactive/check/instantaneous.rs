//! Instantaneous loops: a `loop` or `repeat` whose body can end in the instant it starts would restart at
//! once, again and again, and the instant would never end. Refused at compile time.

use std::collections::BTreeSet;

use crate::reactive::ast::{Stmt, StmtKind};
use crate::reactive::diagnostic::{Code, Diagnostic, LoopKind};

/// What a statement may do in the instant it starts (Berry's "surface"): end there (`terminate`), and which
/// traps it may leave there (`exit T` is instantaneous, but leaving a loop by an exit does not restart it).
#[derive(Debug, Default)]
struct Surface {
    terminate: bool,
    exits: BTreeSet<String>,
}

impl Surface {
    fn ends() -> Self {
        Surface {
            terminate: true,
            exits: BTreeSet::new(),
        }
    }

    fn or(mut self, other: Surface) -> Self {
        self.terminate |= other.terminate;
        self.exits.extend(other.exits);
        self
    }
}

/// True when `body` may end in the instant it starts.
///
/// Motions and `wait` always take at least one instant (a motion ends only when the host reports it arrived,
/// which it can only do in a later instant); `await S` and `every` look at their signal from the next
/// instant on, unless `immediate`; `pause`, `halt` and `sustain` never end at once; `present` may; a `trap`
/// may, when its body may leave it at once.
pub(crate) fn can_end_at_once(body: &[Stmt]) -> bool {
    seq(body).terminate
}

fn seq(body: &[Stmt]) -> Surface {
    let mut out = Surface::ends();
    for stmt in body {
        let s = surface(stmt);
        out.exits.extend(s.exits);
        if !s.terminate {
            out.terminate = false;
            break;
        }
    }
    out
}

fn never(exits: BTreeSet<String>) -> Surface {
    Surface {
        terminate: false,
        exits,
    }
}

fn surface(stmt: &Stmt) -> Surface {
    match &stmt.kind {
        StmtKind::Motion { .. }
        | StmtKind::ComputedMove { .. }
        | StmtKind::Wait { .. }
        | StmtKind::Pause
        | StmtKind::Halt
        | StmtKind::Sustain { .. } => Surface::default(),
        StmtKind::Emit { .. } | StmtKind::EmitValue { .. } | StmtKind::Var { .. } | StmtKind::Assign { .. } => {
            Surface::ends()
        }
        StmtKind::Signal { body, .. } => seq(body),
        StmtKind::If { then, otherwise, .. } => seq(then).or(otherwise.as_deref().map_or_else(Surface::ends, seq)),
        StmtKind::Loop { body } | StmtKind::LoopEach { body, .. } => never(seq(body).exits),
        StmtKind::Every { signal, body } => never(if signal.immediate {
            seq(body).exits
        } else {
            BTreeSet::new()
        }),
        StmtKind::Block { body } | StmtKind::Suspend { body, .. } => seq(body),
        StmtKind::Repeat { count, body } => {
            let s = seq(body);
            Surface {
                terminate: *count == 0 || s.terminate,
                exits: s.exits,
            }
        }
        StmtKind::Par { branches } => {
            let all: Vec<Surface> = branches.iter().map(|b| seq(b)).collect();
            Surface {
                terminate: all.iter().all(|s| s.terminate),
                exits: all.into_iter().flat_map(|s| s.exits).collect(),
            }
        }
        StmtKind::Await { signal, .. } => Surface {
            terminate: signal.immediate,
            exits: BTreeSet::new(),
        },
        StmtKind::Abort {
            body, signal, handler, ..
        } => {
            let s = seq(body);
            if signal.immediate {
                s.or(handler.as_deref().map_or_else(Surface::ends, seq))
            } else {
                s
            }
        }
        StmtKind::Present { then, otherwise, .. } => seq(then).or(otherwise.as_deref().map_or_else(Surface::ends, seq)),
        StmtKind::Trap { name, body } => {
            let mut s = seq(body);
            if s.exits.remove(name) {
                s.terminate = true;
            }
            s
        }
        StmtKind::Exit { name } => never(BTreeSet::from([name.clone()])),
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
