// See the motion (issue 32): each cable's length, each motor's speed and each cable's tension over a move, as
// three plots. Typing a target draws them before anything moves, from the browser's own planner (a point every
// 0.1 s, the reversing cable named); Go fills in what the drives report, which stays within 2 mm of the plan on the
// simulator; the last move's plots stay; a jog button shows its step's; a program's dry run marks a braked line.
import { expect, test, type Locator, type Page } from "@playwright/test";
import { goHome, open, shot, waitUntilIdle, watchErrors } from "./helpers";
import { axeViolations, chooseLanguage } from "./a11y";

// axe is injected as an inline script, which the pages' Content-Security-Policy rightly refuses.
test.use({ bypassCSP: true });

test.beforeEach(async ({ request }, info) => {
  info.setTimeout(120_000);
  await goHome(request);
});

/** From home (1.5, 1.5, 1.0) to here, cable C's coil (3, 3, 2) is nearest the line 0.3 m along its 0.5 m: C
 * shortens, then lengthens. A, B and D only lengthen or only shorten. */
const TARGET = ["1.9", "1.2", "1.0"];

/** How many points a move of `duration` seconds has: one every 0.1 s and one at the end, counted as the code's
 * plot_times counts them, from the duration the page writes at full precision in `data-duration`. */
const pointsFor = (duration: number) => Math.ceil(duration / 0.1 - 1e-9) + 1;

async function typeTarget(page: Page, target: string[]) {
  for (const [i, axis] of ["x", "y", "z"].entries()) await page.locator(`#goto-${axis}`).fill(target[i]);
}

/** Every plot of `curves` has one line of `points` points per cable, planned. */
async function expectPlanned(curves: Locator, points: number) {
  for (const kind of ["lengths", "speeds", "tensions"]) {
    const lines = curves.locator(`figure[data-plot="${kind}"] polyline.curve.planned`);
    await expect(lines).toHaveCount(4);
    for (const line of await lines.all()) {
      await expect(line).toHaveAttribute("data-points", String(points));
      expect((await line.getAttribute("points"))!.split(" ")).toHaveLength(points);
    }
  }
}

test("typing a target draws the three plots before anything moves, and Go fills them in within 2 mm of the plan", async ({
  page,
  request,
}, info) => {
  const errors = watchErrors(page);
  const sent: string[] = [];
  page.on("request", (r) => r.method() === "POST" && sent.push(new URL(r.url()).pathname));
  await open(page, "/", { folded: true });
  // Nothing to plot yet: the typed target is where the platform is.
  await expect(page.locator("#goto-curves")).toHaveCount(0);
  await typeTarget(page, TARGET);
  const curves = page.locator("#goto-curves");
  await expect(curves).toHaveAttribute("data-phase", "preview");
  const duration = Number(await curves.getAttribute("data-duration"));
  expect(duration).toBeGreaterThan(4);
  await expect(curves).toHaveAttribute("data-points", String(pointsFor(duration)));
  await expectPlanned(curves, pointsFor(duration));
  await expect(curves).toHaveAttribute("data-reversing", "C");
  const lengths = curves.locator('figure[data-plot="lengths"] figcaption');
  await expect(lengths).toContainText(/Cable C shortens, then lengthens after \d+\.\d s\./);
  await expect(curves.locator('figure[data-plot="lengths"] .mark.reversal')).toHaveCount(1);
  await expect(curves.locator('figure[data-plot="speeds"] figcaption')).toContainText(/the fastest is [ABCD]'s, -?\d+ counts\/s/);
  await expect(curves.locator('figure[data-plot="speeds"] .rule.limit')).toHaveCount(2);
  await expect(curves.locator('figure[data-plot="tensions"] figcaption')).toContainText(/[ABCD] carries the most, \d+\.\d\d N/);
  await expect(curves.locator('figure[data-plot="tensions"] .rule.slack')).toHaveCount(1);
  // Each plot is named for a screen reader by its caption.
  for (const svg of await curves.locator("svg").all()) {
    await expect(svg).toHaveAttribute("role", "img");
    const caption = page.locator(`#${await svg.getAttribute("aria-labelledby")}`);
    await expect(caption).toContainText(/\w/);
  }
  // Before anything moves: nothing was sent, nothing runs.
  expect(sent).toEqual([]);
  expect((await (await request.get("/api/state")).json()).motion).toBeNull();
  // The target typed further along: the plots follow.
  await page.locator("#goto-x").fill("2.1");
  await expect.poll(async () => Number(await curves.getAttribute("data-duration"))).toBeGreaterThan(duration);
  await typeTarget(page, TARGET);
  await expect.poll(async () => Number(await curves.getAttribute("data-duration"))).toBe(duration);
  await curves.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "curves-preview") });
  expect(await axeViolations(page)).toEqual([]);

  // Go: the server plans the same move (its duration is the page's), and the drives' lengths fill in.
  const answer = page.waitForResponse((r) => new URL(r.url()).pathname === "/api/move");
  await page.locator("#goto-go").click();
  const started = await (await answer).json();
  expect(Math.abs(started.duration_s - duration)).toBeLessThan(1e-3);
  await expect(curves).toHaveAttribute("data-phase", "running");
  await expect(curves.locator('figure[data-plot="lengths"] polyline.curve.measured')).toHaveCount(4);
  await expect(curves.locator('figure[data-plot="lengths"] figcaption')).toContainText("Measured so far");
  await page.screenshot({ path: shot(info.project.name, "curves-running") });
  await waitUntilIdle(request);
  await expect(curves).toHaveAttribute("data-phase", "done");
  // Measured over the whole move: as many reports as the page drew states (about ten a second), each within 2 mm.
  const measured = curves.locator('figure[data-plot="lengths"] polyline.curve.measured').first();
  expect(Number(await measured.getAttribute("data-points"))).toBeGreaterThan(duration * 5);
  const gap = Number(await curves.getAttribute("data-gap-mm"));
  expect(gap, "largest gap between measured and planned length (mm)").toBeLessThan(2);
  await expect(curves.locator('figure[data-plot="lengths"] figcaption')).toContainText(/Measured \(solid lines\): at most \d+\.\d mm from the plan\./);
  await expect(curves.locator('figure[data-plot="speeds"] polyline.curve.measured')).toHaveCount(4);
  await expect(curves.locator('figure[data-plot="tensions"] polyline.curve.measured')).toHaveCount(4);
  await curves.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "curves-done") });
  // The last move's plots stay until the next one.
  await page.waitForTimeout(1500);
  await expect(curves).toHaveAttribute("data-phase", "done");
  expect(await axeViolations(page)).toEqual([]);
  console.log(`motion-curves (${info.project.name}): duration ${duration} s, largest gap ${gap} mm`);
  expect(errors).toEqual([]);
});

test("the captions in French", async ({ page }, info) => {
  await chooseLanguage(page, "fr");
  await open(page, "/", { folded: true });
  await expect(page.locator("html")).toHaveAttribute("lang", "fr");
  await typeTarget(page, TARGET);
  const curves = page.locator("#goto-curves");
  await expect(curves.locator("h3")).toHaveText("Le déplacement câble par câble, si vous appuyez sur Aller");
  await expect(curves.locator('figure[data-plot="lengths"] figcaption')).toContainText(
    /Variation de longueur \(cm\) De combien la longueur de chaque câble varie .*Le câble C raccourcit, puis s'allonge après \d+\.\d s\./,
  );
  await expect(curves.locator('figure[data-plot="speeds"] figcaption')).toContainText(/le plus rapide est celui de [ABCD], -?\d+ pas\/s/);
  await expect(curves.locator('figure[data-plot="tensions"] figcaption')).toContainText(/[ABCD] porte le plus/);
  await expect(curves.locator(".curves-legend")).toContainText("prévu");
  await curves.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "curves-preview-fr") });
  expect(await axeViolations(page)).toEqual([]);
});

test("a jog button pointed at shows its step's plots; pressed, its move fills them in", async ({ page, request }, info) => {
  await open(page, "/", { folded: true });
  await page.locator("#block-jog").getByText("10 cm").click();
  const curves = page.locator("#jog-curves");
  await expect(curves).toHaveCount(0);
  await page.locator("#jog-plus-x").hover();
  await expect(curves).toHaveAttribute("data-phase", "preview");
  await expect(curves.locator("h3")).toHaveText("This jog cable by cable, if you press it");
  const duration = Number(await curves.getAttribute("data-duration"));
  await expectPlanned(curves, pointsFor(duration));
  await page.locator("#jog-plus-x").click();
  await expect(curves).toHaveAttribute("data-phase", "running");
  await waitUntilIdle(request);
  await expect(curves).toHaveAttribute("data-phase", "done");
  expect(Number(await curves.getAttribute("data-gap-mm"))).toBeLessThan(2);
  await curves.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "curves-jog") });
  // The go-to block does not plot a jog: it previews the way back to its typed target (home), 10 cm away now.
  await expect(page.locator("#goto-curves")).toHaveAttribute("data-phase", "preview");
  await expect(page.locator("#goto-curves polyline.curve.measured")).toHaveCount(0);
});

test("a program's dry run plots the cables over its timeline and marks the braked line", async ({ page }, info) => {
  const sent: string[] = [];
  page.on("request", (r) => r.method() === "POST" && sent.push(r.url()));
  await open(page, "/");
  await page.locator('[data-example="square_tour"]').click();
  await page.locator("#program-dry-run-inputs").fill("button red at 3 s");
  await page.locator("#program-dry-run").click();
  const curves = page.locator("#dry-run-curves");
  await expect(curves).toHaveAttribute("data-braked", "1");
  const plot = curves.locator('figure[data-plot="timeline"]');
  await expect(plot.locator('.mark[data-mark="braked"]')).toHaveCount(1);
  await expect(plot.locator("polyline.curve.planned")).toHaveCount(4);
  const end = Number(await curves.getAttribute("data-duration"));
  for (const line of await plot.locator("polyline.curve.planned").all()) {
    await expect(line).toHaveAttribute("data-points", String(pointsFor(end)));
  }
  await expect(plot.locator("figcaption")).toContainText(/Line 4's move is braked at 3\.0 s \(abort\)\./);
  expect(sent).toEqual([]);
  await curves.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "curves-dry-run") });
  expect(await axeViolations(page)).toEqual([]);
});
