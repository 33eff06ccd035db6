//! Random well-formed syntax trees, for the property tests (round trip, checker soundness).

use proptest::prelude::*;

use super::ast::{
    BinOp, CmpOp, Cond, CondKind, Count, Expr, ExprKind, Function, Motion, Program, Signal, SignalRef, Span, Stmt,
    StmtKind, Within,
};
use super::lang::Builtin;

/// The names the generated programs emit and test.
pub(crate) const NAMES: [&str; 5] = ["a", "b", "done", "x_1", "Zèbre"];
/// The traps they declare and exit (an exit outside its trap is refused by the checker).
pub(crate) const TRAPS: [&str; 2] = ["t", "u"];
/// The buttons they test (`go` and `loop` are keywords elsewhere).
pub(crate) const BUTTONS: [&str; 4] = ["red", "go", "rouge", "loop"];

/// The variables they declare, change and read (an undeclared one is refused by the checker).
pub(crate) const VARS: [&str; 3] = ["n", "total_2", "hé"];

fn e(kind: ExprKind) -> Expr {
    Expr {
        kind,
        span: Span::default(),
    }
}

/// A number expression: numbers, variables, `?S`, `pre(?S)`, signs, the four operations, functions.
fn expr() -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        3 => prop_oneof![-3.0..3.0f64, Just(0.0), Just(2.0)].prop_map(|value| e(ExprKind::Number { value })),
        2 => proptest::sample::select(VARS.to_vec()).prop_map(|n| e(ExprKind::Var { name: n.into() })),
        1 => proptest::sample::select(NAMES.to_vec()).prop_map(|n| e(ExprKind::Value { name: n.into() })),
        1 => proptest::sample::select(NAMES.to_vec()).prop_map(|n| e(ExprKind::PreValue { name: n.into() })),
    ];
    leaf.prop_recursive(3, 12, 3, |inner| {
        prop_oneof![
            inner.clone().prop_map(|x| e(ExprKind::Neg { operand: Box::new(x) })),
            (
                proptest::sample::select(vec![BinOp::Add, BinOp::Sub, BinOp::Mul, BinOp::Div]),
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, l, r)| e(ExprKind::Binary {
                    op,
                    left: Box::new(l),
                    right: Box::new(r)
                })),
            inner.clone().prop_map(|x| e(ExprKind::Call {
                function: Function::Sqrt,
                args: vec![x]
            })),
            (
                proptest::sample::select(vec![Function::Min, Function::Max]),
                proptest::collection::vec(inner, 2..4)
            )
                .prop_map(|(function, args)| e(ExprKind::Call { function, args })),
        ]
    })
}

/// A condition of `if`: a comparison or `pre(S)`.
fn cond() -> impl Strategy<Value = Cond> {
    let ops = vec![CmpOp::Lt, CmpOp::Le, CmpOp::Gt, CmpOp::Ge, CmpOp::Eq, CmpOp::Ne];
    prop_oneof![
        (proptest::sample::select(ops), expr(), expr()).prop_map(|(op, left, right)| CondKind::Compare {
            op,
            left,
            right
        }),
        present_signal().prop_map(|signal| CondKind::Pre { signal }),
    ]
    .prop_map(|kind| Cond {
        kind,
        span: Span::default(),
    })
}

fn stmt(kind: StmtKind) -> Stmt {
    Stmt {
        kind,
        span: Span::default(),
    }
}

fn plain() -> impl Strategy<Value = Signal> {
    prop_oneof![
        proptest::sample::select(Builtin::ALL.to_vec()).prop_map(Signal::Builtin),
        proptest::sample::select(BUTTONS.to_vec()).prop_map(|n| Signal::Button(n.into())),
        proptest::sample::select(NAMES.to_vec()).prop_map(|n| Signal::Emitted(n.into())),
    ]
}

/// `[immediate] S`: what `suspend … when` takes.
fn signal() -> impl Strategy<Value = SignalRef> {
    (plain(), any::<bool>()).prop_map(|(signal, immediate)| SignalRef {
        signal,
        span: Span::default(),
        immediate,
        count: None,
    })
}

/// `S`, never `immediate`: what `present` takes.
fn present_signal() -> impl Strategy<Value = SignalRef> {
    plain().prop_map(|signal| SignalRef {
        signal,
        span: Span::default(),
        immediate: false,
        count: None,
    })
}

/// `[immediate] S`, `N S`, and (when `time`) `T s`: what `await`, `abort`, `every` and (without
/// `immediate`) `loop … each` take.
fn counted(time: bool, immediate: bool) -> impl Strategy<Value = SignalRef> {
    let once = (plain(), any::<bool>()).prop_map(move |(signal, i)| SignalRef {
        signal,
        span: Span::default(),
        immediate: i && immediate,
        count: None,
    });
    let times = (plain(), 1..4u32).prop_map(|(signal, n)| SignalRef {
        signal,
        span: Span::default(),
        immediate: false,
        count: Some(Count::Times(n)),
    });
    let seconds = (0.0..0.2f64).prop_map(move |seconds| SignalRef {
        signal: Signal::Builtin(Builtin::Tick),
        span: Span::default(),
        immediate: false,
        count: Some(Count::Seconds(seconds)),
    });
    prop_oneof![
        3 => once.boxed(),
        1 => times.boxed(),
        if time { 1 } else { 0 } => seconds.boxed(),
    ]
}

fn leaf() -> impl Strategy<Value = Stmt> {
    let xyz = || [-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64];
    prop_oneof![
        xyz().prop_map(|target| stmt(StmtKind::Motion {
            motion: Motion::MoveTo { target }
        })),
        xyz().prop_map(|delta| stmt(StmtKind::Motion {
            motion: Motion::MoveBy { delta }
        })),
        proptest::sample::select(vec!["home", "above the desk", "coin é"]).prop_map(|n| stmt(StmtKind::Motion {
            motion: Motion::Go { name: n.into() }
        })),
        (0..8usize, -10.0..10.0f64).prop_map(|(coil, turns)| stmt(StmtKind::Motion {
            motion: Motion::Coil { coil, turns }
        })),
        (0.0..100.0f64).prop_map(|seconds| stmt(StmtKind::Wait { seconds })),
        proptest::sample::select(NAMES.to_vec()).prop_map(|n| stmt(StmtKind::Emit { name: n.into() })),
        Just(stmt(StmtKind::Pause)),
        Just(stmt(StmtKind::Halt)),
        proptest::sample::select(NAMES.to_vec()).prop_map(|n| stmt(StmtKind::Sustain { name: n.into() })),
        proptest::sample::select(TRAPS.to_vec()).prop_map(|n| stmt(StmtKind::Exit { name: n.into() })),
        (proptest::sample::select(NAMES.to_vec()), expr())
            .prop_map(|(n, value)| stmt(StmtKind::EmitValue { name: n.into(), value })),
        (proptest::sample::select(VARS.to_vec()), expr())
            .prop_map(|(n, value)| stmt(StmtKind::Var { name: n.into(), value })),
        (proptest::sample::select(VARS.to_vec()), expr())
            .prop_map(|(n, value)| stmt(StmtKind::Assign { name: n.into(), value })),
        // At least one coordinate reads a variable or a signal: numbers only make a plain motion.
        (
            any::<bool>(),
            proptest::sample::select(VARS.to_vec()),
            expr(),
            expr(),
            0..3usize
        )
            .prop_map(|(relative, var, a, b, at)| {
                let mut point = [e(ExprKind::Var { name: var.into() }), a, b];
                point.rotate_right(at);
                stmt(StmtKind::ComputedMove { relative, point })
            }),
    ]
}

/// A program of up to five statements, nested up to four deep.
pub(crate) fn program() -> impl Strategy<Value = Program> {
    let statement = leaf().prop_recursive(4, 40, 3, |inner| {
        let body = proptest::collection::vec(inner, 0..3);
        prop_oneof![
            body.clone().prop_map(|body| stmt(StmtKind::Block { body })),
            (0..5u32, body.clone()).prop_map(|(count, body)| stmt(StmtKind::Repeat { count, body })),
            body.clone().prop_map(|body| stmt(StmtKind::Loop { body })),
            proptest::collection::vec(body.clone(), 2..4).prop_map(|branches| stmt(StmtKind::Par { branches })),
            (
                counted(false, true),
                proptest::option::of((0.0..60.0f64, proptest::option::of(body.clone())))
            )
                .prop_map(|(signal, within)| stmt(StmtKind::Await {
                    signal,
                    within: within.map(|(seconds, handler)| Within { seconds, handler })
                })),
            (
                body.clone(),
                counted(true, true),
                proptest::option::of(body.clone()),
                any::<bool>()
            )
                .prop_map(|(body, signal, handler, weak)| stmt(StmtKind::Abort {
                    body,
                    signal,
                    handler,
                    weak
                })),
            (body.clone(), signal()).prop_map(|(body, signal)| stmt(StmtKind::Suspend { body, signal })),
            (counted(true, true), body.clone()).prop_map(|(signal, body)| stmt(StmtKind::Every { signal, body })),
            (present_signal(), body.clone(), proptest::option::of(body.clone())).prop_map(
                |(signal, then, otherwise)| stmt(StmtKind::Present {
                    signal,
                    then,
                    otherwise
                })
            ),
            (body.clone(), counted(true, false)).prop_map(|(body, signal)| stmt(StmtKind::LoopEach { body, signal })),
            (proptest::sample::select(TRAPS.to_vec()), body.clone()).prop_map(|(name, body)| stmt(StmtKind::Trap {
                name: name.into(),
                body
            })),
            (proptest::sample::select(NAMES.to_vec()), body.clone()).prop_map(|(name, body)| stmt(StmtKind::Signal {
                name: name.into(),
                body
            })),
            (cond(), body.clone(), proptest::option::of(body.clone()))
                .prop_map(|(cond, then, otherwise)| stmt(StmtKind::If { cond, then, otherwise })),
            // A variable and what uses it, in one block, so that accepted programs often compute.
            (proptest::sample::select(VARS.to_vec()), expr(), body.clone()).prop_map(|(name, value, mut body)| {
                body.insert(
                    0,
                    stmt(StmtKind::Var {
                        name: name.into(),
                        value,
                    }),
                );
                stmt(StmtKind::Block { body })
            }),
            // Traps with an exit of their own: after a body, or ending one `par` branch of two, so that accepted
            // programs often leave a trap (a leaf `exit` seldom falls inside a trap of its name).
            (proptest::sample::select(TRAPS.to_vec()), body.clone()).prop_map(|(name, mut body)| {
                body.push(stmt(StmtKind::Exit { name: name.into() }));
                stmt(StmtKind::Trap {
                    name: name.into(),
                    body,
                })
            }),
            (proptest::sample::select(TRAPS.to_vec()), body.clone(), body).prop_map(|(name, a, mut b)| {
                b.push(stmt(StmtKind::Exit { name: name.into() }));
                stmt(StmtKind::Trap {
                    name: name.into(),
                    body: vec![stmt(StmtKind::Par { branches: vec![a, b] })],
                })
            }),
        ]
    });
    proptest::collection::vec(statement, 0..5).prop_map(|body| Program { body })
}
