// Hold-to-jog: the platform moves while a jog button is held, with heartbeats, and stops when it is let go.
import { expect, test, type Page } from "@playwright/test";
import { goHome, open, shot, shownPosition, SIM_PHONE_URL, waitUntilIdle, watchErrors } from "./helpers";

// On the server as `make run` serves it, with the simulator's phone on the platform: its hub and the Control
// page's plot of it run while the button is held.
test.use({ baseURL: SIM_PHONE_URL });

test.beforeEach(async ({ request }) => {
  await goHome(request);
});

/** Presses the mouse on `selector` and keeps it down. */
async function pressAndHold(page: Page, selector: string) {
  const button = page.locator(selector);
  await button.scrollIntoViewIfNeeded();
  await button.hover();
  await page.mouse.down();
}

test("a held jog button moves the platform until it is let go", async ({ page, request }, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  await page.locator("#jog-hold").check();
  await expect(page.locator("#block-jog fieldset.segmented")).toBeHidden();
  const before = await shownPosition(page);
  const beats: number[] = [];
  page.on("request", (r) => {
    if (r.url().endsWith("/api/jog/heartbeat")) beats.push(Date.now());
  });

  await pressAndHold(page, "#jog-plus-x");
  await expect(page.locator("#jog-plus-x")).toHaveClass(/held/);
  await expect
    .poll(async () => (await shownPosition(page))[0] - before[0], { timeout: 8_000 })
    .toBeGreaterThan(0.03);
  await page.screenshot({ path: shot(info.project.name, "hold-to-jog-held"), fullPage: false });
  // Well past the server's 500 ms watchdog (heartbeats over 1.5 s): the heartbeats keep it going.
  await expect
    .poll(() => (beats.length > 1 ? beats[beats.length - 1] - beats[0] : 0), { timeout: 15_000 })
    .toBeGreaterThan(1_500);
  const held = await (await request.get("/api/state")).json();
  expect(held.motion).toBe("hold-to-jog x +");
  expect(beats.length, "heartbeats while held").toBeGreaterThanOrEqual(5);

  await page.mouse.up();
  await expect(page.locator("#jog-plus-x")).not.toHaveClass(/held/);
  await waitUntilIdle(request);
  const rest = await (await request.get("/api/state")).json();
  const stopped = rest.position;
  const heartbeatsAtRelease = beats.length;
  // Two publications later (at once on a change, every 500 ms at rest).
  await expect
    .poll(async () => (await (await request.get("/api/state")).json()).sequence, { timeout: 10_000 })
    .toBeGreaterThanOrEqual(rest.sequence + 2);
  const later = (await (await request.get("/api/state")).json()).position;
  expect(Math.abs(later[0] - stopped[0]), "at rest after the release").toBeLessThan(0.0005);
  expect(beats.length - heartbeatsAtRelease, "no heartbeat after the release").toBeLessThanOrEqual(1);
  expect(stopped[0]).toBeGreaterThan(before[0] + 0.05);
  expect(Math.abs(stopped[1] - before[1])).toBeLessThan(0.002);
  expect(Math.abs(stopped[2] - before[2])).toBeLessThan(0.002);
  // Let go is a normal end (braking on the line), not a stop with a reason.
  await expect(page.locator(".notice.stopped")).toHaveCount(0);
  expect(errors).toEqual([]);
});

test("the window losing focus ends the hold", async ({ page, request }) => {
  await open(page, "/");
  await page.locator("#jog-hold").check();
  const before = await shownPosition(page);
  await pressAndHold(page, "#jog-minus-y");
  await expect
    .poll(async () => before[1] - (await shownPosition(page))[1], { timeout: 8_000 })
    .toBeGreaterThan(0.02);
  const released = page.waitForRequest((r) => r.url().endsWith("/api/jog/release"));
  await page.evaluate(() => window.dispatchEvent(new Event("blur")));
  await released;
  await waitUntilIdle(request);
  await page.mouse.up();
  const state = await (await request.get("/api/state")).json();
  expect(state.motion).toBeNull();
  expect(before[1] - state.position[1]).toBeGreaterThan(0.02);
});

test("without hold, a click still jogs one step", async ({ page }) => {
  await open(page, "/");
  await expect(page.locator("#jog-hold")).not.toBeChecked();
  const before = await shownPosition(page);
  await page.locator("#block-jog").getByText("1 cm").click();
  await page.locator("#jog-plus-z").click();
  await expect
    .poll(async () => Math.abs((await shownPosition(page))[2] - (before[2] + 0.01)), { timeout: 10_000 })
    .toBeLessThan(0.002);
});
