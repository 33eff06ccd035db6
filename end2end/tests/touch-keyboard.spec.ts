// Touch and keyboard: every control is at least 44 × 44 CSS px on a phone; Tab reaches every control in the
// order of the page, each with a visible focus ring; the keyboard alone moves the robot and stops it; a person
// who asked for less motion sees nothing slide or turn.
import { expect, test, type Page } from "@playwright/test";
import { goHome, open, shownPosition, expectShownPosition, waitUntilIdle } from "./helpers";
import { PAGES, unfoldEverything } from "./a11y";

const CONTROLS = "button, a[href], input, select, textarea, summary, [tabindex]:not([tabindex='-1'])";

test.beforeEach(async ({ request }) => {
  await goHome(request);
});

test("every control is at least 44 × 44 px on a phone", async ({ page }) => {
  test.skip(test.info().project.name !== "phone", "the size that matters is a thumb's on a phone");
  const small: string[] = [];
  for (const { path } of PAGES) {
    await open(page, path);
    await unfoldEverything(page);
    small.push(
      ...(await page.evaluate((selector) => {
        const out: string[] = [];
        for (const el of document.querySelectorAll<HTMLElement>(selector)) {
          if (el.getClientRects().length === 0 || getComputedStyle(el).visibility === "hidden") continue;
          // A check box or radio button is tapped through its label: the label is the target.
          const input = el instanceof HTMLInputElement && (el.type === "checkbox" || el.type === "radio");
          const target = input ? (el.closest("label") ?? el) : el;
          const r = target.getBoundingClientRect();
          if (r.width < 44 || r.height < 44) {
            const name = `${el.tagName.toLowerCase()}${el.id ? "#" + el.id : ""}${el.className ? "." + String(el.className).split(" ").join(".") : ""}`;
            out.push(`${name} "${(target.textContent ?? "").trim().slice(0, 30)}" ${r.width.toFixed(0)}×${r.height.toFixed(0)}`);
          }
        }
        return out;
      }, CONTROLS)).map((s) => `${path}: ${s}`),
    );
  }
  expect(small).toEqual([]);
});

/** Tabs through the whole page once; for each stop: which element, whether it shows a ring, where it is. */
async function tabThrough(page: Page, most: number) {
  const stops: { key: string; ring: boolean; onScreen: boolean; index: number }[] = [];
  await page.locator("body").evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  for (let i = 0; i < most; i++) {
    await page.keyboard.press("Tab");
    const stop = await page.evaluate(() => {
      const el = document.activeElement as HTMLElement | null;
      if (!el || el === document.body) return null;
      const all = [...document.querySelectorAll("*")];
      // The hidden radio buttons of a segmented choice show their ring on the label around them.
      const ringed = el.matches(".segmented input") ? el.closest("label")! : el;
      const style = getComputedStyle(ringed);
      const ring = style.outlineStyle !== "none" && parseFloat(style.outlineWidth) >= 2;
      const r = ringed.getBoundingClientRect();
      const x = Math.min(Math.max(r.left + r.width / 2, 0), window.innerWidth - 1);
      const y = Math.min(Math.max(r.top + Math.min(r.height / 2, 10), 0), window.innerHeight - 1);
      const hit = document.elementFromPoint(x, y);
      const onScreen = !!hit && (ringed.contains(hit) || hit.contains(ringed));
      return { key: `${el.tagName.toLowerCase()}#${el.id}|${(el.textContent ?? "").trim().slice(0, 20)}|${all.indexOf(el)}`, ring, onScreen, index: all.indexOf(el) };
    });
    if (!stop) break;
    if (stops.length > 0 && stop.key === stops[0].key) break;
    stops.push(stop);
  }
  return stops;
}

test("Tab reaches every control in the page's order, each with a visible ring, none hidden", async ({ page }) => {
  // Three pages, each opened twice and tabbed through to the end: a tablet's pages have a hundred stops and more.
  test.setTimeout(120_000);
  for (const { path } of PAGES) {
    await open(page, path);
    await unfoldEverything(page);
    // Again, as a keyboard user arrives: every block unfolded (remembered), and Tab starting from the top, not
    // from the last block title clicked above.
    await page.reload();
    await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
    await expect(page.locator('.block-title[aria-expanded="false"]')).toHaveCount(0);
    await expect(page.locator("section.block.lazy .block-body .loading")).toHaveCount(0, { timeout: 30_000 });
    await page.evaluate(() => document.querySelectorAll("details").forEach((d) => (d.open = true)));
    expect(await page.locator("[tabindex]:not([tabindex='0']):not([tabindex='-1'])").count(), "no positive tabindex").toBe(0);
    // Every enabled control of the page (radio groups are one stop each): the Tab stops there must be.
    const reachable = await page.evaluate((selector) => {
      const seen = new Set<string>();
      let count = 0;
      for (const el of document.querySelectorAll<HTMLElement>(selector)) {
        if (el.getClientRects().length === 0 && !el.matches(".segmented input")) continue;
        if ((el as HTMLButtonElement).disabled || el.closest("fieldset:disabled")) continue;
        if (el instanceof HTMLInputElement && el.type === "radio") {
          if (seen.has(el.name)) continue;
          seen.add(el.name);
        }
        count++;
      }
      return count;
    }, CONTROLS);
    // The lists grow as the suite runs (saved positions, sessions, results): tab as far as the page is long.
    const stops = await tabThrough(page, reachable + 20);
    expect(stops.length, `${path}: Tab stops`).toBeGreaterThan(10);
    // The order of the document, which is the order on screen: top bar, the page's blocks, STOP last.
    const indices = stops.map((s) => s.index);
    expect(indices, `${path}: Tab follows the page`).toEqual([...indices].sort((a, b) => a - b));
    const last = stops.slice(-3).map((s) => s.key).join(", ");
    expect(stops[stops.length - 1].key, `${path}: STOP last (${stops.length} of ${reachable} stops, the last ${last})`).toContain("button#estop");
    expect(stops.filter((s) => !s.ring).map((s) => s.key), `${path}: stops without a ring`).toEqual([]);
    expect(stops.filter((s) => !s.onScreen).map((s) => s.key), `${path}: stops out of sight`).toEqual([]);
    expect(stops.length, `${path}: every control reachable`).toBe(reachable);
  }
});

test("a keyboard user resting on a formula keeps the focus while the robot moves under it", async ({ page, request }) => {
  await open(page, "/");
  await unfoldEverything(page);
  const lengths = page.locator("#maths-lengths");
  const before = await lengths.textContent();
  // Every element of the block is watched: the formulas' numbers may change, their elements must stay.
  await page.evaluate(() => {
    const w = window as unknown as { removed: string[] };
    w.removed = [];
    new MutationObserver((records) => {
      for (const r of records)
        for (const n of r.removedNodes) if (n instanceof Element) w.removed.push(`${n.tagName}#${n.id}.${n.className}`);
    }).observe(document.getElementById("block-maths")!, { childList: true, subtree: true });
  });
  await lengths.focus();
  const answer = await request.post("/api/move", { data: { target: [1.6, 1.4, 0.9] } });
  expect(answer.ok(), await answer.text()).toBeTruthy();
  await expect.poll(async () => lengths.textContent(), { timeout: 15_000 }).not.toBe(before);
  await waitUntilIdle(request);
  const removed = await page.evaluate(() => (window as unknown as { removed: string[] }).removed);
  expect(removed.filter((r) => r.startsWith("DIV")), "no region of the block was rebuilt").toEqual([]);
  await expect(lengths).toBeFocused();
  await page.keyboard.press("Tab");
  await expect(page.locator("#maths-steps")).toBeFocused();
  await goHome(request);
});

test("the keyboard alone unfolds a block, jogs the robot and stops it", async ({ page, request }) => {
  await open(page, "/");
  const jogTitle = page.locator("#block-jog .block-title");
  await jogTitle.focus();
  await page.keyboard.press("Enter");
  await expect(jogTitle).toHaveAttribute("aria-expanded", "false");
  await page.keyboard.press("Enter");
  await expect(jogTitle).toHaveAttribute("aria-expanded", "true");
  // From the title, Tab goes on into the block: the step choice, then the jog buttons.
  const before = await shownPosition(page);
  for (let i = 0; i < 40; i++) {
    await page.keyboard.press("Tab");
    if (await page.locator("#jog-plus-x").evaluate((el) => el === document.activeElement)) break;
  }
  await expect(page.locator("#jog-plus-x")).toBeFocused();
  await page.keyboard.press("Enter");
  await expect.poll(async () => (await shownPosition(page))[0]).toBeGreaterThan(before[0] + 0.005);
  await waitUntilIdle(request);
  // A long move, then Escape: it stops at once, well short of its target.
  const answer = await request.post("/api/move", { data: { target: [0.8, 0.8, 0.8] } });
  expect(answer.ok()).toBeTruthy();
  await expect(page.locator(".motion-bar .moving")).toBeVisible();
  await page.keyboard.press("Escape");
  await waitUntilIdle(request);
  const stopped = await shownPosition(page);
  expect(Math.abs(stopped[0] - 0.8), "stopped short of the target").toBeGreaterThan(0.1);
  await goHome(request);
  await expectShownPosition(page, [1.5, 1.5, 1.0]);
});

test("with reduced motion asked for, nothing animates or transitions", async ({ page }) => {
  const moving = () =>
    page.evaluate(() =>
      [...document.querySelectorAll("*")]
        .filter((el) => {
          const s = getComputedStyle(el);
          const long = (v: string) => v.split(",").some((d) => parseFloat(d) > 0);
          return long(s.transitionDuration) || long(s.animationDuration);
        })
        .map((el) => el.className.toString()),
    );
  await open(page, "/");
  // Without the wish the chevrons turn: the check can see a transition.
  expect((await moving()).length).toBeGreaterThan(0);
  await page.emulateMedia({ reducedMotion: "reduce" });
  await open(page, "/");
  expect(await moving()).toEqual([]);
});
