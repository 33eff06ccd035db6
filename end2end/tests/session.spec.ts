// Who may move the robot, with a teacher PIN (a server of its own, see playwright.config.ts): a viewer sees
// everything but cannot move, STOP works for all; the teacher unlocks (a wrong PIN first), hands control to a
// student device, which then moves the robot, and takes it back; too many wrong PINs make the page wait.
import { expect, request as apiRequest, test, type Page } from "@playwright/test";
import {
  LIMIT_URL,
  PIN_URL,
  TEACHER_PIN,
  expectShownPosition,
  goHome,
  open,
  shot,
  shownPosition,
  watchErrors,
} from "./helpers";

test.use({ baseURL: PIN_URL });

async function expectRole(page: Page, role: string) {
  await expect(page.locator("#session-role")).toHaveAttribute("data-role", role, { timeout: 6_000 });
}

async function unlock(page: Page, pin: string) {
  await page.locator("#session-pin").fill(pin);
  await page.locator("#session-unlock").click();
}

test("a viewer sees the robot live but cannot move it; STOP works", async ({ page, request }, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  await expectRole(page, "viewer");
  await expect(page.locator("#role-badge")).toHaveText("viewer");
  await expect(page.locator("#session-role")).toContainText("viewer");
  for (const selector of ["#jog-plus-x", "#goto-go", '#block-coils li[data-coil="A"] button.wind']) {
    await expect(page.locator(selector)).toBeDisabled();
  }
  await expect(page.locator("#block-jog .lock-note")).toContainText("Only the teacher");
  await expect(page.locator("#estop")).toBeEnabled();
  // The teacher (through the API) starts a long move; the viewer's STOP ends it.
  const teacher = await apiRequest.newContext({ baseURL: PIN_URL });
  const unlocked = await teacher.post("/api/session/unlock", { data: { pin: TEACHER_PIN } });
  expect(unlocked.ok(), await unlocked.text()).toBeTruthy();
  await goHome(teacher);
  const target = [0.9, 0.9, 0.8];
  const move = await teacher.post("/api/move", { data: { target } });
  expect(move.ok(), await move.text()).toBeTruthy();
  const moved = async () => {
    const state = await (await teacher.get("/api/state")).json();
    return state.motion !== null && Math.hypot(state.position[0] - 1.5, state.position[1] - 1.5) > 0.01;
  };
  await expect.poll(moved, { timeout: 15_000 }).toBe(true);
  const answer = page.waitForResponse((r) => r.url().endsWith("/api/stop"));
  await page.locator("#estop").click();
  const stop = await answer;
  expect(stop.status()).toBe(200);
  expect(await stop.json()).toEqual({ stopped: true, failures: [] });
  await expect
    .poll(async () => (await (await teacher.get("/api/state")).json()).motion, { timeout: 15_000 })
    .toBeNull();
  const after = (await (await teacher.get("/api/state")).json()).position as number[];
  expect(Math.hypot(...after.map((v, i) => v - target[i])), "stopped well before the target").toBeGreaterThan(0.3);
  await expect(page.locator(".notice.failed")).toHaveCount(0);
  await goHome(teacher);
  expect((await teacher.post("/api/session/lock", { data: {} })).ok()).toBeTruthy();
  await teacher.dispose();
  // The server refuses a viewer's motion too (this request context has no session either).
  const refused = await request.post("/api/jog", { data: { axis: "x", delta: 0.05 } });
  expect(refused.status()).toBe(403);
  expect((await refused.json()).error).toBe("viewer");
  await page.locator("#block-session").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "session-viewer"), fullPage: false });
  expect(errors).toEqual([]);
});

test("a viewer's Setup and Calibration buttons are greyed with the reason; STOP stays", async ({ page }, info) => {
  const errors = watchErrors(page);
  await open(page, "/calibration");
  await expect(page.locator('.lock-note[data-lock="teacher-only"]')).toContainText("Only the teacher", {
    timeout: 6_000,
  });
  const card = page.locator('#block-zero li[data-coil="A"]');
  for (const selector of ["button.wind", "button.unwind", "button.zero"]) {
    await expect(card.locator(selector)).toBeDisabled();
  }
  await expect(card.locator("button.stop")).toBeEnabled();
  await expect(page.locator("#selfcal-propose")).toBeDisabled();
  await expect(page.locator("#save-position")).toBeDisabled();
  await expect(page.locator("#estop")).toBeEnabled();
  await page.screenshot({ path: shot(info.project.name, "calibration-viewer"), fullPage: false });

  await open(page, "/setup");
  await expect(page.locator('.lock-note[data-lock="teacher-only"]')).toBeVisible({ timeout: 6_000 });
  await expect(page.locator("#coordinates-save")).toBeDisabled();
  expect(errors).toEqual([]);
});

test("the teacher unlocks, hands control to a named student device, and takes it back", async ({ browser }, info) => {
  const teacher = await (await browser.newContext({ baseURL: PIN_URL })).newPage();
  const student = await (await browser.newContext({ baseURL: PIN_URL })).newPage();
  const studentName = `Alice-${info.project.name}`;
  await open(student, "/");
  await expectRole(student, "viewer");
  await student.locator("#session-name").fill(studentName);
  await student.locator("#session-name-save").click();
  await expect(student.locator(".notice.done")).toContainText(studentName);

  await open(teacher, "/");
  await expectRole(teacher, "viewer");
  await unlock(teacher, "0000");
  await expect(teacher.locator("#pin-message")).toContainText("Wrong PIN: 4 attempts left this minute.");
  await expectRole(teacher, "viewer");
  await unlock(teacher, TEACHER_PIN);
  await expectRole(teacher, "teacher");
  await expect(teacher.locator("#role-badge")).toHaveText("teacher");
  await expect(teacher.locator("#jog-plus-x")).toBeEnabled();
  await goHome(teacher.request);

  const device = teacher.locator(`#device-list li.device[data-name="${studentName}"]`);
  await expect(device).toBeVisible({ timeout: 6_000 });
  await teacher.locator("#block-session").scrollIntoViewIfNeeded();
  await teacher.screenshot({ path: shot(info.project.name, "session-teacher"), fullPage: false });
  // A keyboard user resting on the button keeps the focus while the list refreshes (every two seconds).
  const handOver = device.getByRole("button", { name: "Hand control" });
  await handOver.focus();
  for (let poll = 0; poll < 2; poll++) await teacher.waitForResponse((r) => r.url().endsWith("/api/session/clients"));
  await expect(handOver).toBeFocused();
  await teacher.keyboard.press("Enter");
  await expect(teacher.locator("#session-driver")).toContainText(`${studentName} has control.`);
  await expect(device.getByRole("button", { name: "Take control back" })).toBeVisible();

  // The student's page learns it within its next session poll, and the student drives.
  await expectRole(student, "driver");
  await expect(student.locator("#role-badge")).toHaveText("driver");
  await expect(student.locator("#jog-plus-x")).toBeEnabled();
  await student.locator("#block-session").scrollIntoViewIfNeeded();
  await student.screenshot({ path: shot(info.project.name, "session-driver"), fullPage: false });
  const before = await shownPosition(student);
  await student.locator("#jog-plus-x").click();
  await expectShownPosition(student, [before[0] + 0.05, before[1], before[2]]);
  // Setting up stays the teacher's.
  await student.locator("#program-name").fill("a name");
  await expect(student.locator("#program-save")).toBeDisabled();

  await teacher.locator("#session-take").click();
  await expect(teacher.locator("#session-driver")).toContainText("No student device has control.");
  await expectRole(student, "viewer");
  await expect(student.locator("#jog-plus-x")).toBeDisabled();

  await teacher.locator("#session-lock").click();
  await expectRole(teacher, "viewer");
  await expect(teacher.locator("#jog-plus-x")).toBeDisabled();
  await teacher.context().close();
  await student.context().close();
});

test.describe("on a server whose PIN attempts this test uses up", () => {
  test.use({ baseURL: LIMIT_URL });

  test("too many wrong PINs: the page says how long to wait, and waits", async ({ page }, info) => {
    await open(page, "/");
    await expectRole(page, "viewer");
    const wait = page.locator("#pin-wait");
    // Five wrong PINs a minute are allowed; the next is refused with the wait (already at once when the
    // other project's run used them up less than a minute ago).
    for (let attempt = 0; attempt < 6 && !(await wait.isVisible()); attempt++) {
      await unlock(page, "1111");
      await expect(page.locator("#pin-message").or(wait)).toBeVisible();
    }
    await expect(wait).toBeVisible();
    await expect(wait).toContainText(/Too many wrong PINs: wait \d+ s before trying again\./);
    await expect(page.locator("#session-unlock")).toBeDisabled();
    await page.locator("#block-session").scrollIntoViewIfNeeded();
    await page.screenshot({ path: shot(info.project.name, "session-rate-limited"), fullPage: false });
  });
});
