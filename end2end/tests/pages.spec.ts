// The app shell as a person meets it: three pages, a navigation bar, live buttons, no errors.
import { expect, test, type Page } from "@playwright/test";

const pages = [
  { path: "/", title: "Control · cablebot", heading: "Control" },
  { path: "/setup", title: "Setup · cablebot", heading: "Setup" },
  { path: "/calibration", title: "Calibration · cablebot", heading: "Calibration" },
];

/** Collects console errors and uncaught exceptions, which must stay empty. */
function watchErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on("console", (message) => {
    if (message.type() === "error") errors.push(message.text());
  });
  page.on("pageerror", (error) => errors.push(error.message));
  return errors;
}

async function waitForHydration(page: Page) {
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
}

for (const { path, title, heading } of pages) {
  test(`${path} loads, hydrates and shows no error`, async ({ page }, info) => {
    const errors = watchErrors(page);
    const response = await page.goto(path);
    expect(response?.status()).toBe(200);
    await expect(page).toHaveTitle(title);
    await expect(page.getByRole("heading", { level: 1 })).toHaveText(heading);
    await waitForHydration(page);
    await expect(page.getByRole("navigation", { name: "Pages" }).getByRole("link", { name: heading }))
      .toHaveAttribute("aria-current", "page");
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    expect(overflow, "no horizontal scroll").toBeLessThanOrEqual(0);
    await page.screenshot({ path: `screenshots/${info.project.name}${path === "/" ? "/control" : path}.png`, fullPage: true });
    expect(errors).toEqual([]);
  });
}

test("the navigation bar goes to every page, each showing the status at once", async ({ page }) => {
  const errors = watchErrors(page);
  await page.goto("/");
  await waitForHydration(page);
  const nav = page.getByRole("navigation", { name: "Pages" });
  for (const { path, title, heading } of [pages[1], pages[2], pages[0]]) {
    await nav.getByRole("link", { name: heading }).click();
    await expect(page).toHaveURL(path);
    await expect(page).toHaveTitle(title);
    await expect(page.getByRole("heading", { level: 1 })).toHaveText(heading);
    await expect(nav.getByRole("link", { name: heading })).toHaveAttribute("aria-current", "page");
    // Plain links: the server renders each page with the robot as it is, so the status is there before hydration.
    await expect(page.locator("#status-position")).toContainText(/x [\d.]+ · y [\d.]+ · z [\d.]+ m/);
    await waitForHydration(page);
  }
  expect(errors).toEqual([]);
});

test("a block folds and unfolds when its title is tapped, and stays as left", async ({ page }, info) => {
  await page.goto("/setup");
  await waitForHydration(page);
  const title = page.getByRole("button", { name: "Coil coordinates" });
  const body = page.locator("#block-coordinates-body");
  await expect(title).toHaveAttribute("aria-expanded", "true");
  await expect(body).toBeVisible();
  await title.click();
  await expect(title).toHaveAttribute("aria-expanded", "false");
  await expect(body).toBeHidden();
  await page.screenshot({ path: `screenshots/${info.project.name}/setup-folded.png`, fullPage: true });
  // The browser remembers the fold across a reload.
  await page.reload();
  await waitForHydration(page);
  await expect(title).toHaveAttribute("aria-expanded", "false");
  await expect(body).toBeHidden();
  await title.click();
  await expect(title).toHaveAttribute("aria-expanded", "true");
  await expect(body).toBeVisible();
});

test("the first paint shows the status before any JavaScript runs", async ({ browser }) => {
  const context = await browser.newContext({ javaScriptEnabled: false });
  const page = await context.newPage();
  await page.goto("/");
  await expect(page.locator("#status-position")).toContainText(/x [\d.]+ · y [\d.]+ · z [\d.]+ m/);
  await expect(page.locator("#block-status tr[data-coil]")).toHaveCount(4);
  await context.close();
});

test("an unknown address answers 404 with a way back", async ({ page }) => {
  const response = await page.goto("/no-such-page");
  expect(response?.status()).toBe(404);
  await expect(page.getByRole("heading", { level: 1 })).toHaveText("Page not found");
  await expect(page.getByRole("navigation", { name: "Pages" }).getByRole("link", { name: "Control" })).toBeVisible();
});
