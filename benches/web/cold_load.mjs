// What a student's phone feels on a crowded classroom Wi-Fi: the Control page loaded cold and warm in Chromium
// at 360×740 under Chrome's "Slow 4G" preset (150 ms RTT, 1.6 Mbps × 0.9 down, 750 kbps × 0.9 up, CPU 4× slower),
// through the DevTools protocol. Prints the median of several runs as JSON and as a Markdown table. Every time is
// from navigation start: the moment the bench asks for the page (below, `load`).
//
//   node benches/web/cold_load.mjs --server target/release/cablebot --site-root target/site [--runs 5]
//
// It starts its own server on a free loopback port (simulated robot, temporary configuration) and stops it.
import { createRequire } from "node:module";
import { parseArgs } from "node:util";
import { startServer } from "./server.mjs";

const require = createRequire(new URL("../../end2end/package.json", import.meta.url));
const { chromium } = require("@playwright/test");

const { values: args } = parseArgs({
  options: {
    server: { type: "string", default: "target/release/cablebot" },
    "site-root": { type: "string", default: "target/site" },
    runs: { type: "string", default: "5" },
    chromium: { type: "string", default: process.env.CHROMIUM ?? "/usr/bin/chromium" },
  },
});

const SLOW_4G = {
  offline: false,
  latency: 150,
  downloadThroughput: (1.6e6 * 0.9) / 8,
  uploadThroughput: (750e3 * 0.9) / 8,
};

// Runs in the page before anything else: the moment hydration flips `main[data-hydrated]`.
function recordHydration() {
  new MutationObserver((_, observer) => {
    const main = document.querySelector("main");
    if (main?.getAttribute("data-hydrated") === "true") {
      window.__hydratedAt = performance.now();
      observer.disconnect();
    }
  }).observe(document, { subtree: true, attributes: true, attributeFilter: ["data-hydrated"] });
}

/**
 * One load of `/` in `page`: bytes on the wire and the moments that matter, in ms from navigation start — the
 * moment the bench asks the browser to load the page, as a phone's person taps (`navigate` is called), not the
 * new document's own clock (`performance.timeOrigin`), which on a reload starts later: `clockStart` is how much
 * later (the old page's unload, the request until the response starts). Both are wall clocks of this machine.
 */
async function load(page, cdp, url, navigate) {
  const requests = new Map();
  const onSent = (e) => requests.set(e.requestId, { url: e.request.url, bytes: 0, done: false, cached: false });
  const onServed = (e) => {
    const r = requests.get(e.requestId);
    if (r && (e.response.fromDiskCache || e.response.fromMemoryCache)) r.cached = true;
  };
  const onCache = (e) => {
    const r = requests.get(e.requestId);
    if (r) r.cached = true;
  };
  const onFinished = (e) => {
    const r = requests.get(e.requestId);
    if (r) Object.assign(r, { bytes: e.encodedDataLength, done: true });
  };
  cdp.on("Network.requestWillBeSent", onSent);
  cdp.on("Network.responseReceived", onServed);
  cdp.on("Network.requestServedFromCache", onCache);
  cdp.on("Network.loadingFinished", onFinished);
  const navigationStart = performance.timeOrigin + performance.now();
  await navigate();
  await page.waitForFunction(() => window.__hydratedAt !== undefined, null, { timeout: 120_000 });
  // A person types a target: the preview must show cable A's length for it.
  const lengthA = page.locator('#goto-preview tr[data-cable="A"] .length');
  const before = await lengthA.textContent();
  await page.locator("#goto-x").fill("1.234");
  await page.waitForFunction(
    ([selector, old]) => {
      const text = document.querySelector(selector)?.textContent ?? "";
      return text !== "" && text !== old;
    },
    ['#goto-preview tr[data-cable="A"] .length', before],
    { timeout: 60_000 },
  );
  const previewAt = await page.evaluate(() => performance.now());
  const timing = await page.evaluate(() => {
    const wasm = performance.getEntriesByType("resource").find((r) => /\/pkg\/cablebot\.[^/]*wasm$/.test(r.name));
    const navigation = performance.getEntriesByType("navigation")[0];
    return {
      origin: performance.timeOrigin,
      firstPaint: performance.getEntriesByName("first-contentful-paint")[0]?.startTime ?? NaN,
      hydrated: window.__hydratedAt,
      responseStart: navigation?.responseStart ?? NaN,
      wasmEnd: wasm ? wasm.responseEnd : NaN,
    };
  });
  // The page's clock started this long after the bench asked for the page.
  const clockStart = timing.origin - navigationStart;
  for (const [name, handler] of [
    ["Network.requestWillBeSent", onSent],
    ["Network.responseReceived", onServed],
    ["Network.requestServedFromCache", onCache],
    ["Network.loadingFinished", onFinished],
  ]) cdp.off(name, handler);
  const counted = [...requests.values()].filter((r) => !r.url.includes("/api/events"));
  const fromNetwork = counted.filter((r) => !r.cached && r.done);
  // The bundle, and the page's language's texts (/texts/): named after their content, kept for a year.
  const bundle = fromNetwork.filter((r) => /^\/(pkg|texts)\//.test(new URL(r.url).pathname));
  // The typed move's plots follow the preview, from a chunk of their own: wait for them, so that the reload
  // after a cold load finds their files in the cache instead of fetching again what the reload cut off.
  await page.locator('#goto-curves figure[data-plot="lengths"] polyline.curve.planned').first().waitFor({ timeout: 60_000 });
  const plotsAt = await page.evaluate(() => performance.now());
  return {
    bytes: fromNetwork.reduce((sum, r) => sum + r.bytes, 0),
    // The bundle's share: what a warm visit should not fetch at all (a 304's headers count too).
    bundleBytes: bundle.reduce((sum, r) => sum + r.bytes, 0),
    pkgFetched: bundle.filter((r) => r.bytes > 0).length,
    // Which bundle files, their content hash left out, and their bytes: what a change added to the first load.
    files: bundle
      .filter((r) => r.bytes > 0)
      .map((r) => `${new URL(r.url).pathname.replace(/^\/pkg\//, "").replace(/\.[A-Za-z0-9_-]{16,22}\./, ".")} ${r.bytes}`),
    clockStart,
    firstByte: clockStart + timing.responseStart,
    wasmArrived: clockStart + timing.wasmEnd,
    firstPaint: clockStart + timing.firstPaint,
    hydrated: clockStart + timing.hydrated,
    preview: clockStart + previewAt,
    plots: clockStart + plotsAt,
  };
}

const median = (values) => {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)];
};

const server = await startServer(args.server, args["site-root"]);
const browser = await chromium.launch({
  executablePath: args.chromium,
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync"],
});
const cold = [];
const warm = [];
try {
  for (let run = 0; run < Number(args.runs); run++) {
    const context = await browser.newContext({ viewport: { width: 360, height: 740 }, isMobile: true, hasTouch: true });
    await context.addInitScript(recordHydration);
    const page = await context.newPage();
    const cdp = await context.newCDPSession(page);
    await cdp.send("Network.enable");
    await cdp.send("Network.emulateNetworkConditions", SLOW_4G);
    await cdp.send("Emulation.setCPUThrottlingRate", { rate: 4 });
    cold.push(await load(page, cdp, server.url, () => page.goto(server.url, { waitUntil: "commit" })));
    warm.push(await load(page, cdp, server.url, () => page.reload({ waitUntil: "commit" })));
    await context.close();
  }
} finally {
  await browser.close();
  server.stop();
}

// The median of each number; the first run's list of files.
const summary = (runs) =>
  Object.fromEntries(
    Object.keys(runs[0]).map((key) => [key, typeof runs[0][key] === "number" ? median(runs.map((r) => r[key])) : runs[0][key]]),
  );
const result = { runs: cold.length, cold: summary(cold), warm: summary(warm) };
console.log(JSON.stringify(result));
const kb = (bytes) => `${(bytes / 1000).toFixed(0)} KB`;
const s = (ms) => `${(ms / 1000).toFixed(2)} s`;
console.log(`
| Slow 4G, CPU 4×, 360×740 (median of ${result.runs}) | cold | warm reload |
|---|---|---|
| bytes on the wire before the preview answers (all but the event stream) | ${kb(result.cold.bytes)} | ${kb(result.warm.bytes)} |
| of which bundle files (\`/pkg/\`, \`/texts/\`, a 304's headers included) | ${kb(result.cold.bundleBytes)} | ${result.warm.bundleBytes} B |
| bundle files fetched from the network | ${result.cold.pkgFetched} | ${result.warm.pkgFetched} |
| the page's own clock starts (after navigation start) | ${s(result.cold.clockStart)} | ${s(result.warm.clockStart)} |
| first byte of the page | ${s(result.cold.firstByte)} | ${s(result.warm.firstByte)} |
| main WASM module arrived (from the network or the cache) | ${s(result.cold.wasmArrived)} | ${s(result.warm.wasmArrived)} |
| first paint | ${s(result.cold.firstPaint)} | ${s(result.warm.firstPaint)} |
| hydrated | ${s(result.cold.hydrated)} | ${s(result.warm.hydrated)} |
| go-to preview answers a typed target | ${s(result.cold.preview)} | ${s(result.warm.preview)} |
| the typed move's plots drawn (their chunk fetched; not counted in the bytes) | ${s(result.cold.plots)} | ${s(result.warm.plots)} |

Bundle files fetched from the network (first run): cold ${result.cold.files.join(", ")}; warm reload ${result.warm.files.join(", ") || "none"}`);
