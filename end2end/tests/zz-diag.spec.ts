import { expect, test } from "@playwright/test";
import { goHome, open, shownPosition } from "./helpers";
import { chooseLanguage } from "./a11y";
test("diag words", async ({ page, request }) => {
  test.setTimeout(90_000);
  await goHome(request);
  await chooseLanguage(page, "fr");
  await open(page, "/");
  await page.evaluate(() => {
    const w = window as unknown as { n: number };
    w.n = 0;
  });
  const answer = await request.post("/api/move", { data: { target: [0.3, 1.5, 1.845] } });
  expect(answer.ok()).toBeTruthy();
  for (let i = 0; i < 40; i++) {
    const s = await (await request.get("/api/state")).json();
    const shown = await shownPosition(page).catch(() => null);
    const bar = await page.locator(".motion-bar").textContent().catch(() => "?");
    const words = await page.locator("#picture-words").textContent();
    console.log(i, JSON.stringify({ server: [s.motion, s.moving, s.position?.map((v: number) => v.toFixed(3))], shown, bar: bar?.slice(0, 60), words: words?.slice(0, 50) }));
    await page.waitForTimeout(1000);
  }
  await goHome(request);
});
