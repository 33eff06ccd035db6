// HTTPS for the platform phone: phones give motion sensors only to secure pages. The server started with HTTPS on
// (`tls = true`) serves the same pages on its TLS port with the certificate it made itself. A phone that accepted
// that certificate gets a secure context and streams its sensors over wss; the same page opened over plain HTTP
// from "another device" (a name that is not localhost) is not secure, and says where the HTTPS page is and how to
// pass the one certificate warning — in the phone's language.
import { expect, test, type Page } from "@playwright/test";
import { TLS_HTTP_PORT, TLS_HTTP_URL, TLS_PORT, TLS_URL, shot, watchErrors } from "./helpers";

/** Still, face up, at about 60 Hz. */
async function lieStill(phone: Page) {
  await phone.evaluate(() => {
    setInterval(() => {
      window.dispatchEvent(
        new DeviceMotionEvent("devicemotion", {
          acceleration: { x: 0, y: 0, z: 0 },
          accelerationIncludingGravity: { x: 0, y: 0, z: 9.81 },
          rotationRate: { alpha: 0, beta: 0, gamma: 0 },
          interval: 16,
        }),
      );
    }, 16);
  });
}

test("the phone page over HTTPS is a secure context and streams to the robot over wss", async ({ browser }, info) => {
  const { viewport, hasTouch, isMobile } = info.project.use;
  // The phone's user pressed "Proceed" at the certificate warning once.
  const context = await browser.newContext({ viewport, hasTouch, isMobile, ignoreHTTPSErrors: true });
  const phone = await context.newPage();
  const errors = watchErrors(phone);
  const sockets: string[] = [];
  phone.on("websocket", (socket) => sockets.push(socket.url()));
  await phone.goto(`${TLS_URL}/platform`);
  expect(await phone.evaluate(() => [window.isSecureContext, location.protocol])).toEqual([true, "https:"]);
  await expect(phone.locator("#platform-insecure")).toBeHidden();
  await phone.locator("#platform-start").click();
  await lieStill(phone);
  await expect(phone.locator("#platform")).toHaveAttribute("data-state", "streaming");
  await expect.poll(async () => Number(await phone.locator("#platform-accepted").textContent())).toBeGreaterThan(30);
  expect(sockets.length).toBeGreaterThan(0);
  expect(sockets.every((url) => url.startsWith(`wss://127.0.0.1:${TLS_PORT}/`))).toBe(true);

  // The robot heard it, whichever port one asks: one server behind both.
  const platform = await (await context.request.get(`${TLS_HTTP_URL}/api/platform`)).json();
  expect(platform.phone).not.toBeNull();
  expect(platform.counts.accepted).toBeGreaterThan(30);
  // Control's addresses (and so its QR code) lead the phone to the HTTPS page.
  const addresses = await (await context.request.get(`${TLS_URL}/api/addresses`)).json();
  expect(addresses.https_urls.length).toBeGreaterThan(0);
  expect(addresses.https_urls.every((url: string) => url.startsWith("https://") && url.endsWith(`:${TLS_PORT}`))).toBe(
    true,
  );
  await phone.locator("#platform-stop").click();
  expect(errors).toEqual([]);
  await context.close();
});

test("the phone page over plain HTTP from another device says where the HTTPS page is, in French", async ({
  playwright,
}, info) => {
  // "Another device": a name that is not localhost, so the page is not a secure context.
  const launch = info.project.use.launchOptions ?? {};
  const other = await playwright.chromium.launch({
    ...launch,
    args: [...(launch.args ?? []), "--host-resolver-rules=MAP cablebot.test 127.0.0.1"],
  });
  try {
    const { viewport, hasTouch, isMobile } = info.project.use;
    const context = await other.newContext({ viewport, hasTouch, isMobile });
    const address = `http://cablebot.test:${TLS_HTTP_PORT}`;
    await context.addCookies([{ name: "i18n_pref_locale", value: "fr", url: address }]);
    const phone = await context.newPage();
    await phone.goto(`${address}/platform`);
    expect(await phone.evaluate(() => window.isSecureContext)).toBe(false);
    const notice = phone.locator("#platform-insecure");
    await expect(notice).toBeVisible();
    const link = phone.locator("#platform-secure-link");
    await expect(link).toBeVisible();
    expect(await link.getAttribute("href")).toMatch(new RegExp(`^https://[^/]+:${TLS_PORT}/platform$`));
    // The certificate's one warning, explained and unfolded, in the phone's language.
    const certificate = phone.locator("#platform-certificate");
    await expect(certificate).toHaveAttribute("open", "");
    await expect(phone.locator("html")).toHaveAttribute("lang", "fr");
    const words = `${await notice.innerText()} ${await certificate.innerText()}`;
    expect(words).not.toMatch(/\b(the|is|not|this|with|your|connection|private|open)\b/i);
    await phone.screenshot({ path: shot(info.project.name, "platform-insecure-fr") });
  } finally {
    await other.close();
  }
});
