//! Constructiveness: within one instant, a signal the program emits must not have its presence depend on
//! itself. The rule, simple and sound (it may refuse a program Esterel would accept, never the reverse):
//!
//! A test of an emitted signal S (`await`, `abort … when`, `suspend … when`, `every`, `present`,
//! `loop … each`) *controls* every `emit`
//! that could run in the same instant because of the test's outcome: the emits in the statement's own bodies
//! and handlers, and the emits in its continuation (what follows it in its block, what follows the enclosing
//! statements, the whole body of an enclosing `loop`/`repeat` that restarts, the code after a `par`). Each
//! controlled `emit T` is an edge S → T. A cycle S → … → S is refused at the first test of S, with the
//! signals it goes through: `abort { … emit S … } when S`, `loop { await S; emit S }`, or two branches each
//! waiting for the other's signal.
//!
//! Programs without such a cycle react deterministically: the machine finds each instant's signals by
//! iterating to the one fixed point, whatever order the `par` branches are evaluated in.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use crate::reactive::ast::{walk, Signal, SignalRef, Span, Stmt, StmtKind};
use crate::reactive::diagnostic::{Code, Diagnostic};

use super::signals::emitted;

#[derive(Default)]
struct Graph {
    edges: BTreeMap<String, BTreeSet<String>>,
    /// Test sites in source order.
    tests: Vec<(String, Span)>,
}

impl Graph {
    fn test(&mut self, signal: &SignalRef, controlled: BTreeSet<String>) {
        let Signal::Emitted(name) = &signal.signal else {
            return; // inputs are known when the instant starts
        };
        self.tests.push((name.clone(), signal.span));
        self.edges.entry(name.clone()).or_default().extend(controlled);
    }

    /// The shortest path S → … → S, without S at its start.
    fn cycle(&self, from: &str) -> Option<Vec<String>> {
        let mut parent: BTreeMap<&str, &str> = BTreeMap::new();
        let mut queue = VecDeque::from([from]);
        while let Some(node) = queue.pop_front() {
            for next in self.edges.get(node).into_iter().flatten() {
                if next == from {
                    let mut path = vec![from.to_string()];
                    let mut at = node;
                    while at != from {
                        path.push(at.to_string());
                        at = parent.get(at).copied().unwrap_or(from);
                    }
                    path.reverse(); // [first after S, …, S]
                    return Some(path);
                }
                if !parent.contains_key(next.as_str()) && next != from {
                    parent.insert(next, node);
                    queue.push_back(next);
                }
            }
        }
        None
    }
}

fn union(a: &BTreeSet<String>, b: BTreeSet<String>) -> BTreeSet<String> {
    let mut all = a.clone();
    all.extend(b);
    all
}

/// `after` holds the emits that may run in the same instant once this block ends.
fn visit(body: &[Stmt], after: &BTreeSet<String>, graph: &mut Graph) {
    // What may follow each statement, built from the end so a long block costs one pass.
    let mut follows = Vec::with_capacity(body.len());
    let mut rest = after.clone();
    for stmt in body.iter().rev() {
        follows.push(rest.clone());
        rest.extend(emitted(std::slice::from_ref(stmt)));
    }
    for (stmt, rest) in body.iter().zip(follows.iter().rev()) {
        visit_stmt(stmt, rest, graph);
    }
}

fn visit_stmt(stmt: &Stmt, after: &BTreeSet<String>, graph: &mut Graph) {
    let none = BTreeSet::new();
    match &stmt.kind {
        StmtKind::Motion { .. }
        | StmtKind::Wait { .. }
        | StmtKind::Emit { .. }
        | StmtKind::Pause
        | StmtKind::Halt
        | StmtKind::Sustain { .. }
        | StmtKind::Exit { .. }
        | StmtKind::EmitValue { .. }
        | StmtKind::Var { .. }
        | StmtKind::Assign { .. }
        | StmtKind::ComputedMove { .. } => {}
        // A local signal is counted with the program's names of the same spelling (which may only refuse more).
        StmtKind::Trap { body, .. } | StmtKind::Signal { body, .. } => visit(body, after, graph),
        // `if` tests values and `pre`, not a signal of this instant.
        StmtKind::If { then, otherwise, .. } => {
            visit(then, after, graph);
            visit(otherwise.as_deref().unwrap_or_default(), after, graph);
        }
        StmtKind::Block { body } => visit(body, after, graph),
        StmtKind::Repeat { body, .. } | StmtKind::Loop { body } => {
            // The body restarts in the instant it ends.
            visit(body, &union(after, emitted(body)), graph);
        }
        StmtKind::Par { branches } => {
            for branch in branches {
                visit(branch, after, graph);
            }
        }
        StmtKind::Await { signal, within } => {
            let handler = within.as_ref().and_then(|w| w.handler.as_deref()).unwrap_or_default();
            graph.test(signal, union(after, emitted(handler)));
            visit(handler, after, graph);
        }
        StmtKind::Abort {
            body, signal, handler, ..
        } => {
            let handler = handler.as_deref().unwrap_or_default();
            graph.test(signal, union(&union(after, emitted(body)), emitted(handler)));
            visit(body, after, graph);
            visit(handler, after, graph);
        }
        StmtKind::Suspend { body, signal } => {
            graph.test(signal, union(after, emitted(body)));
            visit(body, after, graph);
        }
        StmtKind::Every { signal, body } | StmtKind::LoopEach { body, signal } => {
            // They never end by themselves: when the body ends, they wait for the next S. An `exit` in the
            // body leaves them, on to what follows the trap (in `after`).
            let after = if has_exit(body) { after } else { &none };
            graph.test(signal, union(after, emitted(body)));
            visit(body, after, graph);
        }
        StmtKind::Present {
            signal,
            then,
            otherwise,
        } => {
            let otherwise = otherwise.as_deref().unwrap_or_default();
            graph.test(signal, union(&union(after, emitted(then)), emitted(otherwise)));
            visit(then, after, graph);
            visit(otherwise, after, graph);
        }
    }
}

fn has_exit(body: &[Stmt]) -> bool {
    let mut found = false;
    walk(body, &mut |stmt| found |= matches!(stmt.kind, StmtKind::Exit { .. }));
    found
}

/// One error per causality cycle, at the first test of the first signal on it.
pub(crate) fn check(program: &[Stmt], out: &mut Vec<Diagnostic>) {
    let mut graph = Graph::default();
    visit(program, &BTreeSet::new(), &mut graph);
    let mut reported = BTreeSet::new();
    for (name, span) in &graph.tests {
        if reported.contains(name) {
            continue;
        }
        if let Some(through) = graph.cycle(name) {
            reported.extend(through.iter().cloned());
            out.push(Diagnostic::error(
                *span,
                Code::CausalityCycle {
                    signal: name.clone(),
                    through,
                },
            ));
        }
    }
}
