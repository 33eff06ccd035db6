//! A quick sufficient condition, tried before the exploration: if no test of a signal can even *textually*
//! lead to an emit of the same signal in one instant, no instant of any state can leave a signal unsettled, and
//! the program is constructive without exploring anything. This is the checker's former rule (sound, and
//! cheap: one pass over the text), kept as a shortcut; what it cannot clear, the exploration settles.
//!
//! A test of an emitted signal S (`await`, `abort … when`, `suspend … when`, `every`, `present`,
//! `loop … each`) *controls* every `emit` that could run in the same instant because of the test's outcome:
//! the emits in the statement's own bodies and handlers, and the emits in its continuation (what follows it in
//! its block, what follows the enclosing statements, the whole body of an enclosing `loop`/`repeat` that
//! restarts, the code after a `par`). Each controlled `emit T` is an edge S → T. Without a cycle S → … → S,
//! every instant settles by following the edges (a property test checks that the exploration agrees).

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use crate::reactive::ast::{walk, ExprKind, Signal, SignalRef, Span, Stmt, StmtKind};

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

    /// The reads of `?T` in the statement's own expressions: each waits for T's emits, as a test of T does,
    /// and what the statement and the rest do depends on it.
    fn reads(&mut self, stmt: &Stmt, controlled: BTreeSet<String>) {
        for e in stmt.exprs() {
            e.walk(&mut |e| {
                if let ExprKind::Value { name } = &e.kind {
                    self.tests.push((name.clone(), e.span));
                    self.edges
                        .entry(name.clone())
                        .or_default()
                        .extend(controlled.iter().cloned());
                }
            });
        }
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

/// Every name `body` emits.
fn emitted(body: &[Stmt]) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    walk(body, &mut |stmt| {
        if let Some(name) = stmt.emits() {
            names.insert(name.to_string());
        }
    });
    names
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
    let own = match &stmt.kind {
        StmtKind::If { then, otherwise, .. } => {
            union(&emitted(then), emitted(otherwise.as_deref().unwrap_or_default()))
        }
        _ => emitted(std::slice::from_ref(stmt)),
    };
    graph.reads(stmt, union(after, own));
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
            body,
            signal,
            handler,
            weak,
        } => {
            let handler = handler.as_deref().unwrap_or_default();
            graph.test(signal, union(&union(after, emitted(body)), emitted(handler)));
            // A weak abort's handler runs only if the body is still paused when it reacted in the killing
            // instant: the body's tests decide it too (the former rule missed this: `weak abort { await c } when
            // button go then { emit c }` is not constructive).
            if *weak {
                visit(body, &union(after, emitted(handler)), graph);
            } else {
                visit(body, after, graph);
            }
            visit(handler, after, graph);
        }
        StmtKind::Suspend { body, signal } => {
            graph.test(signal, union(after, emitted(body)));
            visit(body, after, graph);
        }
        StmtKind::Every { signal, body } | StmtKind::LoopEach { body, signal } => {
            // They never end by themselves, but how they complete the instant (pausing, or the body's exit) is
            // not known before S is: a `par` around them, another branch of which exits, completes only once
            // they are known (Berry's Must). So their test controls what follows too (the former rule said it
            // did not unless their body had an exit, and cleared `trap t { par { loop { } each s } and { pause;
            // exit t } }` followed by `sustain s`).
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

/// The first test of each signal on a textual cycle, in source order (empty: constructive, no need to
/// explore), with the signals of the cycles.
pub(super) fn cyclic_tests(program: &[Stmt]) -> Vec<(String, Span)> {
    let mut graph = Graph::default();
    visit(program, &BTreeSet::new(), &mut graph);
    let mut found: Vec<(String, Span)> = Vec::new();
    for (name, span) in &graph.tests {
        if found.iter().any(|(n, _)| n == name) {
            continue;
        }
        if graph.cycle(name).is_some() {
            found.push((name.clone(), *span));
        }
    }
    found
}
