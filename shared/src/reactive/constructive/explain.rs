//! A refusal that explains: from an unsettled instant ([`Failure`]), the cycle of signals (each tested where,
//! deciding which emit), what kind of trouble it is (no answer, several, one found only by guessing), and the
//! example: where the program is, the instants that lead there, and the inputs of the instant itself.

use std::collections::{BTreeMap, VecDeque};

use crate::reactive::ast::{Pos, Span};
use crate::reactive::diagnostic::{Code, Cycle, CycleKind, CycleLink, Diagnostic, ExampleEvent, ExampleInstant};

use super::eval::{Choices, Edge, Event, Key, Pass, A, T3};
use super::explore::Failure;
use super::ir::{Kind, Node, Program};

/// Most unsettled signals whose presences are tried one by one to tell the kind of trouble (2^12 passes).
const MAX_KIND_SIGNALS: usize = 12;

pub(super) fn diagnostic(program: &Program, failure: &Failure) -> Diagnostic {
    let unknown: Vec<usize> = (0..failure.env.len())
        .filter(|&s| failure.env[s] == T3::Unknown)
        .collect();
    let cycle = cycle(&failure.edges, &unknown);
    let links: Vec<CycleLink> = cycle
        .iter()
        .map(|e| CycleLink {
            tested: program.names[e.cause.slot].clone(),
            test_at: e.cause.test.start,
            emitted: program.names[e.slot].clone(),
            emit_at: e.emit.start,
        })
        .collect();
    let (span, signal) = match cycle.first() {
        Some(e) => (e.cause.test, program.names[e.cause.slot].clone()),
        // Never: every unsettled name is emitted maybe behind an unsettled test, so a cycle exists.
        None => (
            program.body.first().map(|n| n.span).unwrap_or_default(),
            unknown.first().map(|&s| program.names[s].clone()).unwrap_or_default(),
        ),
    };
    let through = links.iter().map(|l| l.emitted.clone()).collect();
    let mut waiting_at = Vec::new();
    if let Some(a) = &failure.from {
        paused_at(&program.body, a, &mut waiting_at);
        waiting_at.sort();
    }
    Diagnostic::error(
        span,
        Code::CausalityCycle(Box::new(Cycle {
            signal,
            through,
            kind: kind(program, failure, &unknown),
            links,
            waiting_at,
            before: failure.path.iter().map(|c| example(program, c)).collect(),
            instant: example(program, &failure.choices),
        })),
    )
}

/// The shortest cycle among the unsettled names, from the one whose test comes first in the source.
fn cycle(edges: &[Edge], unknown: &[usize]) -> Vec<Edge> {
    // The first edge between two names (in the order the pass met them), by name.
    let mut out: BTreeMap<usize, Vec<Edge>> = BTreeMap::new();
    for e in edges {
        if !unknown.contains(&e.cause.slot) || !unknown.contains(&e.slot) {
            continue;
        }
        let list = out.entry(e.cause.slot).or_default();
        if !list.iter().any(|x| x.slot == e.slot) {
            list.push(*e);
        }
    }
    let mut starts: Vec<(Span, usize)> = out
        .iter()
        .filter_map(|(slot, es)| es.iter().map(|e| e.cause.test).min().map(|span| (span, *slot)))
        .collect();
    starts.sort_by_key(|(span, slot)| (span.start, *slot));
    for (_, start) in starts {
        // Breadth first from `start` back to it.
        let mut via: BTreeMap<usize, Edge> = BTreeMap::new();
        let mut queue = VecDeque::from([start]);
        while let Some(at) = queue.pop_front() {
            for e in out.get(&at).into_iter().flatten() {
                if e.slot == start {
                    let mut path = vec![*e];
                    let mut node = at;
                    while node != start {
                        let back = via[&node];
                        path.push(back);
                        node = back.cause.slot;
                    }
                    path.reverse();
                    return path;
                }
                if let std::collections::btree_map::Entry::Vacant(v) = via.entry(e.slot) {
                    v.insert(*e);
                    queue.push_back(e.slot);
                }
            }
        }
    }
    Vec::new()
}

/// Tries every presence of the unsettled names (the settled ones as they are) and counts the consistent ones.
fn kind(program: &Program, failure: &Failure, unknown: &[usize]) -> CycleKind {
    if unknown.len() > MAX_KIND_SIGNALS {
        return CycleKind::Tangled;
    }
    let mut consistent = 0;
    for bits in 0u32..(1 << unknown.len()) {
        let mut env = failure.env.clone();
        for (i, &slot) in unknown.iter().enumerate() {
            env[slot] = if bits & (1 << i) != 0 { T3::Present } else { T3::Absent };
        }
        let mut pass = Pass::new(&env, &failure.choices, false);
        pass.react(&program.body, failure.from.as_ref());
        if unknown.iter().all(|&s| pass.must[s] == (env[s] == T3::Present)) {
            consistent += 1;
        }
    }
    match consistent {
        0 => CycleKind::NoAnswer,
        1 => CycleKind::OnlyByGuessing,
        _ => CycleKind::SeveralAnswers,
    }
}

fn example(program: &Program, choices: &Choices) -> ExampleInstant {
    let mut inputs = Vec::new();
    let mut events = Vec::new();
    for (key, value) in &choices.0 {
        if !value {
            continue;
        }
        match *key {
            Key::Input(n) => inputs.push(program.inputs[n].clone()),
            Key::Event(id, event) => {
                let at = program.spans[id as usize].start;
                events.push(match event {
                    Event::Arrives => ExampleEvent::Arrives { at },
                    Event::WaitEnds => ExampleEvent::WaitEnds { at },
                    Event::CountReached => ExampleEvent::CountReached {
                        at: counted_at(&program.body, id).unwrap_or(at),
                    },
                    Event::TimesOut => ExampleEvent::TimesOut { at },
                    Event::LastRound => ExampleEvent::LastRound { at },
                    Event::Holds => ExampleEvent::Holds { at },
                });
            }
        }
    }
    inputs.sort();
    events.sort_by_key(|e| match e {
        ExampleEvent::Arrives { at }
        | ExampleEvent::WaitEnds { at }
        | ExampleEvent::CountReached { at }
        | ExampleEvent::TimesOut { at }
        | ExampleEvent::LastRound { at }
        | ExampleEvent::Holds { at } => *at,
    });
    ExampleInstant { inputs, events }
}

/// Where the counted test of statement `id` names its signal.
fn counted_at(body: &[Node], id: u32) -> Option<Pos> {
    for node in body {
        if node.id == id {
            return match &node.kind {
                Kind::Await { test, .. }
                | Kind::Abort { test, .. }
                | Kind::Every { test, .. }
                | Kind::LoopEach { test, .. } => Some(test.span.start),
                _ => None,
            };
        }
        if let Some(found) = children(node).into_iter().find_map(|b| counted_at(b, id)) {
            return Some(found);
        }
    }
    None
}

fn children(node: &Node) -> Vec<&[Node]> {
    children_of(&node.kind)
}

fn children_of(kind: &Kind) -> Vec<&[Node]> {
    match kind {
        Kind::Motion
        | Kind::Wait
        | Kind::Emit(_)
        | Kind::Pause
        | Kind::Halt
        | Kind::Sustain(_)
        | Kind::Exit(_)
        | Kind::Nop => vec![],
        Kind::Data { then, .. } => children_of(then),
        Kind::Local { fresh, resumed } => vec![fresh, resumed],
        Kind::Block(body)
        | Kind::Repeat { body, .. }
        | Kind::Loop(body)
        | Kind::Suspend { body, .. }
        | Kind::Every { body, .. }
        | Kind::LoopEach { body, .. }
        | Kind::Trap { body, .. } => vec![body],
        Kind::Par(branches) => branches.iter().map(Vec::as_slice).collect(),
        Kind::Await { within, .. } => within.iter().filter_map(|w| w.as_deref()).collect(),
        Kind::Abort { body, handler, .. } => std::iter::once(body.as_slice()).chain(handler.as_deref()).collect(),
        Kind::Present { then, otherwise, .. } | Kind::If { then, otherwise } => {
            std::iter::once(then.as_slice()).chain(otherwise.as_deref()).collect()
        }
    }
}

/// The statements a state is paused in (as `step::active`), their line:column.
fn paused_at(body: &[Node], a: &A, out: &mut Vec<Pos>) {
    if let A::Seq(index, child) = a {
        if let Some(node) = body.get(*index as usize) {
            node_paused_at(node, child, out);
        }
    }
}

fn node_paused_at(node: &Node, a: &A, out: &mut Vec<Pos>) {
    kind_paused_at(node, &node.kind, a, out);
}

fn kind_paused_at(node: &Node, kind: &Kind, a: &A, out: &mut Vec<Pos>) {
    match (kind, a) {
        (Kind::Data { then, .. }, a) => kind_paused_at(node, then, a, out),
        (Kind::Local { resumed: body, .. }, A::Local(c)) | (Kind::If { then: body, .. }, A::Present(true, c)) => {
            paused_at(body, c, out)
        }
        (
            Kind::If {
                otherwise: Some(body), ..
            },
            A::Present(false, c),
        ) => paused_at(body, c, out),
        (Kind::Block(body), a) => paused_at(body, a, out),
        (Kind::Repeat { body, .. }, A::Repeat(c))
        | (Kind::Loop(body), A::Loop(c))
        | (Kind::Abort { body, .. }, A::Abort(c))
        | (Kind::Trap { body, .. }, A::Trap(c))
        | (Kind::Suspend { body, .. }, A::Suspend(Some(c)))
        | (Kind::Every { body, .. }, A::Every(Some(c)))
        | (Kind::LoopEach { body, .. }, A::Every(Some(c)))
        | (Kind::Present { then: body, .. }, A::Present(true, c)) => paused_at(body, c, out),
        (
            Kind::Present {
                otherwise: Some(body), ..
            },
            A::Present(false, c),
        )
        | (
            Kind::Abort {
                handler: Some(body), ..
            },
            A::AbortHandler(c),
        )
        | (
            Kind::Await {
                within: Some(Some(body)),
                ..
            },
            A::AwaitElse(c),
        ) => paused_at(body, c, out),
        (Kind::Par(branches), A::Par(states)) => {
            for (branch, state) in branches.iter().zip(states) {
                if let Some(state) = state {
                    paused_at(branch, state, out);
                }
            }
        }
        _ => out.push(node.span.start),
    }
}
