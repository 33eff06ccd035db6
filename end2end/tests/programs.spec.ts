// Reactive programs from the Control page, as a student uses them: the editor checks as they type (in the
// page's language, with line and column), an example runs on the robot, its red button aborts the tour, the
// chronogram marks the button's instant and the listing shows where the program waits.
import { expect, test } from "@playwright/test";
import { goHome, open, shot, waitUntilIdle, watchErrors } from "./helpers";

test.beforeEach(async ({ request }) => {
  await goHome(request);
});

test("a typing mistake is shown at its line and column before anything is sent, in French too", async ({ browser }, info) => {
  const context = await browser.newContext({ locale: "fr-FR", viewport: info.project.use.viewport });
  const page = await context.newPage();
  const errors = watchErrors(page);
  const sent: string[] = [];
  page.on("request", (r) => r.url().includes("/api/programs") && sent.push(r.url()));
  await open(page, "/");
  const block = page.locator("#block-programs");
  await block.locator('[data-example="countdown"]').click();
  await expect(block.locator("#program-source")).toHaveValue(/en parallèle/);
  await expect(block.locator("#program-diagnostics .ok")).toContainText("peut s'exécuter");
  await block.locator("#program-source").fill("attendre 1 s\ninterrompre { aller à (1, 1, 1) } qand choc");
  await expect(block.locator("#program-diagnostics .error")).toContainText("ligne 2, colonne");
  await expect(block.locator("#program-run")).toBeDisabled();
  await block.locator("#program-source").fill("boucle { émettre x }");
  await expect(block.locator("#program-diagnostics .error")).toContainText("ligne 1, colonne 1");
  await expect(block.locator("#program-diagnostics .error")).toContainText("boucle");
  await page.screenshot({ path: shot(info.project.name, "program-error-fr") });
  expect(sent, "checked in the page, nothing sent").toEqual([]);
  expect(errors).toEqual([]);
  await context.close();
});

test("the square tour runs, the red button aborts it, and the chronogram marks the press", async ({ page, request }, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  const block = page.locator("#block-programs");
  await block.locator('[data-example="square_tour"]').click();
  await block.locator("#program-run").click();
  // Running: the button the program awaits appears, and the listing marks the line it waits in.
  const red = block.locator('.program-button[data-button="red"]');
  await expect(red).toBeVisible();
  await expect(block.locator("#program-listing li.active")).toHaveCount(1);
  await expect(block.locator("#program-listing li.active")).toContainText("move to (1.2, 1.2, 1.0)");
  await expect(block.locator("#program-run")).toBeDisabled();
  const box = (await red.boundingBox())!;
  expect(Math.min(box.width, box.height), "a thumb's size").toBeGreaterThanOrEqual(44);
  await page.screenshot({ path: shot(info.project.name, "program-running") });
  await red.click();
  // The press is one instant's mark in the button's row; then the then-block brings the platform home.
  await expect(block.locator("#program-chronogram rect.mark").first()).toBeAttached();
  await expect(block.locator("#program-ended")).toContainText("the program ended", { timeout: 30_000 });
  await waitUntilIdle(request);
  const state = await (await request.get("/api/state")).json();
  expect(Math.hypot(state.position[0] - 1.5, state.position[1] - 1.5)).toBeLessThan(0.002);
  expect(state.program.ended.cause).toBe("finished");
  await page.screenshot({ path: shot(info.project.name, "program-ended") });
  expect(errors).toEqual([]);
});
