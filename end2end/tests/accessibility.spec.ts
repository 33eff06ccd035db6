// No WCAG 2.1 A/AA violation axe-core can find, on every page, in both languages, with every block unfolded: at
// rest, while a move runs, and while a challenge runs (then with its results table).
import { expect, test } from "@playwright/test";
import { goHome, open, shot, waitUntilIdle } from "./helpers";
import { axeViolations, chooseLanguage, LANGUAGES, moving, PAGES, screens, startLongMove, unfoldEverything } from "./a11y";

// axe is injected as an inline script, which the pages' Content-Security-Policy rightly refuses.
test.use({ bypassCSP: true });

test.beforeEach(async ({ request }, info) => {
  // axe walks three long pages per test; on a busy 2-core machine that takes more than the default 30 s.
  info.setTimeout(180_000);
  await goHome(request);
});

for (const language of LANGUAGES) {
  test(`axe finds nothing on any page at rest (${language})`, async ({ page }, info) => {
    await chooseLanguage(page, language);
    const found: string[] = [];
    for (const { path, name } of PAGES) {
      await open(page, path);
      await expect(page.locator("html")).toHaveAttribute("lang", language);
      await unfoldEverything(page);
      found.push(...(await axeViolations(page)).map((v) => `${path}: ${v}`));
      await screens(page, (n) => shot(info.project.name, `a11y-${n}`), `${name}-${language}`);
    }
    expect(found).toEqual([]);
  });

  test(`axe finds nothing on any page while a move runs (${language})`, async ({ page, request }, info) => {
    await chooseLanguage(page, language);
    const found: string[] = [];
    for (const { path, name } of PAGES) {
      await open(page, path);
      await unfoldEverything(page);
      await startLongMove(request);
      await expect(page.locator(".motion-bar .moving")).toBeVisible();
      found.push(...(await axeViolations(page)).map((v) => `${path}: ${v}`));
      // The check ran while the robot moved, or it proves nothing about a moving page.
      expect(await moving(request), `still moving after the check of ${path}`).toBe(true);
      await page.screenshot({ path: shot(info.project.name, `a11y-${name}-${language}-moving`) });
      await waitUntilIdle(request);
    }
    expect(found).toEqual([]);
  });

  test(`axe finds nothing on any page while a challenge runs, nor in its results (${language})`, async ({ page, request }, info) => {
    await chooseLanguage(page, language);
    const start = await request.post("/api/challenge/start", {
      data: { target: [1.8, 1.3, 0.9], radius_m: 0.05, mode: "coils", student: "Ada" },
    });
    expect(start.ok(), await start.text()).toBeTruthy();
    const found: string[] = [];
    try {
      for (const { path, name } of PAGES) {
        await open(page, path);
        await unfoldEverything(page);
        if (path === "/") await expect(page.locator("#challenge-live")).toBeVisible();
        found.push(...(await axeViolations(page)).map((v) => `${path}: ${v}`));
        await screens(page, (n) => shot(info.project.name, `a11y-${n}`), `${name}-${language}-challenge`);
      }
    } finally {
      const stop = await request.post("/api/challenge/stop");
      expect(stop.ok(), await stop.text()).toBeTruthy();
    }
    // The round just ended is in the results table, with its distance column.
    await open(page, "/");
    await unfoldEverything(page);
    await expect(page.locator("#block-challenge table td").first()).toBeVisible();
    found.push(...(await axeViolations(page)).map((v) => `/ (results): ${v}`));
    expect(found).toEqual([]);
  });
}
