//! Values in the instant: a signal's value must not depend on itself.
//!
//! The machine settles an instant's values as it settles its signals, by iterating (`?S` reads the value of the
//! instant, emitted before or after the read). Values never decide a signal's presence but through an `if`
//! (whose reads the must/can analysis makes wait for the emits of the signals read, `eval.rs`), so what is
//! left to check is that the values themselves settle: the graph of *which value is computed from which* has
//! no cycle through a signal. Nodes: the program's signals and variables, by spelling (a local signal shares
//! its node with the program's signal of that spelling: this can only refuse more). Edges: `emit S(e)` from
//! every `?T` and variable read in `e` to S; `var x = e` and `x = e` from them to x; an `if`'s condition from
//! its reads to every value its branches give. `pre(?S)` reads the previous instant: no edge. A variable's own
//! cycle (`n = n + 1`) is sequential, not a fixpoint, and is fine; a cycle through a signal is refused.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use crate::reactive::ast::{walk, Expr, ExprKind, Span, Stmt, StmtKind};
use crate::reactive::diagnostic::{Code, Diagnostic};

#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Node {
    Signal(String),
    Var(String),
}

fn sources(e: &Expr) -> Vec<(Node, Span)> {
    let mut out = Vec::new();
    e.walk(&mut |e| match &e.kind {
        ExprKind::Value { name } => out.push((Node::Signal(name.clone()), e.span)),
        ExprKind::Var { name } => out.push((Node::Var(name.clone()), e.span)),
        _ => {}
    });
    out
}

/// The values a statement list gives (valued emits, variables set).
fn given(body: &[Stmt]) -> Vec<Node> {
    let mut out = Vec::new();
    walk(body, &mut |s| match &s.kind {
        StmtKind::EmitValue { name, .. } => out.push(Node::Signal(name.clone())),
        StmtKind::Var { name, .. } | StmtKind::Assign { name, .. } => out.push(Node::Var(name.clone())),
        _ => {}
    });
    out
}

/// The first value cycle through a signal, as a refusal.
pub(super) fn check(program: &[Stmt], out: &mut Vec<Diagnostic>) -> bool {
    let mut edges: BTreeMap<Node, BTreeSet<Node>> = BTreeMap::new();
    // Reads of signal values, in source order: where a refusal points.
    let mut reads: Vec<(String, Span)> = Vec::new();
    walk(program, &mut |s| {
        let (exprs, targets): (Vec<&Expr>, Vec<Node>) = match &s.kind {
            StmtKind::EmitValue { name, value } => (vec![value], vec![Node::Signal(name.clone())]),
            StmtKind::Var { name, value } | StmtKind::Assign { name, value } => {
                (vec![value], vec![Node::Var(name.clone())])
            }
            StmtKind::If { cond, then, otherwise } => {
                let mut t = given(then);
                t.extend(given(otherwise.as_deref().unwrap_or_default()));
                (cond.exprs(), t)
            }
            _ => (vec![], vec![]),
        };
        for e in exprs {
            for (source, span) in sources(e) {
                if let Node::Signal(name) = &source {
                    reads.push((name.clone(), span));
                }
                edges.entry(source).or_default().extend(targets.iter().cloned());
            }
        }
    });
    reads.sort_by_key(|(_, span)| span.start);
    for (name, span) in reads {
        if let Some(through) = cycle(&edges, &Node::Signal(name.clone())) {
            out.push(Diagnostic::error(span, Code::ValueCycle { signal: name, through }));
            return false;
        }
    }
    true
}

/// The signals of a shortest cycle from `from` back to it (after `from`, ending with it), if any.
fn cycle(edges: &BTreeMap<Node, BTreeSet<Node>>, from: &Node) -> Option<Vec<String>> {
    let mut parent: BTreeMap<&Node, &Node> = BTreeMap::new();
    let mut queue = VecDeque::from([from]);
    while let Some(node) = queue.pop_front() {
        for next in edges.get(node).into_iter().flatten() {
            if next == from {
                let mut path = vec![node];
                let mut at = node;
                while at != from {
                    at = parent.get(at).copied().unwrap_or(from);
                    path.push(at);
                }
                path.reverse();
                // path: [from, …, node]; the cycle after `from`: path[1..], then `from`.
                let mut names: Vec<String> = path[1..]
                    .iter()
                    .filter_map(|n| match n {
                        Node::Signal(s) => Some(s.clone()),
                        Node::Var(_) => None,
                    })
                    .collect();
                if let Node::Signal(s) = from {
                    names.push(s.clone());
                }
                return Some(names);
            }
            if !parent.contains_key(next) && next != from {
                parent.insert(next, node);
                queue.push_back(next);
            }
        }
    }
    None
}
