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
  // The saved programs are listed (a GET); nothing of what is typed is sent to be checked or run.
  page.on("request", (r) => r.method() === "POST" && r.url().includes("/api/programs") && sent.push(r.url()));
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

test("the square tour runs, the red button pressed on a second device aborts it, and the chronogram marks the press", async ({ page, request, browser }, info) => {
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
  // A student's phone: the same program's button, pressed there.
  const phone = await (await browser.newContext({ viewport: info.project.use.viewport })).newPage();
  await open(phone, "/");
  await phone.locator('#block-programs .program-button[data-button="red"]').click();
  await phone.context().close();
  // The press is one instant's mark in the button's row; then the then-block brings the platform home.
  await expect(block.locator("#program-chronogram rect.mark").first()).toBeAttached();
  await expect(block.locator("#program-ended")).toHaveText("Finished", { timeout: 30_000 });
  await expect(block.locator("#program-run-state")).toHaveAttribute("data-cause", "finished");
  await waitUntilIdle(request);
  const state = await (await request.get("/api/state")).json();
  expect(Math.hypot(state.position[0] - 1.5, state.position[1] - 1.5)).toBeLessThan(0.002);
  expect(state.program.ended.cause).toBe("finished");
  await page.screenshot({ path: shot(info.project.name, "program-ended") });
  expect(errors).toEqual([]);
});

test("a saved program of steps opens in the editor as its steps, as text at a click, ready to run", async ({ page, request }) => {
  const saved = await request.post("/api/programs/save", {
    data: { name: "zigzag", source: "repeat 2 {\n  move by (0.1, 0, 0)\n  wait 0.5 s\n}\n" },
  });
  expect(saved.ok(), await saved.text()).toBeTruthy();
  await open(page, "/");
  await page.locator('#program-list li.program[data-name="zigzag"] button.edit').click();
  await expect(page.locator("#program-steps")).toBeInViewport();
  await expect(page.locator("#program-steps > li.step")).toHaveCount(1);
  await page.locator("#program-as-text").click();
  const editor = page.locator("#program-source");
  await expect(editor).toHaveValue("repeat 2 {\n  move by (0.1, 0, 0)\n  wait 0.5 s\n}\n");
  await expect(page.locator("#program-diagnostics .ok")).toBeVisible();
  await expect(page.locator("#program-run")).toBeEnabled();
  await request.post("/api/programs/delete", { data: { name: "zigzag" } });
});

test("a dry run against a timed button shows the line braked and the way home, sending nothing", async ({ page }, info) => {
  const sent: string[] = [];
  page.on("request", (r) => r.method() === "POST" && sent.push(r.url()));
  await open(page, "/");
  await page.locator('[data-example="square_tour"]').click();
  await page.locator("#program-dry-run-inputs").fill("button red at 3 s");
  await page.locator("#program-dry-run").click();
  const moves = page.locator("#program-dry-run-moves li");
  await expect(moves).toHaveCount(2);
  await expect(moves.nth(0)).toHaveAttribute("data-outcome", "braked");
  await expect(moves.nth(0)).toContainText("move to (1.2, 1.2, 1)");
  await expect(moves.nth(1)).toHaveAttribute("data-outcome", "arrived");
  await expect(moves.nth(1)).toContainText("line 11");
  await expect(page.locator("#program-dry-run-end")).toContainText("would end");
  // On the picture: from the platform to the braked line's end, then home; each end numbered.
  for (const view of ["top", "side"]) {
    const svg = page.locator(`#block-picture svg.${view}`);
    const points = (await svg.locator("polyline.dry-run-path").getAttribute("points"))!.split(" ");
    expect(points, `${view}: start, braked end, home`).toHaveLength(3);
    const platform = svg.locator("circle.platform");
    const [cx, cy] = [Number(await platform.getAttribute("cx")), Number(await platform.getAttribute("cy"))];
    const [x0, y0] = points[0].split(",").map(Number);
    expect(Math.hypot(x0 - cx, y0 - cy), `${view}: the path starts at the platform`).toBeLessThan(0.2);
    const [x2, y2] = points[2].split(",").map(Number);
    expect(Math.hypot(x2 - x0, y2 - y0), `${view}: and ends home, where it started`).toBeLessThan(0.2);
    await expect(svg.locator(".dry-run-label")).toHaveText(["1", "2"]);
  }
  await expect(page.locator("#block-picture .legend")).toContainText("dry run's path");
  await page.locator("#block-picture").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "program-dry-run-picture") });
  // A path drawn for another text would mislead: an edit takes it away.
  await page.locator("#program-source").press("End");
  await page.locator("#program-source").type(" ");
  await expect(page.locator("#block-picture polyline.dry-run-path")).toHaveCount(0);
  // Nor does it follow the class to another page's picture: it belongs to the editor on Control.
  await page.locator("#program-dry-run").click();
  await expect(page.locator("#block-picture polyline.dry-run-path").first()).toBeVisible();
  await page.getByRole("navigation", { name: "Pages" }).getByRole("link", { name: "Calibration" }).click();
  await expect(page.locator("#block-picture")).toBeVisible();
  await expect(page.locator("#block-picture polyline.dry-run-path")).toHaveCount(0);
  await expect(page.locator("#block-picture .legend")).not.toContainText("dry run's path");
  expect(sent).toEqual([]);
});

test("the editor numbers its lines beside the text, and the numbers scroll with it", async ({ page }) => {
  await open(page, "/");
  const source = page.locator("#program-source");
  const gutter = page.locator("#program-gutter");
  const long = Array.from({ length: 30 }, (_, i) => `wait ${i + 1} s`).join("\n");
  await source.fill(long);
  await expect(gutter).toHaveText(Array.from({ length: 30 }, (_, i) => `${i + 1}`).join("\n"));
  // Each number level with its line: same line height, same top.
  const [gutterBox, sourceBox] = [await gutter.boundingBox(), await source.boundingBox()];
  expect(Math.abs(gutterBox!.y - sourceBox!.y)).toBeLessThan(1);
  const heights = await page.evaluate(() =>
    ["program-gutter", "program-source"].map((id) => getComputedStyle(document.getElementById(id)!).lineHeight),
  );
  expect(heights[0]).toBe(heights[1]);
  await source.evaluate((el) => {
    el.scrollTop = 200;
    el.dispatchEvent(new Event("scroll"));
  });
  await expect.poll(() => gutter.evaluate((el) => el.scrollTop)).toBe(await source.evaluate((el) => el.scrollTop));
  await source.fill("wait 1 s");
  await expect(gutter).toHaveText("1");
});

test("a program is saved under a name, loaded back, paused and resumed, then deleted", async ({ page, request }, info) => {
  const errors = watchErrors(page);
  const name = `there and back ${info.project.name}`;
  const source = "move to (1.8, 1.5, 1.0)\nmove to (1.5, 1.5, 1.0)";
  await open(page, "/");
  const block = page.locator("#block-programs");
  await block.locator("#program-source").fill(source);
  await block.locator("#program-name").fill(name);
  await block.locator("#program-save").click();
  const saved = block.locator(`#program-list li.program[data-name="${name}"]`);
  await expect(saved).toBeVisible();
  // Kept by the robot: another program in the editor, then Load brings it back.
  await block.locator("#program-source").fill("wait 1 s");
  await saved.getByRole("button", { name: "Edit" }).click();
  // Not exactly what the step editor writes ("1.0", no last line end): it shows as text, as it is.
  await expect(block.locator("#program-view")).toHaveAttribute("data-view", "text");
  await expect(block.locator("#program-source")).toHaveValue(source);
  // Brought into view inside the page: the frame itself never scrolls, the top bar stays where it is.
  expect(await page.evaluate(() => [document.documentElement.scrollTop, document.body.scrollTop])).toEqual([0, 0]);
  expect((await page.locator(".topbar").boundingBox())!.y).toBe(0);

  await block.locator("#program-run").click();
  await expect.poll(async () => (await (await request.get("/api/state")).json()).moving).toBe(true);
  const pause = block.locator("#program-pause");
  await pause.click();
  await expect(pause).toHaveText("Resume");
  await expect(pause).toHaveAttribute("aria-pressed", "true");
  await expect.poll(async () => (await (await request.get("/api/state")).json()).moving, { timeout: 10_000 }).toBe(false);
  const paused = await (await request.get("/api/state")).json();
  expect(paused.program.paused).toBe(true);
  expect(paused.program.running).toBe(true);
  // The motion bar says it is paused, not moving, and shows no progress that does not advance.
  await expect(page.locator(".motion-bar .moving.paused .what")).toContainText("Paused:");
  await expect(page.locator(".motion-bar progress")).toHaveCount(0);
  await page.screenshot({ path: shot(info.project.name, "program-paused") });
  await pause.click();
  await expect(pause).toHaveText("Pause");
  await expect(page.locator(".motion-bar .moving.paused")).toHaveCount(0);
  await expect(block.locator("#program-ended")).toHaveText("Finished", { timeout: 30_000 });
  await waitUntilIdle(request);
  const state = await (await request.get("/api/state")).json();
  expect(Math.hypot(state.position[0] - 1.5, state.position[1] - 1.5)).toBeLessThan(0.002);

  await saved.getByRole("button", { name: "Delete" }).click();
  await expect(saved).toHaveCount(0);
  expect(errors).toEqual([]);
});
