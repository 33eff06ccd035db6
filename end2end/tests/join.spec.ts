// Join from a phone: the Control page says at which addresses the class's devices reach the robot — the same
// list the server printed at start (here one: the test server listens on loopback only), in both languages.
import { expect, test } from "@playwright/test";
import { open, shot, watchErrors } from "./helpers";
import { chooseLanguage } from "./a11y";

test("the Control page lists the addresses a phone can open, and they lead back here", async ({ page }, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  const block = page.locator("#block-join");
  await expect(block.locator("h2")).toHaveText("Join from a phone");
  const origin = new URL(page.url()).origin;
  await expect(block.locator("#join-list a")).toHaveText([origin]);
  await expect(block.locator("#join-list a")).toHaveAttribute("href", origin);
  await block.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "join") });
  await chooseLanguage(page, "fr");
  await open(page, "/");
  await expect(page.locator("#block-join h2")).toHaveText("Rejoindre depuis un téléphone");
  await expect(page.locator("#block-join .help")).toContainText("même Wi-Fi");
  expect(errors).toEqual([]);
});
