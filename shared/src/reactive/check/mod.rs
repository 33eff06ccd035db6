//! The checker: what a program must not do, refused before it runs, each with its line:column.
//!
//! - more statements than [`MAX_STATEMENTS`] (the parser already bounds the source and the nesting);
//! - instantaneous loops ([`instantaneous`]);
//! - motions in two branches of one `par` ([`concurrent_motion`]);
//! - programs that are not constructive (Esterel's causality rule: [`constructive`](super::constructive)),
//!   checked once there is no instantaneous loop (an instant that never ends has no signals to settle);
//! - an `exit` outside its `trap` ([`traps`]);
//! - variables used outside their scope or shared between `par` branches ([`values`]);
//! - and, as warnings, names tested (or whose values are read) that nothing emits ([`signals`], [`values`]).

mod concurrent_motion;
pub(crate) mod instantaneous;
mod signals;
mod traps;
mod values;

use serde::Serialize;

use super::ast::{walk, Motion, Program, Span, StmtKind};
use super::diagnostic::{Code, Diagnostic};
use super::limits::MAX_STATEMENTS;
use super::parser::parse;

/// A program that passed every check: the only thing a [`Machine`](super::machine::Machine) runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckedProgram {
    program: Program,
    warnings: Vec<Diagnostic>,
    buttons: Vec<String>,
    emitted: Vec<String>,
    variables: Vec<String>,
}

impl CheckedProgram {
    /// The syntax tree.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// What the checker warned about (the program runs anyway).
    pub fn warnings(&self) -> &[Diagnostic] {
        &self.warnings
    }

    /// The buttons the program tests (`button red` → `red`), sorted: the page shows one for each.
    pub fn buttons(&self) -> &[String] {
        &self.buttons
    }

    /// The names the program emits, sorted: the chronogram's rows beside the inputs.
    pub fn emitted(&self) -> &[String] {
        &self.emitted
    }

    /// The names of the program's variables (`var n`), sorted: the chronogram's rows with their values.
    pub fn variables(&self) -> &[String] {
        &self.variables
    }

    /// Every motion statement, in source order: the host checks absolute targets before the program starts.
    pub fn motions(&self) -> Vec<(Span, &Motion)> {
        let mut motions = Vec::new();
        walk(&self.program.body, &mut |stmt| {
            if let StmtKind::Motion { motion } = &stmt.kind {
                motions.push((stmt.span, motion));
            }
        });
        motions
    }
}

/// Checks a parsed program. `Err` holds every error found (and the warnings), in source order.
pub fn check(program: Program) -> Result<CheckedProgram, Vec<Diagnostic>> {
    let mut out = Vec::new();
    let mut count = 0;
    walk(&program.body, &mut |stmt| {
        count += 1;
        if count == MAX_STATEMENTS + 1 {
            out.push(Diagnostic::error(
                stmt.span,
                Code::TooManyStatements { max: MAX_STATEMENTS },
            ));
        }
    });
    if out.is_empty() {
        instantaneous::check(&program.body, &mut out);
        let loops = out.len();
        concurrent_motion::check(&program.body, &mut out);
        if loops == 0 {
            super::constructive::check(&program.body, &mut out);
        }
        traps::check(&program.body, &mut out);
        signals::check(&program.body, &mut out);
        values::check(&program.body, &mut out);
        // `if n { }` with a variable n: the error says it, the warning "nothing emits n" would only repeat it.
        let variables: Vec<Span> = out
            .iter()
            .filter(|d| matches!(d.code, Code::VariableNotSignal { .. }))
            .map(|d| d.span)
            .collect();
        out.retain(|d| !(matches!(d.code, Code::NeverEmitted { .. }) && variables.contains(&d.span)));
    }
    out.sort_by_key(|d| d.span.start);
    if out.iter().any(Diagnostic::is_error) {
        return Err(out);
    }
    let buttons = signals::buttons(&program.body);
    let emitted = signals::emitted(&program.body).into_iter().collect();
    let variables = variables(&program.body);
    Ok(CheckedProgram {
        program,
        warnings: out,
        buttons,
        emitted,
        variables,
    })
}

/// Every variable's name, sorted, once.
fn variables(body: &[super::ast::Stmt]) -> Vec<String> {
    let mut names = std::collections::BTreeSet::new();
    walk(body, &mut |stmt| {
        if let StmtKind::Var { name, .. } = &stmt.kind {
            names.insert(name.clone());
        }
    });
    names.into_iter().collect()
}

/// Parses and checks: what the editor calls on every keystroke.
pub fn compile(source: &str) -> Result<CheckedProgram, Vec<Diagnostic>> {
    check(parse(source).map_err(|e| vec![e])?)
}
