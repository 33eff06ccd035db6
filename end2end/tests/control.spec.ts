// Control, the way a teacher uses it: jog, go to, preview while typing, saved positions, the e-stop.
import { expect, test } from "@playwright/test";
import { expectShownPosition, goHome, open, shot, shownPosition, waitUntilIdle, watchErrors } from "./helpers";

test.beforeEach(async ({ request }) => {
  await goHome(request);
});

test("a jog moves the platform and the status follows", async ({ page, request }, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  const before = await shownPosition(page);
  await page.locator("#block-jog").getByText("10 cm").click();
  await page.locator("#jog-plus-x").click();
  await expectShownPosition(page, [before[0] + 0.1, before[1], before[2]]);
  await page.locator("#block-jog").getByText("1 cm").click();
  await page.locator("#jog-minus-z").click();
  await expectShownPosition(page, [before[0] + 0.1, before[1], before[2] - 0.01]);
  await page.screenshot({ path: shot(info.project.name, "control-after-jog"), fullPage: true });
  expect(errors).toEqual([]);
});

test("go to an absolute point, then shift by a relative vector", async ({ page }) => {
  await open(page, "/");
  await page.locator("#goto-x").fill("1.2");
  await page.locator("#goto-y").fill("1.7");
  await page.locator("#goto-z").fill("0.9");
  await page.locator("#goto-go").click();
  await expectShownPosition(page, [1.2, 1.7, 0.9]);

  await page.locator("#goto-relative").check();
  await expect(page.locator("#goto-x")).toHaveValue("0");
  await page.locator("#goto-z").fill("0.15");
  await page.locator("#goto-go").click();
  await expectShownPosition(page, [1.2, 1.7, 1.05]);
});

test("the preview changes while typing, before any request, and explains an unreachable target", async ({ page }, info) => {
  await open(page, "/");
  // Every request the page makes from here on (the event stream was opened before; the session poll, every
  // 2 s, and the platform phone block's, every second, are the requests that come by themselves; the page's own
  // code, /pkg/ — the move plots' chunk, fetched when the first preview needs it — sends the robot nothing).
  const sent: string[] = [];
  page.on("request", (r) => {
    const path = new URL(r.url()).pathname;
    const polled = path === "/api/session" || path === "/api/platform";
    if (!polled && !path.startsWith("/pkg/")) sent.push(`${r.method()} ${r.url()}`);
  });
  const preview = page.locator("#goto-preview");
  const lengthA = preview.locator('tr[data-cable="A"] .length');
  await page.locator("#goto-x").fill("1.5");
  await page.locator("#goto-y").fill("1.5");
  await page.locator("#goto-z").fill("1.0");
  // Home is 1.5 m across and 1 m below each coil: √(1.5² + 1.5² + 1²) = 2.345 m.
  await expect(lengthA).toHaveText("2.345");
  await page.locator("#goto-x").fill("0.5");
  // √(0.5² + 1.5² + 1²) = 1.871 m
  await expect(lengthA).toHaveText("1.871");
  await expect(preview.locator('tr[data-cable="A"] .steps')).not.toHaveText("");
  await expect(preview.locator(".preview-status")).toHaveAttribute("data-reachable", "true");

  // Above the coils: refused, with the rule and the numbers.
  await page.locator("#goto-z").fill("2.5");
  await expect(preview.locator(".preview-status")).toHaveAttribute("data-reachable", "false");
  await expect(preview).toContainText("Unreachable");
  await expect(preview).toContainText("below coil");
  await expect(page.locator("#goto-go")).toBeDisabled();
  await page.screenshot({ path: shot(info.project.name, "control-unreachable"), fullPage: true });

  await page.locator("#goto-z").fill("abc");
  await expect(preview).toContainText("z is not a number");
  expect(sent, "typing sends nothing").toEqual([]);
});

test("save a position, go back to it, remove it", async ({ page, request }) => {
  await open(page, "/");
  const name = `spot-${test.info().project.name}`;
  const here = await shownPosition(page);
  await page.locator("#save-name").fill(name);
  await page.getByRole("button", { name: "Save!" }).click();
  const row = page.locator(`li.saved[data-name="${name}"]`);
  await expect(row).toBeVisible();

  await page.locator("#jog-plus-y").click();
  await expectShownPosition(page, [here[0], here[1] + 0.05, here[2]]);
  await waitUntilIdle(request);
  await row.getByRole("button", { name: "Go" }).click();
  await expectShownPosition(page, here);

  await waitUntilIdle(request);
  await row.getByRole("button", { name: "Remove" }).click();
  await expect(row).toHaveCount(0);
  const saved = await (await request.get("/api/positions")).json();
  expect(saved.map((p: { name: string }) => p.name)).not.toContain(name);
});

test("the emergency stop stops a running move", async ({ page, request }, info) => {
  await open(page, "/");
  // About 0.9 m away: some 10 s at the default 0.1 m/s.
  await page.locator("#goto-x").fill("0.9");
  await page.locator("#goto-y").fill("1.2");
  await page.locator("#goto-z").fill("0.5");
  await page.locator("#goto-go").click();
  await expect(page.locator(".moving")).toBeVisible();
  await page.screenshot({ path: shot(info.project.name, "control-moving"), fullPage: false });
  await page.locator("#estop").click();
  await expect(page.locator(".moving")).toHaveCount(0, { timeout: 10_000 });
  await expect(page.locator(".notice.stopped")).toBeVisible();
  const state = await (await request.get("/api/state")).json();
  expect(state.motion).toBeNull();
  const [x, y, z] = state.position;
  expect(Math.hypot(x - 0.9, y - 1.2, z - 0.5), "stopped before the target").toBeGreaterThan(0.05);
  // The status shows where it stopped.
  await expectShownPosition(page, state.position, 0.003);
});

test("Escape is the emergency stop too", async ({ page, request }) => {
  await open(page, "/");
  await page.locator("#goto-z").fill("0.5");
  await page.locator("#goto-go").click();
  await expect(page.locator(".moving")).toBeVisible();
  await page.keyboard.press("Escape");
  await expect(page.locator(".moving")).toHaveCount(0, { timeout: 10_000 });
  expect((await (await request.get("/api/state")).json()).motion).toBeNull();
});

test("a second order while moving is answered busy, with what is moving", async ({ page }) => {
  await open(page, "/");
  await page.locator("#goto-z").fill("0.5");
  await page.locator("#goto-go").click();
  await expect(page.locator(".moving")).toBeVisible();
  await page.locator("#jog-plus-x").click();
  await expect(page.locator(".notice.busy")).toContainText("Busy");
  await page.locator("#estop").click();
});

test("a move started on one phone is seen live on another", async ({ browser, request }) => {
  const teacher = await (await browser.newContext()).newPage();
  const student = await (await browser.newContext()).newPage();
  // Neither needs the classroom's blocks (each page fetching their chunks would only slow the test down).
  await open(teacher, "/", { folded: true });
  await open(student, "/", { folded: true });
  const start = await shownPosition(student);
  await teacher.locator("#goto-z").fill("0.7");
  await teacher.locator("#goto-go").click();
  // The student's page shows the motion and then the new position without reloading.
  await expect(student.locator(".moving")).toBeVisible();
  await expectShownPosition(student, [start[0], start[1], 0.7]);
  await waitUntilIdle(request);
  await teacher.context().close();
  await student.context().close();
});

test("the maths view shows each cable's Pythagoras with the numbers of the status block", async ({ page }, info) => {
  await open(page, "/");
  const maths = page.locator("#block-maths");
  for (const cable of ["A", "B", "C", "D"]) {
    const shown = (await page.locator(`#block-status tr[data-coil="${cable}"] .length`).textContent()) ?? "";
    const formula = maths.locator(`#maths-lengths math[data-cable="${cable}"] .result`);
    await expect(formula).toHaveText(shown.replace(" m", ""));
    const steps = (await page.locator(`#block-status tr[data-coil="${cable}"] .steps`).textContent()) ?? "";
    await expect(maths.locator(`#maths-steps math[data-cable="${cable}"] .result`)).toHaveText(steps);
  }
  // At rest the tensions hold the weight: Σ tᵢuᵢ = (0, 0, m·g).
  await expect(maths.locator("#maths-equilibrium")).toContainText("(0.00, 0.00, 1.96)");
  await maths.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "control-maths"), fullPage: true });
});
