// What every UI test needs: open a page ready to use, read the status block, wait for the robot to rest.
import { expect, type APIRequestContext, type Page } from "@playwright/test";

/** The demo server (no teacher PIN): every spec but the session one. */
export const PORT = Number(process.env.CABLEBOT_PORT ?? 18080);
/** Two more servers with a teacher PIN (session.spec.ts): one for the classroom, and one whose PIN attempts a
 * test exhausts on purpose (the limit counts per address, and every test browser comes from 127.0.0.1). */
export const PIN_PORT = PORT + 1;
export const LIMIT_PORT = PORT + 2;
export const TEACHER_PIN = "2468";
export const PIN_URL = `http://127.0.0.1:${PIN_PORT}`;
export const LIMIT_URL = `http://127.0.0.1:${LIMIT_PORT}`;
/** A server with HTTPS on (https.spec.ts): HTTP on one port, TLS on the next, its certificate made at start.
 * It also answers to the name `cablebot.test`, which that spec maps to 127.0.0.1, so a page can be opened there
 * over plain HTTP as from another device (not a secure context). */
export const TLS_HTTP_PORT = PORT + 3;
export const TLS_PORT = PORT + 4;
export const TLS_HTTP_URL = `http://127.0.0.1:${TLS_HTTP_PORT}`;
export const TLS_URL = `https://127.0.0.1:${TLS_PORT}`;
/** A server as `make run` starts it, with the simulator's virtual phone on the platform (align.spec.ts); the
 * others start without it, so that a test's own phone page can take the platform. */
export const SIM_PHONE_PORT = PORT + 5;
export const SIM_PHONE_URL = `http://127.0.0.1:${SIM_PHONE_PORT}`;

/** Collects console errors and uncaught exceptions, which must stay empty. */
export function watchErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on("console", (message) => {
    if (message.type() === "error") errors.push(message.text());
  });
  page.on("pageerror", (error) => errors.push(error.message));
  return errors;
}

/** Opens `path` and waits until the page is hydrated and the live stream has delivered the state. The blocks
 * whose code is fetched when first unfolded (the classroom's) are unfolded too, as a person who uses them
 * would, unless `folded` says to leave them. */
export async function open(page: Page, path: string, { folded = false } = {}) {
  await page.goto(path);
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  await expect(page.locator(".notice.offline")).toHaveCount(0);
  if (!folded) await unfoldLazyBlocks(page);
}

/** Unfolds every lazily fetched block still folded, and waits until each shows its body. */
export async function unfoldLazyBlocks(page: Page) {
  const titles = page.locator('section.block.lazy > h2 > button.block-title[aria-expanded="false"]');
  for (let left = await titles.count(); left > 0; left--) await titles.first().click();
  await expect(page.locator("section.block.lazy .block-body .loading")).toHaveCount(0, { timeout: 30_000 });
}

/** The platform position shown in the status block, metres. */
export async function shownPosition(page: Page): Promise<[number, number, number]> {
  const text = (await page.locator("#status-position").textContent()) ?? "";
  const match = text.match(/x (-?[\d.]+) · y (-?[\d.]+) · z (-?[\d.]+)/);
  expect(match, `position in "${text}"`).not.toBeNull();
  return [Number(match![1]), Number(match![2]), Number(match![3])];
}

/** Waits until the status block shows `target` (within `tolerance` metres on each axis). */
export async function expectShownPosition(page: Page, target: number[], tolerance = 0.002) {
  await expect
    .poll(async () => {
      const shown = await shownPosition(page);
      return Math.max(...shown.map((v, i) => Math.abs(v - target[i])));
    }, { timeout: 15_000 })
    .toBeLessThanOrEqual(tolerance);
}

/** Waits until nothing moves, as the server tells it. */
export async function waitUntilIdle(request: APIRequestContext) {
  await expect
    .poll(async () => (await (await request.get("/api/state")).json()).motion, { timeout: 20_000 })
    .toBeNull();
}

/** Brings the platform back to the home point through the API, so each test starts from the same place. */
export async function goHome(request: APIRequestContext) {
  // A program that a failed test left running (a tour that loops until a button) would hold the motion for
  // ever, and every later test would fail on it: end it first.
  const before = await (await request.get("/api/state")).json();
  if (before.program?.running) await request.post("/api/programs/abort", { data: "" });
  await waitUntilIdle(request);
  const home = [1.5, 1.5, 1.0];
  const atHome = async () => {
    const state = await (await request.get("/api/state")).json();
    const off = Math.max(...(state.position ?? [9, 9, 9]).map((v: number, i: number) => Math.abs(v - home[i])));
    return state.motion === null && off < 0.001;
  };
  // Already there: a zero-length move would only race with the next order.
  if (await atHome()) return;
  const answer = await request.post("/api/move", { data: { target: home } });
  expect(answer.ok(), await answer.text()).toBeTruthy();
  // The state may not show the new motion yet: wait for the platform to rest at home.
  await expect.poll(atHome, { timeout: 30_000 }).toBe(true);
}

/** The screenshot folder for this project (phone or tablet). */
export function shot(project: string, name: string) {
  return `screenshots/${project}/${name}.png`;
}
