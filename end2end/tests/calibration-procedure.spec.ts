// Self-calibration end to end, driven through the Calibration page: the simulated robot's true coils are a
// few centimetres off the configured ones (--sim-coil-error-m); after propose, go and record every pose,
// the tape measurements, fit and apply, the configured coils are back within the stated figure of the
// simulator's truth. Too few poses are refused with the message that says what to add.
import { expect, request as playwrightRequest, test, type APIRequestContext } from "@playwright/test";
import { spawn, type ChildProcess } from "node:child_process";
import * as fs from "node:fs";
import * as os from "node:os";
import * as path from "node:path";
import * as readline from "node:readline";
import { shot, watchErrors, unfoldLazyBlocks } from "./helpers";

// This spec needs its own server: the shared one's coils agree with its simulated robot.
const serverBinary = process.env.CABLEBOT_SERVER ?? "../target/release/cablebot";
const siteRoot = process.env.CABLEBOT_SITE_ROOT ?? "../target/site";
// The verdict's threshold on a coil's 95 % uncertainty (docs/GEOMETRY.md expects ≈ 2 mm with these priors).
const COIL_FIGURE_M = 0.005;
// The fewest poses the fit accepts (home included): the shortest procedure.
const POSES = 8;

let server: ChildProcess | undefined;
let base = "";
let api: APIRequestContext;

test.beforeAll(async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "cablebot-selfcal-"));
  // Lines run in wall-clock time at the configured speed: five times the default keeps the seven moves to
  // seconds each (the procedure is the same at any speed). A saved position 0.16 m below the configured
  // coils: the true coils B and D hang lower, so after the calibration the page must flag it unreachable.
  fs.writeFileSync(
    path.join(dir, "cablebot.toml"),
    [
      "[motion]",
      "max_speed_m_s = 0.5",
      "max_accel_m_s2 = 1.0",
      "max_cable_speed_m_s = 0.5",
      "max_cable_accel_m_s2 = 1.5",
      "",
      "[[positions]]",
      'name = "near the ceiling"',
      "position = [1.5, 1.5, 1.84]",
      "lengths = [2.14, 2.14, 2.14, 2.14]",
      "",
    ].join("\n"),
  );
  // The simulated steppers run 25× faster than the clock; port 0 picks a free port.
  server = spawn(
    serverBinary,
    [
      "--addr", "127.0.0.1:0",
      "--site-root", siteRoot,
      "--config", path.join(dir, "cablebot.toml"),
      "--sim-time-scale", "25",
      "--sim-coil-error-m", "0.03",
    ],
    { stdio: ["ignore", "pipe", "ignore"] },
  );
  const lines = readline.createInterface({ input: server.stdout! });
  const first: string = await new Promise((resolve, reject) => {
    lines.once("line", resolve);
    server!.once("exit", (code) => reject(new Error(`the server exited (${code})`)));
  });
  const match = first.match(/listening on (http:\/\/\S+)/);
  expect(match, first).not.toBeNull();
  base = match![1];
  api = await playwrightRequest.newContext({ baseURL: base });
});

test.afterAll(async () => {
  await api?.dispose();
  server?.kill();
});

type Point = [number, number, number];
const distance = (a: number[], b: number[]) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
/** A small deterministic "tape error" in [−0.8, 0.8] mm. */
const tapeNoise = (k: number) => {
  const x = Math.sin((k + 1) * 12.9898) * 43758.5453;
  return (x - Math.floor(x) - 0.5) * 0.0016;
};

async function openCalibration(page: import("@playwright/test").Page) {
  await page.goto(`${base}/calibration`);
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  await expect(page.locator(".notice.offline")).toHaveCount(0);
  // The four self-calibration steps are folded at first, their code fetched when unfolded.
  await unfoldLazyBlocks(page);
}

test("too few poses: the fit is refused with what to add", async ({ page }) => {
  const errors = watchErrors(page);
  await openCalibration(page);
  await page.locator("#selfcal-clear").click();
  await expect(page.locator("#selfcal-recorded")).toContainText("0 poses");
  await page.locator("#selfcal-count").fill(String(POSES));
  await page.locator("#selfcal-propose").click();
  await expect(page.locator("#selfcal-pose-list li.pose")).toHaveCount(POSES);
  // The home pose is recorded where the platform stands (it has not moved): one pose, far too few.
  await page.locator("#selfcal-pose-list li[data-home=true] button.record-home").click();
  await expect(page.locator("#selfcal-recorded")).toContainText("1 poses");
  await page.locator("#selfcal-fit-button").click();
  const refused = page.locator("#selfcal-refused");
  await expect(refused).toBeVisible();
  await expect(refused).toContainText("add poses (step 1)");
  // The server's reason says how many more (without the tape measurements, many).
  await expect(refused).toContainText(/record \d+ more/);
  await expect(page.locator("#selfcal-report")).toHaveCount(0);
  await refused.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(test.info().project.name, "selfcal-refused"), fullPage: true });
  await page.locator("#selfcal-clear").click();
  await expect(page.locator("#selfcal-recorded")).toContainText("0 poses");
  // The browser logs the refused request itself; nothing else may go wrong.
  expect(errors.filter((e) => !e.includes("status of 422"))).toEqual([]);
});

test("propose, go and record, tape, fit and apply: the coils are back where the robot really has them", async ({ page }) => {
  test.setTimeout(150_000);
  const errors = watchErrors(page);
  const truth = await (await api.get("/api/sim/truth")).json();
  const trueCoils: Point[] = truth.coils;
  const configured: Point[] = (await (await api.get("/api/robot")).json()).robot.coils;
  const before = Math.max(...configured.map((c, i) => distance(c, trueCoils[i])));
  expect(before, "the simulated coils are a few centimetres off").toBeGreaterThan(0.02);

  await openCalibration(page);
  await page.locator("#selfcal-clear").click();
  await page.locator("#selfcal-count").fill(String(POSES));
  await page.locator("#selfcal-propose").click();
  await expect(page.locator("#selfcal-pose-list li.pose")).toHaveCount(POSES);
  // Step 1: home first, where the platform hangs, then every other pose in one run.
  await page.locator("#selfcal-pose-list li[data-home=true] button.record-home").click();
  await expect(page.locator("#selfcal-pose-list li[data-home=true]")).toHaveClass(/done/);
  await page.locator("#selfcal-run-all").click();
  await expect(page.locator("#selfcal-progress")).toBeVisible();
  await page.screenshot({ path: shot(test.info().project.name, "selfcal-running"), fullPage: true });
  await expect(page.locator("#selfcal-recorded")).toContainText(`${POSES} poses`, { timeout: 120_000 });
  await expect(page.locator("#selfcal-pose-list li.pose.done")).toHaveCount(POSES);
  await expect(page.locator("#selfcal-progress")).toHaveCount(0);

  // Step 2: the tape distances and heights, as measured on the real (here: simulated) robot.
  const pairs = ["ab", "ac", "ad", "bc", "bd", "cd"];
  let k = 0;
  for (let i = 0; i < 4; i++) {
    for (let j = i + 1; j < 4; j++) {
      const d = distance(trueCoils[i], trueCoils[j]) + tapeNoise(k);
      await page.locator(`#prior-${pairs[k]}`).fill(d.toFixed(4));
      k++;
    }
  }
  for (let i = 0; i < 4; i++) {
    const h = trueCoils[i][2] + tapeNoise(10 + i);
    await page.locator(`#prior-h${"abcd"[i]}`).fill(h.toFixed(4));
  }
  await page.locator("#selfcal-save-priors").click();
  await expect(page.locator(".notice.done")).toContainText("6 distances, 4 heights");

  // Step 3: fit. The verdict passes and says so.
  await page.locator("#selfcal-fit-button").click();
  const verdict = page.locator("#selfcal-verdict");
  await expect(verdict).toHaveAttribute("data-passed", "true");
  await expect(page.locator("#selfcal-pose-residuals li")).toHaveCount(POSES);
  await expect(page.locator("#selfcal-coils tbody tr")).toHaveCount(4);
  // The picture draws each coil's 95 % ellipse in both views, and says how much they are enlarged.
  await expect(page.locator("#block-picture ellipse.uncertainty")).toHaveCount(8);
  await expect(page.locator("#picture-ellipses-legend")).toContainText(/ellipses ×\d+/);
  const report = (await (await api.get("/api/calibration")).json()).report;
  expect(report, "the server keeps the fit").not.toBeNull();
  await verdict.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(test.info().project.name, "selfcal-fit"), fullPage: true });

  // Step 4: apply. The configured coils now are the fitted ones, within the stated figure of the truth.
  await page.locator("#selfcal-apply-button").click();
  await expect(page.locator(".notice.done")).toContainText("Calibration applied");
  await expect(page.locator("#selfcal-history")).toContainText("1");
  await expect(page.locator("#selfcal-unreachable")).toContainText("near the ceiling");
  const applied: Point[] = (await (await api.get("/api/robot")).json()).robot.coils;
  const errorsM = applied.map((c, i) => distance(c, trueCoils[i]));
  const figures = report.coil_uncertainty.map((u: { semi_axes_95_m: number[] }) => u.semi_axes_95_m[0]);
  console.log(
    `coil error before ${(before * 1000).toFixed(1)} mm; after: ` +
      errorsM.map((e, i) => `${"ABCD"[i]} ${(e * 1000).toFixed(2)} mm (95 % ${(figures[i] * 1000).toFixed(2)})`).join(", "),
  );
  for (const [i, e] of errorsM.entries()) {
    expect(e, `coil ${"ABCD"[i]}`).toBeLessThanOrEqual(COIL_FIGURE_M);
  }
  // The ellipses stay on the picture, now around the coils in use.
  await expect(page.locator("#block-picture ellipse.uncertainty")).toHaveCount(8);
  await page.locator("#block-selfcal-apply").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(test.info().project.name, "selfcal-applied"), fullPage: true });

  // Undo brings the configured coils back.
  await page.locator("#selfcal-undo").click();
  await expect(page.locator(".notice.done")).toContainText("Calibration undone");
  const undone: Point[] = (await (await api.get("/api/robot")).json()).robot.coils;
  expect(undone).toEqual(configured);
  expect(errors).toEqual([]);
});
