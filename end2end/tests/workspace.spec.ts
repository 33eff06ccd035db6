// The workspace map: a top-view slice at the chosen height, coloured by the least tension or the
// conditioning, computed in the browser, with the platform on it.
import { expect, test } from "@playwright/test";
import { goHome, open, shot, watchErrors } from "./helpers";

test.beforeEach(async ({ request }) => {
  await goHome(request);
});

type V3 = [number, number, number];
const sub = (a: V3, b: V3): V3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const det3 = (a: V3, b: V3, c: V3) =>
  a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);

/** The largest least tension over every equilibrium of a point mass on four cables (docs/GEOMETRY.md,
 * "Statics"): t = t₀ + λn with A·t₀ = w and A·n = 0; min tᵢ(λ) is concave, its top is where two lines meet. */
function bestMinTension(coils: V3[], p: V3, weight: number): number {
  const u = coils.map((c) => {
    const d = sub(c, p);
    const l = Math.hypot(...d);
    return [d[0] / l, d[1] / l, d[2] / l] as V3;
  });
  // Null vector: nⱼ = (−1)ʲ · det of A without column j.
  const n = u.map((_, j) => {
    const rest = u.filter((_, k) => k !== j);
    return (j % 2 ? -1 : 1) * det3(rest[0], rest[1], rest[2]);
  });
  // A particular solution with the fourth tension 0 (Cramer's rule on the first three columns).
  const w: V3 = [0, 0, weight];
  const cols = u.slice(0, 3);
  const d = det3(...(cols.map((_, r) => [cols[0][r], cols[1][r], cols[2][r]]) as [V3, V3, V3]));
  const t0 = [0, 1, 2].map((k) => {
    const m = cols.map((c, i) => (i === k ? w : c));
    return det3(...(m.map((_, r) => [m[0][r], m[1][r], m[2][r]]) as [V3, V3, V3])) / d;
  });
  t0.push(0);
  const least = (lambda: number) => Math.min(...t0.map((t, i) => t + lambda * n[i]));
  let best = -Infinity;
  for (let i = 0; i < 4; i++)
    for (let j = 0; j < 4; j++)
      if (n[i] !== n[j]) best = Math.max(best, least((t0[j] - t0[i]) / (n[i] - n[j])));
  return best;
}

test("slices at chosen heights, coloured by tension or conditioning, with the platform", async ({ page, request }, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  const block = page.locator("#block-workspace");
  const map = block.locator("#workspace-map");
  await expect(map.locator("rect.cell")).toHaveCount(30 * 30);
  await expect(block.locator("#workspace-z-value")).toHaveText("1.00 m");
  await expect(map.locator("#workspace-platform")).toHaveCount(1);
  const reachable = async () => Number(await map.getAttribute("data-reachable"));
  const atHome = await reachable();
  expect(atHome).toBeGreaterThan(100);
  expect(atHome).toBeLessThan(900);
  await expect(block.locator("#workspace-legend")).toHaveAttribute("data-measure", "tension");
  await expect(block.locator("#workspace-legend")).toContainText(/\d\.\d\d N/);
  // A few cells against the statics computed here: grey where the server's IK says unreachable, else the
  // hue of the least tension's place between the legend's ends (red 10° low, green 130° high).
  const robot = (await (await request.get("/api/robot")).json()).robot;
  const coils: V3[] = robot.coils;
  const weight = robot.statics.mass_kg * robot.statics.gravity_m_s2;
  const lo = Number(((await block.locator(".legend-low").textContent()) ?? "").replace(" N", ""));
  const hi = Number(((await block.locator(".legend-high").textContent()) ?? "").replace(" N", ""));
  expect(hi).toBeGreaterThan(lo);
  let coloured = 0;
  for (const [row, col] of [[15, 15], [5, 5], [15, 3], [25, 12], [10, 22], [12, 18], [1, 1], [29, 0]]) {
    const p: V3 = [(col + 0.5) * 0.1, (row + 0.5) * 0.1, 1.0];
    const cell = map.locator("rect.cell").nth(row * 30 + col);
    const fill = (await cell.getAttribute("fill")) ?? "";
    const ik = await (await request.post("/api/kinematics/ik", { data: { point: p } })).json();
    if (!ik.reachable) {
      expect(fill, `cell (${row}, ${col}) at ${p}: ${ik.reason}`).toBe("#dde1e6");
      continue;
    }
    coloured++;
    const hue = Number(fill.match(/^hsl\((\d+) /)?.[1]);
    const t = (bestMinTension(coils, p, weight) - lo) / (hi - lo);
    expect(Math.abs(hue - (10 + 120 * Math.min(1, Math.max(0, t)))), `cell (${row}, ${col}) at ${p}: ${fill}`).toBeLessThanOrEqual(3);
  }
  expect(coloured, "cells checked against the statics").toBeGreaterThanOrEqual(4);
  await block.scrollIntoViewIfNeeded();
  await block.screenshot({ path: shot(info.project.name, "workspace-tension") });

  // Another height, another area (the cells are recomputed in the browser).
  await block.locator("#workspace-z").fill("1.8");
  await expect(block.locator("#workspace-z-value")).toHaveText("1.80 m");
  await expect.poll(reachable).not.toBe(atHome);

  await block.locator("#workspace-measure").getByText("Conditioning").click();
  await expect(block.locator("#workspace-legend")).toHaveAttribute("data-measure", "conditioning");
  await expect(block.locator("#workspace-legend")).toContainText("σ_min");
  await block.screenshot({ path: shot(info.project.name, "workspace-conditioning") });

  await block.locator("#workspace-at-platform").click();
  await expect(block.locator("#workspace-z-value")).toHaveText("1.00 m");
  await expect.poll(reachable).toBe(atHome);
  expect(errors).toEqual([]);
});
