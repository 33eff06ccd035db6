// Nothing under STOP: at 320 and 360 px (phone) and 1024 px (tablet), on every page, with everything unfolded and
// a challenge's results table on Control, no control, field or table cell shows under the STOP button, wherever the
// page is scrolled — top, bottom and every screenful between.
import { expect, test, type Page } from "@playwright/test";
import { goHome, open, shot } from "./helpers";
import { PAGES, scrollMain, unfoldEverything } from "./a11y";

const WIDTHS: Record<string, number[]> = { phone: [320, 360], tablet: [1024] };

/** Everything a person taps, types into or reads as a column. */
const INTERACTIVE = "button, a, input, select, textarea, summary, [tabindex], td, th";

/** At each scroll position of the page, the elements whose visible part meets the STOP button's box. */
async function coveredByStop(page: Page): Promise<string[]> {
  return page.evaluate((selector) => {
    const stop = document.getElementById("estop")!.getBoundingClientRect();
    const main = document.querySelector("main")!;
    const meets = (a: DOMRect | { left: number; right: number; top: number; bottom: number }) =>
      a.left < stop.right && a.right > stop.left && a.top < stop.bottom && a.bottom > stop.top;
    // What of an element shows: its box cut by every ancestor that clips (the scrolling page, scrolling tables).
    const visible = (el: Element) => {
      const r = el.getBoundingClientRect();
      let box = { left: r.left, right: r.right, top: r.top, bottom: r.bottom };
      for (let p = el.parentElement; p; p = p.parentElement) {
        const style = getComputedStyle(p);
        if (style.overflowX === "visible" && style.overflowY === "visible") continue;
        const c = p.getBoundingClientRect();
        box = {
          left: Math.max(box.left, c.left),
          right: Math.min(box.right, c.right),
          top: Math.max(box.top, c.top),
          bottom: Math.min(box.bottom, c.bottom),
        };
      }
      box.right = Math.min(box.right, window.innerWidth);
      box.bottom = Math.min(box.bottom, window.innerHeight);
      return box.right > box.left && box.bottom > box.top ? box : null;
    };
    const elements = [...document.querySelectorAll(selector)].filter(
      (el) => el.id !== "estop" && el.getClientRects().length > 0,
    );
    const found = new Set<string>();
    const step = Math.max(1, main.clientHeight - 40);
    for (let top = 0; ; top += step) {
      main.scrollTop = top;
      for (const el of elements) {
        const box = visible(el);
        if (box && meets(box)) {
          found.add(`${el.tagName.toLowerCase()}${el.id ? "#" + el.id : ""} "${(el.textContent ?? "").trim().slice(0, 30)}" at scroll ${main.scrollTop}`);
        }
      }
      if (main.scrollTop + main.clientHeight >= main.scrollHeight - 1) break;
    }
    main.scrollTop = 0;
    return [...found];
  }, INTERACTIVE);
}

test("no control, field or column is ever under STOP", async ({ page, request }, info) => {
  await goHome(request);
  // One round ended, so Control has the results table (its last column used to end under STOP).
  const start = await request.post("/api/challenge/start", { data: { target: [1.8, 1.3, 0.9], radius_m: 0.05, mode: "coils" } });
  expect(start.ok(), await start.text()).toBeTruthy();
  expect((await request.post("/api/challenge/stop")).ok()).toBeTruthy();
  const height = page.viewportSize()!.height;
  const found: string[] = [];
  for (const width of WIDTHS[info.project.name] ?? []) {
    await page.setViewportSize({ width, height });
    for (const { path, name } of PAGES) {
      await open(page, path);
      await unfoldEverything(page);
      if (path === "/") await expect(page.locator("#block-challenge table td").first()).toBeAttached();
      found.push(...(await coveredByStop(page)).map((what) => `${width} px ${path}: ${what}`));
      // STOP stays on screen and big wherever the page is.
      for (const where of ["top", "bottom"] as const) {
        await scrollMain(page, where);
        const stop = (await page.locator("#estop").boundingBox())!;
        expect(stop.y + stop.height, `${path} ${where}: STOP on screen`).toBeLessThanOrEqual(height);
        expect(stop.width).toBeGreaterThanOrEqual(120);
        expect(stop.height).toBeGreaterThanOrEqual(56);
        await page.screenshot({ path: shot(info.project.name, `estop-${width}-${name}-${where}`) });
      }
    }
  }
  expect(found).toEqual([]);
});

test("the bundle's note shares the STOP bar without covering STOP or anything else", async ({ page }, info) => {
  // A bundle that never comes: the page says so, and STOP (a plain form) is still there to press.
  await page.route(/\/pkg\/.*\.wasm$/, (route) => route.abort());
  await page.goto("/");
  const note = page.locator("#bundle-failed");
  await expect(note).toBeVisible();
  const [n, s] = [(await note.boundingBox())!, (await page.locator("#estop").boundingBox())!];
  expect(n.x + n.width <= s.x || s.x + s.width <= n.x || n.y + n.height <= s.y || s.y + s.height <= n.y, "note beside STOP").toBe(true);
  const main = (await page.locator("main").boundingBox())!;
  expect(n.y, "the note is below the page, not over it").toBeGreaterThanOrEqual(main.y + main.height - 1);
  await page.screenshot({ path: shot(info.project.name, "estop-bundle-failed") });
});
