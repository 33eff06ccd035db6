// The page a phone gets on a crowded classroom Wi-Fi: STOP works before (and without) the WASM bundle, a bundle
// that cannot load is said so in the page's language, and a second visit downloads no bundle file.
import { expect, test, type APIRequestContext, type Page } from "@playwright/test";
import { goHome, open, PORT, shot, waitUntilIdle } from "./helpers";

const BASE = `http://127.0.0.1:${PORT}`;

/** Subscribes to the event stream from the test itself (the page has no script running); resolves once the
 * stream is open, with a promise of the first `kind` event (at most `timeout` ms later). */
async function listenFor(kind: string, timeout = 20_000): Promise<{ event: Promise<Record<string, unknown>> }> {
  const abort = new AbortController();
  const timer = setTimeout(() => abort.abort(), timeout);
  const response = await fetch(`${BASE}/api/events`, { signal: abort.signal });
  const reader = response.body!.pipeThrough(new TextDecoderStream()).getReader();
  const event = (async () => {
    let buffer = "";
    try {
      for (;;) {
        const { value, done } = await reader.read();
        if (done) throw new Error(`the event stream ended before ${kind}`);
        buffer += value;
        const lines = buffer.split("\n");
        buffer = lines.pop() ?? "";
        for (const line of lines) {
          if (!line.startsWith("data: ")) continue;
          const event = JSON.parse(line.slice(6));
          if (event.event === kind) return event;
        }
      }
    } finally {
      clearTimeout(timer);
      abort.abort();
    }
  })();
  // Wrapped: a promise returned from an async function would be awaited with it.
  return { event };
}

/** Starts a move of about 0.9 m (some 10 s) through the API and waits until the robot moves. */
async function startLongMove(request: APIRequestContext) {
  await goHome(request);
  const answer = await request.post("/api/move", { data: { target: [0.9, 1.2, 0.5] } });
  expect(answer.ok(), await answer.text()).toBeTruthy();
  await expect.poll(async () => (await (await request.get("/api/state")).json()).moving).toBe(true);
}

/** Presses STOP on a page whose bundle never ran, and checks that the robot stopped and the page came back. */
async function stopWithoutBundle(page: Page, request: APIRequestContext, path: string) {
  const stopped = await listenFor("motion_stopped", 60_000);
  await startLongMove(request);
  // Well under way (a stop in the move's first instant is no test of a running move).
  const home = (await (await request.get("/api/state")).json()).start ?? [1.5, 1.5, 1.0];
  await expect
    .poll(async () => {
      const position: number[] = (await (await request.get("/api/state")).json()).position;
      return Math.hypot(...position.map((v, i) => v - home[i]));
    })
    .toBeGreaterThan(0.01);
  // The browser posts the form itself, and the server sends it back to the page it was on.
  const posted = page.waitForResponse((r) => r.url().endsWith("/api/stop") && r.request().method() === "POST");
  const back = page.waitForResponse(
    (r) => r.request().isNavigationRequest() && r.request().method() === "GET" && new URL(r.url()).pathname === path,
  );
  // In sight and whole, however wide the page's content is (it scrolls inside its own row).
  await expect(page.locator("#estop")).toBeInViewport({ ratio: 1 });
  await page.locator("#estop").click();
  expect((await posted).status()).toBe(303);
  expect((await back).status()).toBe(200);
  await stopped.event;
  const state = await (await request.get("/api/state")).json();
  expect(state.moving).toBe(false);
  expect(state.motion).toBeNull();
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "false");
  // The page that came back was rendered once the brakes had done their work: nothing shown as moving.
  await expect(page.locator(".motion-bar .moving")).toHaveCount(0);
}

test.afterEach(async ({ request }) => {
  // A test that made D's link slow and failed midway must not leave it so for the next.
  await request.post("/api/sim/fault", { data: { coil: "D", fault: "slow", delay_ms: 0 } });
  await request.post("/api/stop");
  await waitUntilIdle(request);
});

test("STOP stops the robot when no file of the bundle can be fetched, not even the stylesheet", async ({ page, request }, info) => {
  // The unstyled page is wider than a phone; the frame inlined in the page keeps STOP in its own row.
  await page.route(/\/pkg\/.*\.(js|wasm|css)$/, (route) => route.abort());
  await page.goto("/setup");
  // The page says why nothing but STOP works.
  await expect(page.locator("#bundle-failed")).toBeVisible();
  await expect(page.locator("#bundle-failed")).toContainText("did not load");
  await stopWithoutBundle(page, request, "/setup");
  await page.screenshot({ path: shot(info.project.name, "no-bundle"), fullPage: false });
});

test("STOP stops the robot in a browser that runs no script at all", async ({ browser, request }, info) => {
  const context = await browser.newContext({ javaScriptEnabled: false, viewport: info.project.use.viewport });
  const page = await context.newPage();
  await page.goto("/calibration");
  await stopWithoutBundle(page, request, "/calibration");
  await context.close();
});

test("a page naming a bundle that no longer exists says so in French, and its STOP works", async ({ browser, request }, info) => {
  const context = await browser.newContext({ locale: "fr-FR", viewport: info.project.use.viewport });
  const page = await context.newPage();
  // An old cached page after an upgrade: its script names a file the server no longer has.
  await page.route("**/pkg/*.js", (route) => route.fulfill({ status: 404, body: "not found" }));
  await page.goto("/");
  await expect(page.locator("#bundle-failed")).toBeVisible();
  await expect(page.locator("#bundle-failed")).toHaveText(/ne s'est pas chargé : seul le bouton STOP fonctionne/);
  await expect(page.locator("#bundle-loading")).toBeHidden();
  await stopWithoutBundle(page, request, "/");
  await page.screenshot({ path: shot(info.project.name, "no-bundle-fr"), fullPage: false });
  await context.close();
});

test("a truncated bundle is a failed bundle, not a dead page", async ({ page, request }) => {
  await page.route("**/pkg/*.wasm", (route) =>
    route.fulfill({ status: 200, contentType: "application/wasm", body: Buffer.from([0, 0x61, 0x73, 0x6d, 1]) }),
  );
  await page.goto("/");
  await expect(page.locator("#bundle-failed")).toBeVisible();
  await stopWithoutBundle(page, request, "/");
});

test("a STOP without the bundle that a coil's drive does not take is named on the page that comes back, once", async ({ page, request }, info) => {
  const said =
    "STOP did not reach every coil (coil D: communication failed: the drive did not take the stop within 250 ms; " +
    "the order is still on its way). If the robot still moves, switch its power off.";
  await page.route(/\/pkg\/.*\.(js|wasm)$/, (route) => route.abort());
  await page.goto("/setup");
  await expect(page.locator("#bundle-failed")).toBeVisible();
  // Without its program the page does not claim the link to the robot is down (it never opened one).
  await expect(page.locator(".notice.offline")).toBeHidden();
  // D's link answers 3 s late: the server waits 250 ms for every drive to take the stop, then answers.
  const slowFor = 3000;
  expect((await request.post("/api/sim/fault", { data: { coil: "D", fault: "slow", delay_ms: slowFor } })).ok()).toBe(true);
  const pressed = Date.now();
  const back = page.waitForResponse((r) => r.request().isNavigationRequest() && new URL(r.url()).pathname === "/setup");
  await page.locator("#estop").click();
  expect((await back).status()).toBe(200);
  // Rendered by the server: no script runs on this page.
  await expect(page.locator(".notice.failed span")).toHaveText(said);
  await expect(page.locator(".notice.failed .dismiss")).toBeHidden();
  await page.screenshot({ path: shot(info.project.name, "no-bundle-stop-failed"), fullPage: false });
  expect(new URL(page.url()).searchParams.get("stop_failed"), "the faults travel in the address").not.toBeNull();

  // The same address with the page's program: the same words, which it then takes out of the address, so a
  // reload does not say them again.
  await page.unrouteAll();
  await page.reload();
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  await expect(page.locator(".notice.failed span")).toHaveText(said);
  await expect.poll(() => new URL(page.url()).search).toBe("");
  await page.locator(".notice.failed .dismiss").click();
  await expect(page.locator(".notice.failed")).toHaveCount(0);
  await page.reload();
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  await expect(page.locator(".notice.failed")).toHaveCount(0);

  // A link from elsewhere cannot make the page name a coil the robot does not have.
  const made = [{ code: "coil_fault", coil: "Z", fault: { kind: "not_detected" } }];
  await page.goto(`/?stop_failed=${encodeURIComponent(JSON.stringify(made))}`);
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  await expect(page.locator(".notice.failed")).toHaveCount(0);

  // The stop still on its way to D lands once its 3 s have passed; wait them out before the next test moves.
  expect((await request.post("/api/sim/fault", { data: { coil: "D", fault: "slow", delay_ms: 0 } })).ok()).toBe(true);
  await page.waitForTimeout(Math.max(0, pressed + slowFor + 200 - Date.now()));
});

test("while the bundle is on its way, a line says STOP already works, and goes once the page is live", async ({ page }) => {
  let release = () => {};
  const held = new Promise<void>((resolve) => (release = resolve));
  await page.route("**/pkg/*.wasm", async (route) => {
    await held;
    await route.continue();
  });
  await page.goto("/");
  await expect(page.locator("#bundle-loading")).toBeVisible();
  await expect(page.locator("#bundle-loading")).toContainText("STOP");
  await expect(page.locator("#bundle-failed")).toBeHidden();
  release();
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  await expect(page.locator("#bundle-loading")).toBeHidden();
});

test("once the page is live, STOP stops through the app without loading a page", async ({ page, request }) => {
  await open(page, "/");
  await startLongMove(request);
  await page.evaluate(() => ((window as unknown as { marker: number }).marker = 42));
  const stop = page.waitForResponse((response) => response.url().endsWith("/api/stop"));
  const stopped = await listenFor("motion_stopped");
  // In sight and whole, however wide the page's content is (it scrolls inside its own row).
  await expect(page.locator("#estop")).toBeInViewport({ ratio: 1 });
  await page.locator("#estop").click();
  expect((await stop).status()).toBe(200);
  await stopped.event;
  await expect(page.locator(".notice.stopped")).toBeVisible();
  // Same document: the marker survived, so the form was not submitted by the browser.
  expect(await page.evaluate(() => (window as unknown as { marker?: number }).marker)).toBe(42);
});

test("the next visit downloads no bundle file, and a page is always asked for again", async ({ page }) => {
  const first = new Map<string, string | null>();
  page.on("response", (response) => {
    if (new URL(response.url()).pathname.startsWith("/pkg/")) first.set(response.url(), response.headers()["cache-control"] ?? null);
  });
  const main = await page.goto("/");
  expect(main!.headers()["cache-control"]).toBe("no-cache");
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  expect([...first.keys()].some((url) => url.endsWith(".wasm")), "the bundle was fetched").toBe(true);
  for (const [url, cache] of first) {
    const file = new URL(url).pathname;
    expect(file, "content-named").toMatch(/^\/pkg\/(cablebot|__wasm_split)\.[A-Za-z0-9_-]+\.(js|wasm|css)$/);
    // The WASM chunks' loader too: the build names it after its content (bundle-names/).
    expect(cache, url).toBe("public, max-age=31536000, immutable");
  }

  const firstFiles = new Set([...first.keys()].map((url) => new URL(url).pathname));

  // The next visit (a link, the address typed again): every bundle file the first one fetched comes from the
  // browser's cache, which the page's own resource timing tells (a transfer size of 0: nothing crossed the
  // network, not even a 304).
  await page.goto("/setup");
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  const transfers = await page.evaluate(() =>
    performance
      .getEntriesByType("resource")
      .map((entry) => entry as PerformanceResourceTiming)
      .filter((entry) => new URL(entry.name).pathname.startsWith("/pkg/"))
      .map((entry) => ({ file: new URL(entry.name).pathname, bytes: entry.transferSize })),
  );
  // Setup's own code (its page's chunks) is new to this visit.
  const again = transfers.filter((t) => firstFiles.has(t.file));
  expect(again.map((t) => t.file.split(".").pop()).sort()).toEqual(["css", "js", "js", "wasm"]);
  expect(again.filter((t) => t.file.startsWith("/pkg/__wasm_split.")).length, "the chunks' loader").toBe(1);
  expect(again.filter((t) => t.bytes > 0), "fetched again").toEqual([]);
});

