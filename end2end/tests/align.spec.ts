// With no phone at all, as `make run` serves it: the simulator's virtual phone lies on the simulated platform at
// a heading of 33°. The Control page shows it connected; the align run moves the platform and finds that heading,
// after which the plot draws the commanded acceleration per robot axis; with the obstacle stop on, a knock asked
// of the simulator (`POST /api/sim/signal`) stops a move and the notice names the bump.
import { expect, test } from "@playwright/test";
import { goHome, open, shot, SIM_PHONE_URL, waitUntilIdle, watchErrors } from "./helpers";
import { startLongMove } from "./a11y";

test.use({ baseURL: SIM_PHONE_URL });

test("the simulator's phone is aligned by the align run, and a knock with the obstacle stop on stops a move", async ({
  page,
  request,
}, info) => {
  const errors = watchErrors(page);
  await goHome(request);
  await open(page, "/");
  const block = page.locator("#block-platform");
  await expect(block.locator("#platform-phone")).toHaveAttribute("data-connected", "true");
  await expect(block.locator("#platform-phone")).toContainText("virtual phone");
  // The other screen size's run may have aligned it already; either way the run below aligns it afresh.
  const before = await block.locator("#platform-alignment").getAttribute("data-aligned");
  if (before === "false") {
    await expect(block.locator("#platform-align-note")).toBeVisible();
    await expect(block.locator('polyline[data-commanded="x"]')).toHaveCount(0);
  }

  const aligned = page.waitForResponse((r) => r.url().endsWith("/api/platform/align"), { timeout: 40_000 });
  await block.locator("#platform-align").click();
  await expect(block.locator("#platform-align")).toHaveText("Aligning…");
  expect((await aligned).status()).toBe(200);
  await expect(block.locator("#platform-align")).toHaveText("Align the phone with the robot");
  await expect(block.locator("#platform-alignment")).toHaveAttribute("data-aligned", "true");
  const line = (await block.locator("#platform-alignment").textContent()) ?? "";
  const heading = line.match(/heading (-?[\d.]+)°, tilt ([\d.]+)°, residual ([\d.]+) m\/s² over (\d+) samples/);
  expect(heading, line).not.toBeNull();
  expect(Math.abs(Number(heading![1]) - 33), line).toBeLessThan(3);
  expect(Number(heading![3]), line).toBeLessThan(0.1);
  expect(Number(heading![4]), line).toBeGreaterThan(100);
  await expect(block.locator("#platform-align-error")).toHaveCount(0);
  // Aligned: the commanded acceleration per robot axis, and no more "align to compare".
  await expect(block.locator('polyline[data-commanded="x"]')).toHaveCount(1);
  await expect(block.locator('polyline[data-commanded="y"]')).toHaveCount(1);
  await expect(block.locator("#platform-align-note")).toBeHidden();
  await waitUntilIdle(request);
  await block.locator("#platform-plot").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "platform-aligned-sim") });

  const obstacle = block.locator("#platform-obstacle");
  if (!(await obstacle.isChecked())) await obstacle.check();
  await expect
    .poll(async () => (await (await request.get("/api/platform")).json()).obstacle_stop)
    .toBe(true);
  await startLongMove(request);
  await expect(page.locator(".motion-bar")).toBeVisible();
  const knock = await request.post("/api/sim/signal", { data: { signal: "bump" } });
  expect(knock.ok(), await knock.text()).toBeTruthy();
  await expect(page.locator(".notice.stopped")).toContainText(/bump: [\d.]+ m\/s² measured on the platform/);
  await waitUntilIdle(request);
  await expect(block.locator("#platform-last-bump")).not.toContainText("No bump yet.");
  await obstacle.uncheck();
  await expect
    .poll(async () => (await (await request.get("/api/platform")).json()).obstacle_stop)
    .toBe(false);
  expect(errors).toEqual([]);
});
