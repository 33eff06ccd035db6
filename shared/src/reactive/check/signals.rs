//! The names a program uses: what it emits, which buttons it waits for, and the names it tests that nothing
//! emits (a warning: probably a typo, or `red` written for `button red`).

use std::collections::BTreeSet;

use crate::reactive::ast::{walk, CondKind, Signal, Stmt, StmtKind};
use crate::reactive::diagnostic::{Code, Diagnostic};

/// Every name the program emits.
pub(crate) fn emitted(body: &[Stmt]) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    walk(body, &mut |stmt| {
        if let Some(name) = stmt.emits() {
            names.insert(name.to_string());
        }
    });
    names
}

/// Every button the program tests (`pre(button red)` too), sorted.
pub(crate) fn buttons(body: &[Stmt]) -> Vec<String> {
    let mut names = BTreeSet::new();
    walk(body, &mut |stmt| {
        if let Some(Signal::Button(name)) = stmt.tested().map(|s| &s.signal) {
            names.insert(name.clone());
        }
        if let StmtKind::If { cond, .. } = &stmt.kind {
            if let CondKind::Pre { signal } = &cond.kind {
                if let Signal::Button(name) = &signal.signal {
                    names.insert(name.clone());
                }
            }
        }
    });
    names.into_iter().collect()
}

/// A warning at each test of a name nothing emits.
pub(crate) fn check(program: &[Stmt], out: &mut Vec<Diagnostic>) {
    let emitted = emitted(program);
    walk(program, &mut |stmt| {
        if let Some(tested) = stmt.tested() {
            if let Signal::Emitted(name) = &tested.signal {
                if !emitted.contains(name) {
                    out.push(Diagnostic::warning(
                        tested.span,
                        Code::NeverEmitted { name: name.clone() },
                    ));
                }
            }
        }
    });
}
