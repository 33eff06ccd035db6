// The phone on the platform: a second browser context opens /platform, presses Start and "lies on the platform"
// (synthetic DeviceMotionEvents at about 60 Hz: still, face up, a little noise); the Control page shows it
// connected, its counters and the plot drawing; its QR code decodes to the phone page at the robot's address; a
// second phone is refused in its language; with the obstacle stop on, a knock during a move stops the robot and
// the notice names the bump — in French; the align run with a phone that does not follow the platform is refused
// in French while the plot draws the commanded size, and the recording downloads as CSV.
import { expect, test, type Browser, type Page, type TestInfo } from "@playwright/test";
import * as fs from "node:fs";
import jsQR from "jsqr";
import { goHome, open, shot, watchErrors } from "./helpers";
import { axeViolations, chooseLanguage, startLongMove } from "./a11y";

/** A device of its own (its own cookie: its own client id), the size of this project's screen. Only a device
 * that axe checks bypasses the page's CSP (axe is injected as an inline script). */
async function device(browser: Browser, info: TestInfo, language: string, bypassCSP = false) {
  const { viewport, hasTouch, isMobile, baseURL } = info.project.use;
  const context = await browser.newContext({ viewport, hasTouch, isMobile, baseURL, bypassCSP });
  await context.addCookies([{ name: "i18n_pref_locale", value: language, url: baseURL! }]);
  return context.newPage();
}

/** The phone lies still, face up: devicemotion at about 60 Hz; `window.knock()` then adds one hard sample. */
async function lieOnThePlatform(phone: Page) {
  await phone.evaluate(() => {
    let knocks = 0;
    (window as unknown as { knock: () => void }).knock = () => {
      knocks = 1;
    };
    const noise = () => (Math.random() - 0.5) * 0.02;
    setInterval(() => {
      const knock = knocks > 0 ? 25 : 0;
      knocks = Math.max(0, knocks - 1);
      window.dispatchEvent(
        new DeviceMotionEvent("devicemotion", {
          acceleration: { x: knock + noise(), y: noise(), z: noise() },
          accelerationIncludingGravity: { x: knock + noise(), y: noise(), z: 9.81 + noise() },
          rotationRate: { alpha: 0, beta: 0, gamma: 0 },
          interval: 16,
        }),
      );
    }, 16);
  });
}

/** Opens /platform on `phone`, presses Start, and sends until the robot has accepted samples. */
async function startPhone(phone: Page) {
  await open(phone, "/platform");
  await phone.locator("#platform-start").click();
  await lieOnThePlatform(phone);
  await expect(phone.locator("#platform")).toHaveAttribute("data-state", "streaming");
  await expect.poll(async () => Number(await phone.locator("#platform-accepted").textContent())).toBeGreaterThan(30);
}

/** The QR code shown on `page`, decoded from its pixels. */
async function decodeQr(page: Page): Promise<string | null> {
  const image = await page.locator("#platform-qr").evaluate(async (img: HTMLImageElement) => {
    const picture = new Image();
    picture.src = img.src;
    await picture.decode();
    const canvas = document.createElement("canvas");
    canvas.width = picture.naturalWidth;
    canvas.height = picture.naturalHeight;
    const context = canvas.getContext("2d")!;
    context.drawImage(picture, 0, 0);
    const data = context.getImageData(0, 0, canvas.width, canvas.height);
    return { width: data.width, height: data.height, pixels: Array.from(data.data) };
  });
  return jsQR(Uint8ClampedArray.from(image.pixels), image.width, image.height)?.data ?? null;
}

test.afterEach(async ({ request }) => {
  // A switch left on would stop every later test's motion as "platform phone lost".
  await request.post("/api/platform/obstacle", { data: { on: false } });
});

test("a phone on /platform streams its sensors; Control shows it, plots it, and its QR code leads there", async ({
  page,
  browser,
}, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  const block = page.locator("#block-platform");
  await expect(block.locator("h2")).toHaveText("Platform phone");
  await expect(block.locator("#platform-phone")).toHaveAttribute("data-connected", "false");
  await expect(block.locator("#platform-link")).toHaveAttribute("href", "/platform");
  const origin = new URL(page.url()).origin;
  await expect(block.locator("#platform-qr")).toHaveAttribute("data-url", `${origin}/platform`);
  expect(await decodeQr(page)).toBe(`${origin}/platform`);

  const phone = await device(browser, info, "en");
  const phoneErrors = watchErrors(phone);
  await startPhone(phone);
  await expect(phone.locator("#platform-state")).toHaveText("connected: sending");
  await expect(phone.locator("#platform-rate")).toHaveText(/^\d+ samples\/s$/);
  await expect(phone.locator("#platform-start")).toBeHidden();
  await expect(phone.locator("#estop")).toBeVisible();
  await phone.screenshot({ path: shot(info.project.name, "platform-phone") });

  await expect(block.locator("#platform-phone")).toHaveAttribute("data-connected", "true");
  await expect(block.locator("#platform-phone")).toContainText(/on the platform: \d+ samples\/s/);
  await expect(block.locator("#platform-counts")).toContainText(/Samples accepted: [1-9]/);
  // The plot draws the last seconds: a line of many points per axis, moving on as samples come.
  const points = async () => ((await block.locator('polyline[data-axis="z"]').getAttribute("points")) ?? "").split(" ").length;
  await expect.poll(points).toBeGreaterThan(60);
  const first = await block.locator('polyline[data-axis="x"]').getAttribute("points");
  await expect.poll(() => block.locator('polyline[data-axis="x"]').getAttribute("points")).not.toBe(first);
  await expect(block.locator(".plot-threshold")).toHaveCount(2);
  await expect(block.locator("#platform-tilt")).toContainText(/Tilt: \d+\.\d°/);

  // A second phone is refused, and says why in its language.
  const second = await device(browser, info, "fr", true);
  await open(second, "/platform");
  await expect(second.locator("#platform-start")).toHaveText("Démarrer");
  await second.locator("#platform-start").click();
  await expect(second.locator("#platform")).toHaveAttribute("data-state", "refused");
  await expect(second.locator("#platform-state")).toContainText("un autre appareil est déjà le téléphone de la plateforme");
  await second.screenshot({ path: shot(info.project.name, "platform-phone-refused-fr") });
  expect(await axeViolations(second)).toEqual([]);
  await second.context().close();
  await expect(block.locator("#platform-counts")).toContainText(/second phone [1-9]/);

  await block.scrollIntoViewIfNeeded();
  await block.locator("#platform-plot").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "platform-block") });

  // Folded, the block asks the robot nothing while the phone streams on; unfolded, it asks again.
  const asked: string[] = [];
  page.on("request", (r) => r.url().includes("/api/platform") && asked.push(r.url()));
  await block.locator("h2 button").click();
  await expect(block).toHaveClass(/folded/);
  await page.waitForTimeout(300);
  asked.length = 0;
  await page.waitForTimeout(1500);
  expect(asked).toEqual([]);
  await block.locator("h2 button").click();
  await expect.poll(() => asked.length).toBeGreaterThan(0);
  await phone.context().close();
  await expect(block.locator("#platform-phone")).toHaveAttribute("data-connected", "false", { timeout: 10_000 });
  expect(errors).toEqual([]);
  expect(phoneErrors).toEqual([]);
});

test("with the obstacle stop on, a knock on the platform stops a move, and the page says so in French", async ({
  page,
  browser,
  request,
}, info) => {
  const errors = watchErrors(page);
  await goHome(request);
  await chooseLanguage(page, "fr");
  await open(page, "/");
  const block = page.locator("#block-platform");
  await expect(block.locator("h2")).toHaveText("Téléphone de la plateforme");
  // No phone yet: the switch is refused, in French, and stays off.
  await block.locator("#platform-obstacle").click();
  await expect(block.locator("#platform-obstacle-error")).toContainText("aucun téléphone sur la plateforme");
  await expect(block.locator("#platform-obstacle")).not.toBeChecked();

  const phone = await device(browser, info, "fr");
  await startPhone(phone);
  await expect(phone.locator("#platform-state")).toHaveText("connecté : envoi en cours");
  await expect(block.locator("#platform-phone")).toHaveAttribute("data-connected", "true");
  await block.locator("#platform-obstacle").click();
  await expect(block.locator("#platform-obstacle")).toBeChecked();
  await expect(block.locator("#platform-obstacle-error")).toHaveCount(0);
  expect((await (await request.get("/api/platform")).json()).obstacle_stop).toBe(true);

  await startLongMove(request);
  await expect.poll(async () => (await (await request.get("/api/state")).json()).moving).toBe(true);
  await phone.evaluate(() => (window as unknown as { knock: () => void }).knock());
  await expect.poll(async () => (await (await request.get("/api/state")).json()).motion, { timeout: 5_000 }).toBeNull();
  const state = await (await request.get("/api/platform")).json();
  const bump = state.bumps[state.bumps.length - 1];
  expect(bump.stopped_motion).toBe(true);
  await expect(page.locator(".notice.stopped")).toContainText("choc :");
  await expect(page.locator(".notice.stopped")).toContainText("mesuré sur la plateforme");
  await expect(block.locator("#platform-last-bump")).toContainText("il a arrêté le mouvement");
  await expect.poll(() => block.locator(".plot-bump.stopped").count()).toBeGreaterThan(0);
  await block.locator("#platform-plot").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "platform-bump-fr") });
  await phone.context().close();
  // The one refusal asked for (the switch with no phone) is the browser's only complaint.
  expect(errors.filter((error) => !error.includes("409 (Conflict)"))).toEqual([]);
  expect(errors.length).toBeLessThanOrEqual(1);
});

test("the align run with a phone lying beside the motion is refused in French; the plot draws the commanded size; the recording downloads as CSV", async ({
  page,
  browser,
  request,
}, info) => {
  const errors = watchErrors(page);
  await goHome(request);
  await chooseLanguage(page, "fr");
  await open(page, "/");
  const block = page.locator("#block-platform");
  // No phone: nothing to align.
  await expect(block.locator("#platform-align")).toBeDisabled();

  const phone = await device(browser, info, "fr");
  await startPhone(phone);
  await expect(block.locator("#platform-phone")).toHaveAttribute("data-connected", "true");
  await expect(block.locator("#platform-alignment")).toHaveAttribute("data-aligned", "false");
  await expect(block.locator("#platform-align-note")).toContainText("alignez le téléphone");

  await block.locator("#platform-record").click();
  await expect(block.locator("#platform-record")).toHaveAttribute("data-on", "true");
  await expect(block.locator("#platform-record")).toHaveText("Arrêter l'enregistrement");

  // The synthetic phone lies still whatever the robot does: the run moves, then finds that it does not follow.
  await block.locator("#platform-align").click();
  await expect(block.locator("#platform-align")).toHaveText("Alignement…");
  // While the run moves, the commanded size rises from zero on the plot.
  const commandedRises = async () => {
    const points = (await block.locator('polyline[data-commanded="size"]').getAttribute("points")) ?? "";
    const heights = points.split(" ").map((point) => Number(point.split(",")[1]));
    return Math.min(...heights) < Math.max(...heights);
  };
  await expect.poll(commandedRises, { timeout: 10_000 }).toBe(true);
  await expect(block.locator("#platform-align-error")).toContainText("le téléphone ne suit pas la plateforme", {
    timeout: 20_000,
  });
  await expect(block.locator("#platform-align")).toHaveText("Aligner le téléphone sur le robot");
  await expect(block.locator("#platform-alignment")).toHaveAttribute("data-aligned", "false");
  await block.locator("#platform-plot").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "platform-align-refused-fr") });

  await block.locator("#platform-record").click();
  await expect(block.locator("#platform-record")).toHaveText("Enregistrer");
  await expect(block.locator("#platform-record-state")).toContainText("Enregistré :");
  const downloading = page.waitForEvent("download");
  await block.locator("#platform-csv").click();
  const download = await downloading;
  // Not aligned when it started: the measured columns are the phone's axes, and the name says so.
  expect(download.suggestedFilename()).toBe("platform-phone-axes.csv");
  const lines = fs.readFileSync(await download.path(), "utf8").trim().split("\n");
  expect(lines[0]).toBe(
    "t_s,measured_x_m_s2,measured_y_m_s2,measured_z_m_s2,commanded_x_m_s2,commanded_y_m_s2,commanded_z_m_s2",
  );
  // About 6 s at 60 Hz, and the run's steps in the commanded columns.
  expect(lines.length).toBeGreaterThan(150);
  expect(lines.slice(1).some((line) => Math.abs(Number(line.split(",")[4])) > 0.05)).toBe(true);
  expect(lines.slice(1).some((line) => Math.abs(Number(line.split(",")[5])) > 0.05)).toBe(true);
  await phone.context().close();
  // The refusal asked for (422) is the browser's only complaint.
  expect(errors.filter((error) => !error.includes("422"))).toEqual([]);
});
