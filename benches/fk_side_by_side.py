#!/usr/bin/env python3
"""Forward kinematics side by side: cablebot's `shared` solver against what a user would script instead.

On the same poses and the same noisy cable lengths (Gaussian, sigma 0.5 mm per cable):

* cablebot: `shared`'s ForwardSolver (closed-form seed, Newton on all four cables), through the Rust
  `fk_batch` binary (release build), which times itself;
* scipy: `scipy.optimize.least_squares` on the four residuals |p - a_i| - l_i, started at the middle of the
  workspace, default options (what a teacher would write);
* three cables: the closed-form intersection of the first three spheres, lower root (what Klipper's winch
  kinematics does: trilateration from the first three anchors), per pose in Python and vectorised in numpy.

Prints speed and accuracy per layout and the ratios the goals of issue 8 are about. Run with `make bench-fk`
(it installs numpy and scipy into tools/venv). Deterministic: the poses and the noise come from a fixed seed.
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import time

import numpy as np
import scipy
from scipy.optimize import least_squares

LAYOUTS = {
    # The configuration's default: the 3 m square, every coil 2 m high.
    "square at 2 m": np.array([[0.0, 0.0, 2.0], [3.0, 0.0, 2.0], [3.0, 3.0, 2.0], [0.0, 3.0, 2.0]]),
    # Coils at four different heights (a real room: a beam, a shelf).
    "tilted": np.array([[0.0, 0.0, 2.0], [3.2, 0.1, 2.3], [3.0, 2.9, 1.8], [-0.1, 3.1, 2.1]]),
}
NOISE_M = 0.5e-3
GOAL_SPEEDUP = 1000.0


def poses(coils, count, rng):
    """Random platform points well inside the workspace: 0.5 m from the walls, 0.5 m or more below the coils."""
    low = coils.min(axis=0)
    high = coils.max(axis=0)
    xy = rng.uniform(low[:2] + 0.5, high[:2] - 0.5, size=(count, 2))
    z = rng.uniform(0.3, coils[:, 2].min() - 0.5, size=(count, 1))
    return np.hstack([xy, z])


def lengths_of(coils, points):
    return np.linalg.norm(points[:, None, :] - coils[None, :, :], axis=2)


def run_shared(fk_batch, coils, lengths, passes):
    batch = {"coils": coils.tolist(), "lengths": lengths.tolist(), "passes": passes}
    done = subprocess.run([fk_batch], input=json.dumps(batch), capture_output=True, text=True, check=True)
    answer = json.loads(done.stdout)
    positions = np.array([p if p is not None else [np.nan] * 3 for p in answer["positions"]])
    return positions, answer["best_ns_per_pose"] * 1e-9


def scipy_fk(coils, lengths, start):
    def residuals(p, l):
        return np.linalg.norm(p - coils, axis=1) - l

    return np.array([least_squares(residuals, start, args=(l,)).x for l in lengths])


def three_sphere_frame(coils):
    """The frame of the first three coils: origin at A, ex towards B, ey in the plane of A, B, C."""
    a, b, c = coils[:3]
    d = np.linalg.norm(b - a)
    ex = (b - a) / d
    i = ex @ (c - a)
    ey = c - a - i * ex
    ey /= np.linalg.norm(ey)
    ez = np.cross(ex, ey)
    j = ey @ (c - a)
    return a, ex, ey, ez, d, i, j


def three_cable_one(frame, l):
    """One pose, the way a script would do it: the three-sphere formula, lower root (the platform hangs)."""
    a, ex, ey, ez, d, i, j = frame
    r1, r2, r3 = l[0] ** 2, l[1] ** 2, l[2] ** 2
    x = (r1 - r2 + d * d) / (2 * d)
    y = (r1 - r3 + i * i + j * j) / (2 * j) - i * x / j
    z = np.sqrt(max(r1 - x * x - y * y, 0.0))
    up, down = a + x * ex + y * ey + z * ez, a + x * ex + y * ey - z * ez
    return up if up[2] < down[2] else down


def three_cable_vectorised(frame, lengths):
    a, ex, ey, ez, d, i, j = frame
    r = lengths[:, :3] ** 2
    x = (r[:, 0] - r[:, 1] + d * d) / (2 * d)
    y = (r[:, 0] - r[:, 2] + i * i + j * j) / (2 * j) - i * x / j
    z = np.sqrt(np.maximum(r[:, 0] - x * x - y * y, 0.0))
    base = a + x[:, None] * ex + y[:, None] * ey
    up, down = base + z[:, None] * ez, base - z[:, None] * ez
    return np.where((up[:, 2] < down[:, 2])[:, None], up, down)


def best_time(function, passes):
    best = float("inf")
    for _ in range(passes):
        started = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - started)
    return best, result


def errors_mm(found, truth):
    return np.linalg.norm(found - truth, axis=1) * 1e3


def describe(errors):
    return (
        f"rms {np.sqrt(np.mean(errors ** 2)):8.4f}  median {np.median(errors):8.4f}  "
        f"p95 {np.percentile(errors, 95):8.4f}  max {errors.max():8.4f}"
    )


def cost(coils, lengths, points):
    """Sum over poses of the squared cable residuals: what every four-cable solver minimises."""
    return np.sum((lengths_of(coils, points) - lengths) ** 2, axis=1)


def mark(ok):
    return "✓" if ok else "✗"


def side_by_side(name, coils, count, passes, fk_batch, rng):
    truth = poses(coils, count, rng)
    exact = lengths_of(coils, truth)
    noisy = exact + rng.normal(0.0, NOISE_M, size=exact.shape)
    start = np.array([coils[:, 0].mean(), coils[:, 1].mean(), coils[:, 2].min() / 2])
    frame = three_sphere_frame(coils)

    shared, shared_s = run_shared(fk_batch, coils, noisy, passes)
    scipy_s, scipy_found = best_time(lambda: scipy_fk(coils, noisy, start), 3)
    loop_s, loop_found = best_time(lambda: np.array([three_cable_one(frame, l) for l in noisy]), 3)
    vector_s, vector_found = best_time(lambda: three_cable_vectorised(frame, noisy), passes)
    scipy_s, loop_s, vector_s = scipy_s / count, loop_s / count, vector_s / count
    exact_shared, _ = run_shared(fk_batch, coils, exact, 1)

    print(f"\n## {name}: {count} poses, lengths with Gaussian noise sigma {NOISE_M * 1e3} mm")
    print(f"coils {coils.tolist()}")
    print("\nspeed, per pose (best of several passes over all poses)")
    print(f"  cablebot shared (Rust)      {shared_s * 1e9:10.0f} ns")
    print(f"  scipy least_squares         {scipy_s * 1e9:10.0f} ns   {scipy_s / shared_s:8.0f} x slower")
    print(f"  3 cables, Python loop       {loop_s * 1e9:10.0f} ns   {loop_s / shared_s:8.1f} x slower")
    print(f"  3 cables, numpy vectorised  {vector_s * 1e9:10.0f} ns   {vector_s / shared_s:8.2f} x slower")

    e_shared = errors_mm(shared, truth)
    e_scipy = errors_mm(scipy_found, truth)
    e_three = errors_mm(vector_found, truth)
    e_exact = errors_mm(exact_shared, truth)
    print("\nposition error against the true pose, mm")
    print(f"  cablebot shared   {describe(e_shared)}")
    print(f"  scipy             {describe(e_scipy)}")
    print(f"  3 cables          {describe(e_three)}")
    print(f"  (shared, exact lengths: max {e_exact.max() * 1e3:.2e} um)")
    rms = lambda e: float(np.sqrt(np.mean(e ** 2)))  # noqa: E731
    apart_um = float(np.max(np.linalg.norm(shared - scipy_found, axis=1))) * 1e6
    lower_cost = float(np.mean(cost(coils, noisy, shared) <= cost(coils, noisy, scipy_found) + 1e-18))
    print(f"  shared and scipy at most {apart_um:.3f} um apart; shared's squared residual is at or below "
          f"scipy's on {lower_cost * 100:.1f} % of the poses")
    # Whether the two Python three-cable versions agree (the loop is what is timed as "a script").
    assert np.allclose(loop_found, vector_found, atol=1e-12)

    speedup = scipy_s / shared_s
    # Both minimise the same squared residual, so both land on the same point up to their stopping tolerance:
    # which of two points a few nanometres apart is nearer the (noisy) truth is chance. "As accurate" is
    # therefore: no worse than scipy by more than 1 nm of rms error.
    as_accurate = rms(e_shared) <= rms(e_scipy) + 1e-6
    better_than_three = rms(e_shared) < rms(e_three)
    print("\nratios")
    print(f"  speed: shared is {speedup:.0f} x faster than scipy (goal >= {GOAL_SPEEDUP:.0f} x) {mark(speedup >= GOAL_SPEEDUP)}")
    print(f"  accuracy: rms error shared / scipy = {rms(e_shared) / rms(e_scipy):.9f}, difference "
          f"{(rms(e_shared) - rms(e_scipy)) * 1e6:+.2f} nm (goal: at most +1 nm) {mark(as_accurate)}")
    print(f"  accuracy: rms error shared / 3 cables = {rms(e_shared) / rms(e_three):.3f} (goal < 1) "
          f"{mark(better_than_three)}")
    return speedup >= GOAL_SPEEDUP and as_accurate and better_than_three


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fk-batch", default=os.path.join(os.environ.get("CARGO_TARGET_DIR", "target"),
                                                           "release", "fk_batch"))
    parser.add_argument("--poses", type=int, default=1000)
    parser.add_argument("--passes", type=int, default=50, help="timing passes of the fast solvers")
    parser.add_argument("--seed", type=int, default=8)
    arguments = parser.parse_args()
    print(f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}; "
          f"load average {' '.join(f'{l:.2f}' for l in os.getloadavg())}")
    rng = np.random.default_rng(arguments.seed)
    met = [side_by_side(name, coils, arguments.poses, arguments.passes, arguments.fk_batch, rng)
           for name, coils in LAYOUTS.items()]
    print(f"\nload average after: {' '.join(f'{l:.2f}' for l in os.getloadavg())}")
    print("all goals met" if all(met) else "some goal missed (see the ✗ above)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
