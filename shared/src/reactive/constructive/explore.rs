//! Every state the program can reach, and in each every instant the world can make, settled by must/can.
//!
//! From the start, breadth first: for a state, an instant is settled by the fixpoint of [`Pass`] (every name
//! `Unknown` first; a name must be emitted → `Present`, cannot be → `Absent`; again until nothing changes). The
//! inputs and counts an instant looks at are not known in advance: the pass asks for them ([`Pass::missing`]),
//! and the instant is settled again once for each answer, so only what the program looks at in that state is
//! ever split on. A settled instant gives the state the program pauses in, explored in turn; an unsettled one
//! ends the exploration with a [`Failure`]. The work is bounded ([`Bound`]): past it, [`Verdict::TooLarge`].

use std::collections::HashMap;

use super::eval::{Choices, Edge, Known, Out, Pass, A, T3};
use super::ir::Program;

/// How much the exploration may do before it gives up.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bound {
    /// States kept (each is a copy of the program's state tree).
    pub states: usize,
    /// Statement reactions computed, over every pass of every instant of every state: time, counted the same
    /// way on every machine (the server and the browser give the same verdict).
    pub work: u64,
}

/// The program's states and an unsettled instant, if one was found.
#[derive(Debug)]
pub(super) enum Verdict {
    /// Every instant of every reachable state settles. `states`: how many there are (with the start).
    Constructive {
        states: usize,
    },
    NotConstructive(Box<Failure>),
    /// The bound was reached after `states` states.
    TooLarge {
        states: usize,
    },
}

/// An instant that does not settle, and how the program gets there.
#[derive(Debug)]
pub(super) struct Failure {
    /// The choices of each instant from the start up to the state (empty: it happens in the first instant).
    pub path: Vec<Choices>,
    /// The state the instant starts from (`None`: the start).
    pub from: Option<A>,
    /// The instant's inputs and counts.
    pub choices: Choices,
    /// Where the fixpoint stopped: the names left `Unknown` are the ones that do not settle.
    pub env: Vec<T3>,
    /// The emits that the last pass reached only maybe, each with the unknown test it depends on.
    pub edges: Vec<Edge>,
}

/// What one instant from one state does, for given choices.
pub(super) enum Instant {
    /// The pass needs this choice too.
    Needs(super::eval::Key),
    /// Settled: how the program ends the instant, and the names' presences (which the tests compare with the
    /// machine's).
    Settled(Out, #[allow(dead_code)] Vec<T3>),
    /// Not settled: the fixpoint and the maybe-emits of its last pass.
    Unsettled { env: Vec<T3>, edges: Vec<Edge> },
}

/// Settles one instant: the fixpoint of must/can from every name `Unknown`.
pub(super) fn instant(program: &Program, from: Option<&A>, choices: &Choices, work: &mut u64) -> Instant {
    let n = program.names.len();
    let mut env = vec![T3::Unknown; n];
    // Each pass before the last settles at least one name (must and can only grow more precise).
    for _ in 0..=n + 1 {
        let mut pass = Pass::new(&env, choices, false);
        let r = pass.react(&program.body, from);
        *work += pass.work;
        if let Some(key) = pass.missing {
            return Instant::Needs(key);
        }
        let next: Vec<T3> = (0..n)
            .map(|i| {
                if pass.must[i] {
                    T3::Present
                } else if !pass.can[i] {
                    T3::Absent
                } else {
                    T3::Unknown
                }
            })
            .collect();
        if next != env {
            env = next;
            continue;
        }
        if let (false, Known::Yes(out)) = (env.contains(&T3::Unknown), r.known) {
            return Instant::Settled(out, env);
        }
        break;
    }
    let mut pass = Pass::new(&env, choices, true);
    pass.react(&program.body, from);
    *work += pass.work;
    let edges = pass.edges.unwrap_or_default();
    Instant::Unsettled { env, edges }
}

/// Explores the program's reachable states within `bound`.
pub(super) fn explore(program: &Program, bound: Bound) -> Verdict {
    // State 0 is the start; the others are paused states, each with the state and choices that led to it.
    let mut states: Vec<Option<A>> = vec![None];
    let mut parents: Vec<Option<(usize, Choices)>> = vec![None];
    let mut seen: HashMap<A, usize> = HashMap::new();
    let mut work = 0u64;
    let mut next = 0;
    while next < states.len() {
        let from = states[next].clone();
        let mut pending = vec![Choices::default()];
        while let Some(choices) = pending.pop() {
            if work > bound.work {
                return Verdict::TooLarge { states: states.len() };
            }
            match instant(program, from.as_ref(), &choices, &mut work) {
                Instant::Needs(key) => {
                    // Absent first: the example of a failure then has as few inputs as can be.
                    pending.push(choices.with(key, true));
                    pending.push(choices.with(key, false));
                }
                Instant::Settled(Out::Paused(a), _) => {
                    if !seen.contains_key(&a) {
                        if states.len() >= bound.states {
                            return Verdict::TooLarge { states: states.len() };
                        }
                        seen.insert(a.clone(), states.len());
                        states.push(Some(a));
                        parents.push(Some((next, choices)));
                    }
                }
                // The program ends in this instant.
                Instant::Settled(..) => {}
                Instant::Unsettled { env, edges } => {
                    let mut path = Vec::new();
                    let mut at = next;
                    while let Some((parent, c)) = &parents[at] {
                        path.push(c.clone());
                        at = *parent;
                    }
                    path.reverse();
                    return Verdict::NotConstructive(Box::new(Failure {
                        path,
                        from,
                        choices,
                        env,
                        edges,
                    }));
                }
            }
        }
        next += 1;
    }
    Verdict::Constructive { states: states.len() }
}
