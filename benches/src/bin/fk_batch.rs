//! `fk_batch`: the `shared` forward kinematics on a batch of cable lengths, for the side-by-side with scipy
//! (`benches/fk_side_by_side.py`). Reads JSON on stdin, `{"coils": [[x, y, z], …], "lengths": [[l₁, …], …],
//! "passes": 20}`, solves every pose once to answer and `passes` more times to time it, and writes
//! `{"positions": [[x, y, z] | null, …], "best_ns_per_pose": …, "mean_ns_per_pose": …}` on stdout.

use cablebot_shared::{ForwardSolver, Vec3};
use std::hint::black_box;
use std::io::Read;
use std::time::Instant;

#[derive(serde::Deserialize)]
struct Batch {
    coils: Vec<[f64; 3]>,
    lengths: Vec<Vec<f64>>,
    #[serde(default = "default_passes")]
    passes: usize,
}

fn default_passes() -> usize {
    20
}

#[derive(serde::Serialize)]
struct Answer {
    positions: Vec<Option<[f64; 3]>>,
    best_ns_per_pose: f64,
    mean_ns_per_pose: f64,
}

fn run() -> Result<Answer, String> {
    let mut input = String::new();
    std::io::stdin()
        .read_to_string(&mut input)
        .map_err(|e| format!("cannot read stdin: {e}"))?;
    let batch: Batch = serde_json::from_str(&input).map_err(|e| format!("bad input: {e}"))?;
    if batch.lengths.is_empty() || batch.passes == 0 {
        return Err("no lengths, or passes = 0".into());
    }
    let coils: Vec<Vec3> = batch.coils.iter().map(|c| Vec3::new(c[0], c[1], c[2])).collect();
    // Prepared once per layout, as the server's design does.
    let solver = ForwardSolver::new(&coils).map_err(|e| format!("coils: {e}"))?;
    let positions = batch
        .lengths
        .iter()
        .map(|l| solver.solve(l).ok().map(|s| [s.position.x, s.position.y, s.position.z]))
        .collect();
    let mut best = f64::INFINITY;
    let mut total = 0.0;
    for _ in 0..batch.passes {
        let started = Instant::now();
        for lengths in &batch.lengths {
            let _ = black_box(solver.solve(black_box(lengths)));
        }
        let per_pose = started.elapsed().as_secs_f64() * 1e9 / batch.lengths.len() as f64;
        best = best.min(per_pose);
        total += per_pose;
    }
    Ok(Answer {
        positions,
        best_ns_per_pose: best,
        mean_ns_per_pose: total / batch.passes as f64,
    })
}

fn main() -> std::process::ExitCode {
    match run().and_then(|answer| serde_json::to_string(&answer).map_err(|e| e.to_string())) {
        Ok(json) => {
            println!("{json}");
            std::process::ExitCode::SUCCESS
        }
        Err(error) => {
            eprintln!("fk_batch: {error}");
            std::process::ExitCode::FAILURE
        }
    }
}
