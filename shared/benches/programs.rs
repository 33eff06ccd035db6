//! criterion benches of the reactive language: how long the checker takes (with the causality analysis) and how
//! long one instant of the machine takes, for the examples and for a generated 2 000-statement program. Figures:
//! docs/PERFORMANCE.md (## Programs: causality check and instants, issue 28).

// Bench code: fixed, known-good inputs.
#![allow(clippy::unwrap_used)]

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use std::hint::black_box;

    use cablebot_shared::reactive::examples::EXAMPLES;
    use cablebot_shared::reactive::{compile, Inputs, Machine, Signal, DEFAULT_TICK_S};
    use criterion::{criterion_group, Criterion};

    /// Blocks of ten statements, each a loop that tests at its start what it emits at its end (HipHop's causality
    /// test, which the textual shortcut cannot clear, so the exploration runs), aborted by its own button, with a
    /// par waiting for a bump: `blocks` × 10 statements.
    pub fn generated(blocks: usize) -> String {
        let mut source = String::new();
        for i in 0..blocks {
            source.push_str(&format!(
                "abort {{\n  loop {{\n    emit t{i}\n    present o{i} {{ emit i{i} }}\n    par {{ await bump; emit x{i} }} and {{ pause }}\n    emit o{i}\n  }}\n}} when button b{i}\n"
            ));
        }
        source
    }

    fn check(c: &mut Criterion) {
        for example in EXAMPLES {
            c.bench_function(&format!("check/{}", example.id), |b| {
                b.iter(|| compile(black_box(example.en)).unwrap())
            });
        }
        let big = generated(200);
        c.bench_function("check/generated 2000 statements", |b| {
            b.iter(|| compile(black_box(&big)).unwrap())
        });
    }

    fn instant(c: &mut Criterion) {
        let big = generated(200);
        let mut programs: Vec<(String, String)> =
            EXAMPLES.iter().map(|e| (e.id.to_string(), e.en.to_string())).collect();
        programs.push(("generated 2000 statements".into(), big));
        for (name, source) in programs {
            let program = compile(&source).unwrap();
            let mut machine = Machine::new(&program, DEFAULT_TICK_S).unwrap();
            machine.react(&Inputs::none());
            let bump = Inputs::signals([Signal::Builtin(cablebot_shared::reactive::Builtin::Bump)]);
            let mut k = 0u64;
            c.bench_function(&format!("instant/{name}"), |b| {
                b.iter(|| {
                    k += 1;
                    let inputs = if k.is_multiple_of(2) { &bump } else { &Inputs::none() };
                    black_box(machine.react(black_box(inputs)))
                })
            });
        }
    }

    criterion_group!(benches, check, instant);
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(native::benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
