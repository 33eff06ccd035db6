// Calibration: run a coil, stop it, save its zero; the colour tells the state.
import { expect, test } from "@playwright/test";
import { goHome, open, shot } from "./helpers";

// Zeroing B where its mark is not leaves the simulated robot inconsistent (as on a real one): put it back. The
// reset is refused as busy while the zeroing still holds the motion lock (a moment, longer on a loaded machine):
// wait for it, or every later spec starts from the inconsistent robot.
test.afterEach(async ({ request }) => {
  await expect
    .poll(async () => (await request.post("/api/sim/reset", { data: {} })).status(), { timeout: 10_000 })
    .toBe(200);
});

test("a coil that lost its zero is orange; run, stop and save zero make it green", async ({ page, request }, info) => {
  await goHome(request);
  // A small move, so the server has lengths to remember (and to offer back below).
  expect((await request.post("/api/jog", { data: { axis: "z", delta: -0.01 } })).ok()).toBeTruthy();
  await expect
    .poll(async () => {
      const state = await (await request.get("/api/state")).json();
      return state.motion === null && Math.abs(state.position[2] - 0.99) < 0.001;
    })
    .toBe(true);
  // The simulator's fault injection: unplug coil B, then plug it back (it lost its count).
  expect((await request.post("/api/sim/fault", { data: { coil: "B", fault: "detach" } })).ok()).toBeTruthy();
  await open(page, "/calibration");
  const card = page.locator('li.zero-card[data-coil="B"]');
  await expect(card.locator(".dot")).toHaveClass(/dot-error/);
  await expect(card).toContainText("motor not detected");
  expect((await request.post("/api/sim/fault", { data: { coil: "B", fault: "attach" } })).ok()).toBeTruthy();
  await expect(card.locator(".dot")).toHaveClass(/dot-not-zeroed/);
  // The last known lengths are offered instead of a walk to the tripod; this test zeroes by hand.
  await expect(page.locator("#restore")).toBeVisible();
  await page.screenshot({ path: shot(info.project.name, "calibration-not-zeroed"), fullPage: true });

  const stepsOfB = async () => (await (await request.get("/api/state")).json()).coils[1].steps as number;
  const unwound = await stepsOfB();
  await card.getByRole("button", { name: "Unwind", exact: true }).click();
  await expect(page.locator(".moving")).toBeVisible();
  // B really turns (a few hundred counts) before the Stop.
  await expect.poll(async () => Math.abs((await stepsOfB()) - unwound), { timeout: 10_000 }).toBeGreaterThan(300);
  await card.getByRole("button", { name: "Stop" }).click();
  await expect(page.locator(".moving")).toHaveCount(0, { timeout: 10_000 });
  // And stays stopped: the same count two publications later (every 500 ms at rest).
  const stoppedAt = (await (await request.get("/api/state")).json()) as { sequence: number; coils: { steps: number }[] };
  await expect
    .poll(async () => (await (await request.get("/api/state")).json()).sequence, { timeout: 10_000 })
    .toBeGreaterThanOrEqual(stoppedAt.sequence + 2);
  expect(await stepsOfB(), "B stopped").toBe(stoppedAt.coils[1].steps);
  await card.getByRole("button", { name: "Save zero" }).click();
  await expect(page.locator("#restore")).toHaveCount(0);
  await expect(card.locator(".dot")).toHaveClass(/dot-zeroed/);
  // The status block on the same page agrees.
  await expect(page.locator('#block-status tr[data-coil="B"]')).toHaveClass(/coil-zeroed/);
});
