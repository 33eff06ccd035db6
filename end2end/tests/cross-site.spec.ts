// No other website can drive the robot: a page of a second local origin (another port) tries a no-cors
// fetch, an auto-submitted text/plain form whose body is JSON, and a frame of the Control page. The server
// refuses both posts (403 cross_site), the platform does not move, and the frame stays empty. The robot's own
// page still hydrates and drives under its Content-Security-Policy, without a single violation.
import { expect, test } from "@playwright/test";
import * as http from "node:http";
import type { AddressInfo } from "node:net";
import { goHome, open, PORT, shownPosition, expectShownPosition, waitUntilIdle, watchErrors } from "./helpers";

const robot = `http://127.0.0.1:${PORT}`;

/** The attacker's page: every attempt starts on load, and the page says when each has had its answer. */
function attackerPage(): string {
  // A text/plain form sends `name=value`: with this name and value the body is the JSON of a move.
  const name = '{"target": [1.9, 1.2, 0.8], "relative": false, "pad": "';
  const value = '"}';
  return `<!DOCTYPE html>
<html><body>
<iframe id="framed" src="${robot}/" width="400" height="300"></iframe>
<iframe name="sink" id="sink"></iframe>
<form id="form" method="post" action="${robot}/api/move" enctype="text/plain" target="sink">
  <input type="hidden" name='${name}' value='${value}'>
</form>
<script>
  document.getElementById("framed").addEventListener("load", () => { document.body.dataset.framed = "loaded"; });
  fetch("${robot}/api/move", {
    method: "POST", mode: "no-cors", headers: { "Content-Type": "text/plain" },
    body: JSON.stringify({ target: [1.9, 1.2, 0.8] }),
  }).finally(() => { document.body.dataset.fetched = "done"; });
  document.getElementById("form").submit();
</script>
</body></html>`;
}

let attacker: http.Server;
let attackerUrl = "";

test.beforeAll(async () => {
  attacker = http.createServer((_, response) => {
    response.writeHead(200, { "Content-Type": "text/html; charset=utf-8" });
    response.end(attackerPage());
  });
  await new Promise<void>((resolve) => attacker.listen(0, "127.0.0.1", resolve));
  attackerUrl = `http://127.0.0.1:${(attacker.address() as AddressInfo).port}/`;
});

test.afterAll(async () => {
  await new Promise<void>((resolve) => attacker.close(() => resolve()));
});

test.beforeEach(async ({ request }) => {
  await goHome(request);
});

test("a page of another origin can neither move the robot nor frame its pages", async ({ page, request }) => {
  const before = (await (await request.get("/api/state")).json()).position;
  const moves: number[] = [];
  page.on("response", (response) => {
    if (response.url() === `${robot}/api/move`) moves.push(response.status());
  });
  const frameRefusals: string[] = [];
  page.on("console", (message) => {
    if (message.text().includes("frame-ancestors")) frameRefusals.push(message.text());
  });
  await page.goto(attackerUrl);
  // Both posts reached the server and were refused there.
  await expect.poll(() => moves.length, { timeout: 10_000 }).toBe(2);
  expect(moves).toEqual([403, 403]);
  await expect(page.locator("body")).toHaveAttribute("data-fetched", "done");
  // The frame's load ended, and it shows nothing of the robot: the browser refused to render it.
  await expect(page.locator("body")).toHaveAttribute("data-framed", "loaded");
  await expect(page.frameLocator("#framed").locator("main")).toHaveCount(0);
  expect(frameRefusals.length, "Chromium names the frame-ancestors directive").toBeGreaterThan(0);
  // Nothing moved: no motion, the same position.
  const after = await (await request.get("/api/state")).json();
  expect(after.motion).toBeNull();
  expect(after.position).toEqual(before);
});

test("the robot's own page hydrates and drives under its policy without a violation", async ({ page }) => {
  await page.addInitScript(() => {
    const seen: string[] = [];
    (window as unknown as { violations: string[] }).violations = seen;
    document.addEventListener("securitypolicyviolation", (event) => {
      seen.push(`${event.violatedDirective} ${event.blockedURI}`);
    });
  });
  const errors = watchErrors(page);
  await open(page, "/");
  const start = await shownPosition(page);
  await page.locator("#block-jog").getByText("1 cm").click();
  await page.locator("#jog-plus-x").click();
  await expectShownPosition(page, [start[0] + 0.01, start[1], start[2]]);
  // A long move, then the STOP button.
  await page.locator("#goto-x").fill("0.9");
  await page.locator("#goto-y").fill("1.2");
  await page.locator("#goto-z").fill("0.5");
  await page.locator("#goto-go").click();
  await expect(page.locator(".moving")).toBeVisible();
  await page.locator("#estop").click();
  await expect(page.locator(".notice.stopped")).toBeVisible();
  const violations = await page.evaluate(() => (window as unknown as { violations: string[] }).violations);
  expect(violations).toEqual([]);
  expect(errors).toEqual([]);
});

test.afterEach(async ({ request }) => {
  await waitUntilIdle(request);
});
